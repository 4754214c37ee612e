// Whole missions with injected faults (docs/faults.md): each fault gets its documented behaviour
// and the mission still lands; never a NaN command, never the unfiltered nominal in the air.
#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "cbfnav/sim/mission/mission_config.h"

namespace cbfnav::sim {
namespace {

using core::FilterStatus;
using core::MissionPhase;
using core::PoseLossResponse;

const std::string kConfigs = std::string(CBFNAV_SOURCE_DIR) + "/configs";

MissionScenario Setting1(const FaultSpec& faults = {}) {
  MissionScenario s = LoadMissionScenario(kConfigs + "/setting1.yaml");
  s.sensing = Sensing::kIdeal;
  s.filter_options.fallback_backend = "analytic";
  s.faults = faults;
  return s;
}

bool InTheAir(MissionPhase phase) {
  return phase == MissionPhase::kTakeOff || phase == MissionPhase::kAscending ||
         phase == MissionPhase::kApproaching || phase == MissionPhase::kLanding;
}

// Take-off with its VCBF below zero, where the mission flies the nominal climb unfiltered.
bool TakeOffOutsideItsSafeSet(const TrajectoryRow& row) {
  return row.phase == MissionPhase::kTakeOff && row.h_v.has_value() && *row.h_v < 0.0;
}

// Commands finite everywhere, and in the air either filtered or the pose-loss command: hold
// (zero), climb, or the blind climb of take-off. The unfiltered nominal only where the mission
// flies it by design: in take-off while the VCBF is below zero (Mission::Command).
void ExpectSafeCommands(const MissionScenario& s, const MissionResult& r) {
  // The autopilot never had to replace a broken rotor command: every stage upstream held.
  EXPECT_EQ(r.rotor_command_replacements, 0);
  const Eigen::Vector3d climb(0.0, 0.0, -s.autopilot.mission.v_max_mps.z());
  int unsafe = 0;
  for (const TrajectoryRow& row : r.rows) {
    const bool finite = row.u.allFinite() && row.u_nom.allFinite() && row.v_des_i.allFinite() &&
                        row.e_i.allFinite() && row.rotor_speed_radps.allFinite();
    bool safe = finite;
    if (row.phase == MissionPhase::kTakeOff && !row.pose_trusted) {
      safe &= row.u == climb;  // take-off keeps climbing (its pose_loss still reads "hold")
    } else if (InTheAir(row.phase) && !row.pose_trusted) {
      safe &= (row.pose_loss == PoseLossResponse::kHold && row.u.isZero(0.0)) ||
              (row.pose_loss == PoseLossResponse::kClimb && row.u == climb);
    }
    if (row.pose_trusted && row.filter_status == FilterStatus::kUnfiltered) {
      const Eigen::Vector3d& v_max = s.autopilot.mission.v_max_mps;
      safe &= TakeOffOutsideItsSafeSet(row) &&
              row.u.head<2>() == row.u_nom.head<2>().cwiseMax(-v_max.head<2>()).cwiseMin(
                                     v_max.head<2>());
    }
    if (!safe && ++unsafe <= 3) {
      ADD_FAILURE() << "t = " << row.t_s << " phase " << core::ToString(row.phase) << " u = "
                    << row.u.transpose() << " pose_loss " << core::ToString(row.pose_loss);
    }
  }
  EXPECT_EQ(unsafe, 0);
}

void ExpectLanded(const MissionResult& r) {
  EXPECT_EQ(r.outcome, "landed");
  EXPECT_TRUE(r.landed);
  EXPECT_LE(r.landing_error_m, 0.02);
}

// Setting 1 with `faults`, which must land safely.
MissionResult FlyAndExpectASafeLanding(const FaultSpec& faults) {
  const MissionScenario s = Setting1(faults);
  MissionResult r = MissionSimulation(s).Run();
  ExpectLanded(r);
  ExpectSafeCommands(s, r);
  return r;
}

const MissionResult& Baseline() {
  static const MissionResult result = MissionSimulation(Setting1()).Run();
  return result;
}

const TrajectoryRow& RowAt(const MissionResult& r, double t_s) {
  for (const TrajectoryRow& row : r.rows) {
    if (row.t_s >= t_s - 1e-9) return row;
  }
  return r.rows.back();
}

// A 1 s dropout burst in each phase of the fault-free flight.
class DropoutBurst : public ::testing::TestWithParam<MissionPhase> {};

TEST_P(DropoutBurst, FliesOnThePropagatedPoseAndStillLands) {
  const MissionPhase phase = GetParam();
  const MissionResult& baseline = Baseline();
  ExpectLanded(baseline);
  // Where the phase begins and ends in the fault-free flight; the burst starts a third in (the
  // take-off only once the base is tracked).
  double begin = 0.0, end = baseline.mission_time_s;
  for (const core::PhaseSwitch& sw : baseline.switches) {
    if (sw.to == phase) begin = sw.t_s;
    if (sw.from == phase) {
      end = sw.t_s;
      break;
    }
  }
  const double start = phase == MissionPhase::kTakeOff ? 5.0 : begin + (end - begin) / 3.0;
  ASSERT_EQ(RowAt(baseline, start).phase, phase);

  FaultSpec faults;
  faults.dropout_bursts = {{start, 1.0}};
  const MissionScenario s = Setting1(faults);
  const MissionResult r = MissionSimulation(s).Run();
  SCOPED_TRACE(std::string(core::ToString(phase)) + " burst at " + std::to_string(start));
  EXPECT_GT(r.faults_injected.frames_dropped, 25);  // 30 frames in 1 s
  ExpectLanded(r);
  ExpectSafeCommands(s, r);
  EXPECT_EQ(RowAt(r, start).phase, phase);
  // Once the last pose is older than pose_timeout_s (plus the sensor's latency), the mission
  // responds as docs/mission.md says: take-off climbs, touchdown continues, the others fly on
  // the IMU-propagated pose, filtered (a 1 s burst is within pose_trust_s: no hold, no climb;
  // landing does not abort before landing_loss_abort_s).
  const double timeout = s.autopilot.mission.pose_timeout_s + s.sim.pose_sensor.latency_s;
  ASSERT_GT(s.autopilot.mission.pose_trust_s, 1.0 + timeout);
  std::map<PoseLossResponse, int> responses;
  for (const TrajectoryRow& row : r.rows) {
    if (row.t_s < start + timeout + 0.02 || row.t_s >= start + 1.0) continue;
    ++responses[row.pose_loss];
    if (phase == MissionPhase::kTouchdown) {
      EXPECT_EQ(row.phase, MissionPhase::kTouchdown);
    } else if (phase != MissionPhase::kTakeOff) {
      EXPECT_EQ(row.pose_loss, PoseLossResponse::kPropagated) << "t = " << row.t_s;
      EXPECT_TRUE(row.pose_trusted) << "t = " << row.t_s;
    }
  }
  if (phase == MissionPhase::kLanding) {  // flying on, not yet aborted
    EXPECT_EQ(RowAt(r, start + 0.9).phase, MissionPhase::kLanding);
  }
  if (phase == MissionPhase::kAscending || phase == MissionPhase::kApproaching ||
      phase == MissionPhase::kLanding) {
    EXPECT_GT(responses[PoseLossResponse::kPropagated], 30);
  }
}

INSTANTIATE_TEST_SUITE_P(EachPhase, DropoutBurst,
                         ::testing::Values(MissionPhase::kTakeOff, MissionPhase::kAscending,
                                           MissionPhase::kApproaching, MissionPhase::kLanding,
                                           MissionPhase::kTouchdown),
                         [](const auto& info) { return std::string(core::ToString(info.param)); });

TEST(SingleFrameDrops, TenPercentLostStillLands) {
  FaultSpec faults;
  faults.frame_drop_probability = 0.1;
  const MissionResult r = FlyAndExpectASafeLanding(faults);
  EXPECT_GT(r.faults_injected.frames_dropped, 50);
}

TEST(WrongDetections, AreRejectedByTheInnovationGateAndTheMissionLands) {
  // 1 m / 20 deg off: far beyond the innovation gate (NIS 25: about 0.1 m at these ranges), so
  // each must be rejected.
  FaultSpec faults;
  faults.outlier_probability = 0.05;
  faults.outliers_at_s = {12.0, 18.0, 25.0};
  faults.outlier_offset_m = 1.0;
  const MissionResult r = FlyAndExpectASafeLanding(faults);
  ASSERT_GT(r.faults_injected.outliers, 30);
  EXPECT_GE(r.poses_rejected, r.faults_injected.outliers);
  EXPECT_LE(r.poses_rejected, 2 * r.faults_injected.outliers);  // one per frame seen
  // The estimate never followed one: the target's worst estimate error is the fault-free
  // flight's (a few cm: the flight controller's tilt error times the range), within 1 cm.
  const auto worst_target_error = [](const MissionResult& m) {
    double worst_m = 0.0;
    for (const TrajectoryRow& row : m.rows) {
      if (row.p_T_D_est && (row.phase == MissionPhase::kApproaching ||
                            row.phase == MissionPhase::kLanding)) {
        worst_m = std::max(worst_m, (*row.p_T_D_est - row.p_T_D_true).norm());
      }
    }
    return worst_m;
  };
  const double baseline_m = worst_target_error(Baseline());
  EXPECT_LT(worst_target_error(r), baseline_m + 0.01);

  // Without the gate the same outliers are fused: each pulls the estimate by decimetres (the
  // filter weighs a 1 m jump against its own few-cm uncertainty, so not by the whole metre).
  MissionScenario ungated = Setting1(faults);
  ungated.autopilot.navigation.innovation_gate_nis = 0.0;
  ungated.max_time_s = 30.0;
  const MissionResult u = MissionSimulation(ungated).Run();
  double ungated_worst_m = 0.0;
  for (const TrajectoryRow& row : u.rows) {
    if (row.p_T_D_est) {
      ungated_worst_m = std::max(ungated_worst_m, (*row.p_T_D_est - row.p_T_D_true).norm());
    }
  }
  EXPECT_GT(ungated_worst_m, baseline_m + 0.1);
}

TEST(WrongDetections, AtTheGatesSizeTheMissionStillLands) {
  // Outliers about the gate's size: NIS 25 with the pose's noise (a 5 mm floor plus 1 % of the
  // range for the flight controller's tilt) and the filter's own uncertainty is 5 sigma, about
  // 0.1 m at 1-2 m of range; 20 deg off in rotation too. Some land inside the gate and are fused
  // for a frame, the others are rejected (docs/faults.md); either way the mission lands.
  FaultSpec faults;
  faults.outlier_probability = 0.02;
  faults.outlier_offset_m = 0.1;
  const MissionResult r = FlyAndExpectASafeLanding(faults);
  ASSERT_GT(r.faults_injected.outliers, 20);
  EXPECT_GT(r.poses_rejected, 0);
  EXPECT_LT(r.poses_rejected, 2 * r.faults_injected.outliers);  // not every frame: some fused
}

TEST(LateFrames, AreDroppedInStampOrderAndTheMissionLands) {
  FaultSpec faults;
  faults.late_frame_probability = 0.2;
  faults.late_frame_delay_s = 0.1;  // three frame periods: newer frames arrive first
  const MissionResult r = FlyAndExpectASafeLanding(faults);
  ASSERT_GT(r.faults_injected.late_frames, 100);
  EXPECT_GE(r.poses_out_of_order, r.faults_injected.late_frames / 2);
  EXPECT_LE(r.poses_out_of_order, 2 * r.faults_injected.late_frames);
}

TEST(NanFromTheSensors, IsRejectedAtTheInputAndNeverReachesTheMotors) {
  FaultSpec faults;
  faults.nan_pose_probability = 0.05;
  faults.nan_imu_probability = 0.01;
  faults.nan_imu_at_s = {0.0005, 10.0, 20.0};
  const MissionResult r = FlyAndExpectASafeLanding(faults);
  ASSERT_GT(r.faults_injected.nan_poses, 30);
  ASSERT_GT(r.faults_injected.nan_imu_samples, 200);
  EXPECT_EQ(r.poses_invalid, 2 * r.faults_injected.nan_poses);  // both frames of each
  EXPECT_EQ(r.imu_samples_rejected, r.faults_injected.nan_imu_samples);
}

TEST(FailingBackend, FallsBackToAnalyticWithEachEventCounted) {
  FaultSpec faults;
  faults.backend_failure_probability = 0.2;
  const MissionResult r = FlyAndExpectASafeLanding(faults);
  ASSERT_GT(r.faults_injected.backend_failures, 100);
  EXPECT_EQ(r.fallback_events, r.faults_injected.backend_failures);
  EXPECT_EQ(r.backend_hold_events, 0);
  EXPECT_EQ(r.filter_events.size(), MissionResult::kMaxFilterEvents);
  int fallback_rows = 0;
  for (const TrajectoryRow& row : r.rows) {
    if (!row.pose_trusted || TakeOffOutsideItsSafeSet(row)) continue;
    EXPECT_NE(row.filter_status, FilterStatus::kUnfiltered);
    EXPECT_NE(row.filter_status, FilterStatus::kFilterFailed);
    if (!row.fallback_used) continue;
    ++fallback_rows;
    // kRelaxed when the problem itself needed relaxing; the answer is the fallback's either way
    EXPECT_TRUE(row.filter_status == FilterStatus::kFallback ||
                row.filter_status == FilterStatus::kRelaxed);
  }
  EXPECT_EQ(fallback_rows, r.fallback_events);
  EXPECT_GT(r.filter_status_counts.at("fallback"), 0);
}

TEST(FailingBackend, TimeoutsFallBackToo) {
  FaultSpec faults;
  faults.backend_timeout_probability = 0.2;
  const MissionResult r = FlyAndExpectASafeLanding(faults);
  ASSERT_GT(r.faults_injected.backend_timeouts, 100);
  EXPECT_EQ(r.fallback_events, r.faults_injected.backend_timeouts);
}

TEST(FailingBackend, WithTheFallbackFailingTooTheCommandIsTheHoldCommand) {
  FaultSpec faults;
  faults.backend_failure_probability = 1.0;
  faults.fallback_failure_probability = 1.0;
  MissionScenario s = Setting1(faults);
  s.max_time_s = 15.0;
  const MissionResult r = MissionSimulation(s).Run();
  EXPECT_EQ(r.outcome, "timeout");  // hovering where the filter gave up: safe, not landing
  ExpectSafeCommands(s, r);
  int filtered = 0;
  for (const TrajectoryRow& row : r.rows) {
    if (!row.pose_trusted || TakeOffOutsideItsSafeSet(row)) continue;  // no filter asked
    ++filtered;
    EXPECT_EQ(row.filter_status, FilterStatus::kFilterFailed);
    EXPECT_TRUE(row.u.isZero(0.0));  // HoldVelocity of the symmetric box
  }
  EXPECT_GT(filtered, 100);
  EXPECT_EQ(r.backend_hold_events, filtered);
  EXPECT_EQ(r.fallback_events, 0);
  EXPECT_EQ(r.faults_injected.fallback_failures, filtered);
}

TEST(FaultsDemo, LandsWithAFaultOfEachKind) {
  MissionScenario s = LoadMissionScenario(kConfigs + "/faults_demo.yaml");
  s.sensing = Sensing::kIdeal;
  EXPECT_EQ(s.filter_options.fallback_backend, "analytic");
  const MissionResult r = MissionSimulation(s).Run();
  ExpectLanded(r);
  ExpectSafeCommands(s, r);
  const FaultCounts& f = r.faults_injected;
  for (int count : {f.frames_dropped, f.outliers, f.late_frames, f.nan_poses, f.nan_imu_samples,
                    f.backend_failures, f.backend_timeouts}) {
    EXPECT_GT(count, 0);
  }
  EXPECT_EQ(r.fallback_events, f.backend_failures + f.backend_timeouts);
}

TEST(BlindCamera, TheFailsafeComesDownNearTheStartWithTheBarometerHoldingTheVertical) {
  // GIVEN setting 1 (5 m/s of wind, turbulence) with a camera that never sees a marker, flown
  // from the start on the base (the default), on seeds on which, before the barometer was fused,
  // the dead-reckoned vertical flew the drone away: 131 to 1545 m up (docs/faults.md, "Blind")
  for (const int seed : {8, 9, 13}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    MissionScenario s = Setting1();
    s.seed = seed;
    s.sim.pose_sensor.max_range_m = 0.01;
    ASSERT_TRUE(s.sim.imu.barometer.enabled);  // the default
    const MissionResult r = MissionSimulation(s).Run();
    // THEN nothing is seen, and the failsafe brings it down near where it took off, never far
    // above the blind take-off's ceiling (1 m above the start, which is 0.2 m above W)
    int seen = 0;
    for (const TrajectoryRow& row : r.rows) seen += row.pose_trusted && row.phase != MissionPhase::kTakeOff;
    EXPECT_EQ(seen, 0);
    EXPECT_EQ(r.outcome, "failsafe_landed");
    EXPECT_LT(r.max_altitude_m, 1.5);
    ASSERT_FALSE(r.rows.empty());
    // Horizontally it dead-reckons for 22 s: 1.0-7.4 m off on seeds 1-9 and 13 (0.5 a t^2 with
    // the accelerometer's 0.03 m/s^2 turn-on bias and the tilt's 0.05 m/s^2 added is 7-19 m)
    EXPECT_LT(r.rows.back().p_W_D_true.head<2>().norm(), 10.0);
    EXPECT_LT(r.mission_time_s, 40.0);
    // and it descended faster than the landing's 0.1 m/s while high (failsafe_descent_speed_mps)
    double fastest_descent_mps = 0.0;
    for (const TrajectoryRow& row : r.rows) {
      if (row.phase == MissionPhase::kFailsafe) {
        fastest_descent_mps = std::max(fastest_descent_mps, row.u.z());
      }
    }
    EXPECT_EQ(fastest_descent_mps, s.autopilot.mission.failsafe_descent_speed_mps);
  }
}

}  // namespace
}  // namespace cbfnav::sim
