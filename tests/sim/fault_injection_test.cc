// The fault machinery on its own: the `faults:` config section and its errors, and each
// decorator (pose source, IMU, QP backend) injecting exactly what the spec asks for.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "cbfnav/sim/faults/faulty_imu.h"
#include "cbfnav/sim/faults/faulty_pose_source.h"
#include "cbfnav/sim/faults/faulty_qp_solver.h"
#include "cbfnav/sim/mission/mission_config.h"
#include "cbfnav/solvers/qp_solver_registry.h"
#include "mission_config_error.h"

namespace cbfnav::sim {
namespace {

using ::testing::HasSubstr;

TEST(FaultConfig, ReadsEveryKey) {
  const MissionScenario s = ParseMissionScenario(R"(
sensing: ideal
faults:
  frame_drop_probability: 0.1
  dropout_bursts: [{start_s: 5, duration_s: 1}, {start_s: 20, duration_s: 0.5}]
  dropout_burst_rate_per_s: 0.05
  dropout_burst_duration_s: 2
  outlier_probability: 0.02
  outliers_at_s: [3, 4.5]
  outlier_offset_m: 0.7
  outlier_rotation_deg: 20
  late_frame_probability: 0.3
  late_frame_delay_s: 0.2
  nan_pose_probability: 0.01
  nan_pose_at_s: [7]
  nan_imu_probability: 0.002
  nan_imu_at_s: [1, 2]
  backend_failure_probability: 0.2
  backend_timeout_probability: 0.1
  backend_failures: [{start_s: 9, duration_s: 3}]
  fallback_failure_probability: 0.5
)",
                                                 "test.yaml", kConfigsDir);
  const FaultSpec& f = s.faults;
  EXPECT_EQ(f.frame_drop_probability, 0.1);
  ASSERT_EQ(f.dropout_bursts.size(), 2u);
  EXPECT_EQ(f.dropout_bursts[1].start_s, 20.0);
  EXPECT_EQ(f.dropout_bursts[1].duration_s, 0.5);
  EXPECT_EQ(f.dropout_burst_rate_per_s, 0.05);
  EXPECT_EQ(f.dropout_burst_duration_s, 2.0);
  EXPECT_EQ(f.outlier_probability, 0.02);
  EXPECT_EQ(f.outliers_at_s, (std::vector<double>{3.0, 4.5}));
  EXPECT_EQ(f.outlier_offset_m, 0.7);
  EXPECT_NEAR(f.outlier_rotation_rad, 20.0 * std::numbers::pi / 180.0, 1e-12);
  EXPECT_EQ(f.late_frame_probability, 0.3);
  EXPECT_EQ(f.late_frame_delay_s, 0.2);
  EXPECT_EQ(f.nan_pose_probability, 0.01);
  EXPECT_EQ(f.nan_pose_at_s, (std::vector<double>{7.0}));
  EXPECT_EQ(f.nan_imu_probability, 0.002);
  EXPECT_EQ(f.nan_imu_at_s, (std::vector<double>{1.0, 2.0}));
  EXPECT_EQ(f.backend_failure_probability, 0.2);
  EXPECT_EQ(f.backend_timeout_probability, 0.1);
  ASSERT_EQ(f.backend_failures.size(), 1u);
  EXPECT_EQ(f.backend_failures[0].duration_s, 3.0);
  EXPECT_EQ(f.fallback_failure_probability, 0.5);
  // Faults injected and no fallback named: a failed backend falls back to the analytic one.
  EXPECT_EQ(s.filter_options.fallback_backend, "analytic");
}

TEST(FaultConfig, FallbackDefaultsToAnalyticOnlyWithFaultsAndWhenNotGiven) {
  const auto fallback_of = [](const std::string& yaml) {
    return ParseMissionScenario("sensing: ideal\n" + yaml, "test.yaml", kConfigsDir)
        .filter_options.fallback_backend;
  };
  EXPECT_EQ(fallback_of(""), "");
  EXPECT_EQ(fallback_of("faults: {}"), "");
  EXPECT_EQ(fallback_of("faults: {frame_drop_probability: 0.1}"), "analytic");
  EXPECT_EQ(fallback_of("faults: {frame_drop_probability: 0.1}\nfilter: {fallback_backend: nlopt}"),
            "nlopt");
  EXPECT_EQ(fallback_of("faults: {frame_drop_probability: 0.1}\nfilter: {fallback_backend: ''}"),
            "");
}

TEST(FaultConfig, BadInputNamesTheKeyTheValueAndTheRange) {
  EXPECT_THAT(
      MissionConfigError("faults: {frame_drop_probability: 1.5}"),
      HasSubstr("test.yaml: faults.frame_drop_probability = 1.5: expected a number in [0, 1]"));
  EXPECT_THAT(MissionConfigError("faults: {frame_drop_probability: often}"),
              HasSubstr("faults.frame_drop_probability = often: expected a number"));
  EXPECT_THAT(MissionConfigError("faults: {late_frame_delay_s: 0}"),
              HasSubstr("faults.late_frame_delay_s = 0: expected a number in [0.001, 0.4]"));
  EXPECT_THAT(MissionConfigError("faults: {outlier_rotation_deg: 270}"),
              HasSubstr("faults.outlier_rotation_deg = 270: expected degrees in [0, 180]"));
  EXPECT_THAT(
      MissionConfigError("faults: {dropout_bursts: [{start_s: 1, duration_s: -1}]}"),
      HasSubstr("faults.dropout_bursts[0].duration_s = -1: expected a number in [0, 3600]"));
  EXPECT_THAT(MissionConfigError("faults: {dropout_bursts: [{start_s: 1, length_s: 1}]}"),
              HasSubstr("faults.dropout_bursts[0].length_s: unknown key"));
  EXPECT_THAT(
      MissionConfigError("faults: {dropout_bursts: 3}"),
      HasSubstr("faults.dropout_bursts = 3: expected a list of {start_s, duration_s} maps"));
  EXPECT_THAT(MissionConfigError("faults: {outliers_at_s: [1, soon]}"),
              HasSubstr("faults.outliers_at_s = [1, soon]: expected a list of times in s"));
  EXPECT_THAT(MissionConfigError("faults: {nan_imu_at_s: [-2]}"),
              HasSubstr("faults.nan_imu_at_s[0] = -2: expected a number in [0, 36000]"));
  EXPECT_THAT(MissionConfigError("faults: {drop: 0.1}"),
              HasSubstr("faults.drop: unknown key (known: frame_drop_probability,"));
  EXPECT_THAT(MissionConfigError("faults: [1, 2]"),
              HasSubstr("faults = [1, 2]: expected a map of keys"));
  EXPECT_THAT(MissionConfigError(
                  "faults: {backend_failure_probability: 0.7, backend_timeout_probability: 0.5}"),
              HasSubstr("backend_failure_probability + backend_timeout_probability <= 1"));
  EXPECT_THAT(MissionConfigError(
                  "faults: {fallback_failure_probability: 0.5}\nfilter: {fallback_backend: ''}"),
              HasSubstr("faults.fallback_failure_probability = 0.5"));
  EXPECT_THAT(
      MissionConfigError("faults: {backend_failure_probability: 0.5}\nfilter: {name: passthrough}"),
      HasSubstr("backend faults need filter.name = cbf_qp"));
}

// A pose source that delivers, at 100 Hz without latency, both frames seen at a fixed pose.
class StubPoseSource final : public RelativePoseSource {
 public:
  explicit StubPoseSource(double stop_s = 1e9) : stop_s_(stop_s) {}

  std::optional<core::RelativePoseMeasurement> Poll(double t_s, const PlantState&) override {
    if (t_s + 1e-9 < next_s_ || t_s >= stop_s_) return std::nullopt;
    next_s_ += 0.01;
    core::RelativePoseMeasurement m;
    m.stamp_s = t_s;
    m.base.valid = m.target.valid = true;
    m.base.p_D_F = Eigen::Vector3d(0.1, 0.2, 1.0);
    m.target.p_D_F = Eigen::Vector3d(-0.3, 0.0, 2.0);
    return m;
  }
  void Reset() override { next_s_ = 0.0; }
  std::string_view name() const override { return "stub"; }

 private:
  double stop_s_;
  double next_s_ = 0.0;
};

// Every measurement delivered over [0, duration_s) polled at 1 kHz.
std::vector<core::RelativePoseMeasurement> Deliveries(const FaultSpec& spec, double duration_s,
                                                      std::uint64_t seed = 7) {
  FaultyPoseSource source(std::make_unique<StubPoseSource>(), spec, seed);
  std::vector<core::RelativePoseMeasurement> out;
  const PlantState truth;
  for (int k = 0; k < static_cast<int>(duration_s * 1000.0); ++k) {
    if (auto m = source.Poll(0.001 * k, truth)) out.push_back(*m);
  }
  return out;
}

TEST(FaultyPoseSource, WithoutFaultsPassesEveryFrameUnchanged) {
  const auto frames = Deliveries(FaultSpec{}, 1.0);
  ASSERT_EQ(frames.size(), 100u);
  for (const auto& m : frames) EXPECT_EQ(m.target.p_D_F, Eigen::Vector3d(-0.3, 0.0, 2.0));
}

TEST(FaultyPoseSource, DropsEveryFrameOfABurstAndAboutTheFractionAsked) {
  FaultSpec spec;
  spec.dropout_bursts = {{0.5, 1.0}};
  const auto burst = Deliveries(spec, 2.0);
  EXPECT_EQ(burst.size(), 100u);  // 200 frames, the 100 taken in [0.5, 1.5) lost
  for (const auto& m : burst) EXPECT_FALSE(m.stamp_s >= 0.5 - 1e-9 && m.stamp_s < 1.5 - 1e-9);

  FaultSpec random;
  random.frame_drop_probability = 0.2;
  const auto kept = Deliveries(random, 100.0);  // 10000 frames
  // 8000 expected; 4 standard deviations of the binomial (40 frames) either side.
  EXPECT_NEAR(static_cast<double>(kept.size()), 8000.0, 160.0);
  // Reproducible from the seed, different with another.
  const auto stamps = [&](std::uint64_t seed) {
    std::vector<double> out;
    for (const auto& m : Deliveries(random, 10.0, seed)) out.push_back(m.stamp_s);
    return out;
  };
  EXPECT_EQ(stamps(7), stamps(7));
  EXPECT_NE(stamps(7), stamps(8));
}

TEST(FaultyPoseSource, RandomBurstsLastTheirDurationAtTheirRate) {
  FaultSpec spec;
  spec.dropout_burst_rate_per_s = 0.1;
  spec.dropout_burst_duration_s = 1.0;
  const auto frames = Deliveries(spec, 200.0);
  // Gaps of about 1 s between delivered frames, about one per 11 s (10 s mean gap + 1 s burst).
  int gaps = 0;
  for (std::size_t i = 1; i < frames.size(); ++i) {
    const double gap = frames[i].stamp_s - frames[i - 1].stamp_s;
    if (gap > 0.05) {
      ++gaps;
      EXPECT_NEAR(gap, 1.01, 0.011);  // a lost 1 s, bursts do not overlap
    }
  }
  EXPECT_GE(gaps, 8);
  EXPECT_LE(gaps, 32);
}

TEST(FaultyPoseSource, DisplacesAScheduledOutlierByTheOffsetAndAngle) {
  FaultSpec spec;
  spec.outliers_at_s = {0.255};
  spec.outlier_offset_m = 0.5;
  spec.outlier_rotation_rad = 20.0 * std::numbers::pi / 180.0;
  const auto frames = Deliveries(spec, 0.5);
  ASSERT_EQ(frames.size(), 50u);
  int displaced = 0;
  for (const auto& m : frames) {
    const double offset = (m.target.p_D_F - Eigen::Vector3d(-0.3, 0.0, 2.0)).norm();
    if (offset == 0.0) continue;
    ++displaced;
    EXPECT_NEAR(m.stamp_s, 0.26, 1e-9);  // the first frame at or after 0.255 s
    EXPECT_NEAR(offset, 0.5, 1e-12);
    EXPECT_NEAR((m.base.p_D_F - Eigen::Vector3d(0.1, 0.2, 1.0)).norm(), 0.5, 1e-12);
    EXPECT_NEAR(m.target.q_D_F.angularDistance(Eigen::Quaterniond::Identity()),
                spec.outlier_rotation_rad, 1e-9);
  }
  EXPECT_EQ(displaced, 1);
}

TEST(FaultyPoseSource, DeliversALateFrameAfterNewerOnes) {
  FaultSpec spec;
  spec.late_frame_probability = 0.1;
  spec.late_frame_delay_s = 0.05;
  // 1000 frames over 10 s, polled until the last late one is due.
  FaultyPoseSource source(std::make_unique<StubPoseSource>(10.0), spec, 3);
  const PlantState truth;
  int out_of_order = 0, delivered = 0;
  double newest = -1.0;
  for (int k = 0; k < 10100; ++k) {
    const double t = 0.001 * k;
    if (auto m = source.Poll(t, truth)) {
      ++delivered;
      EXPECT_LE(m->stamp_s, t);
      if (m->stamp_s < newest) {
        ++out_of_order;
        // delivered at (or, behind a frame due at the same poll, one poll after) stamp + delay
        EXPECT_NEAR(t - m->stamp_s, 0.05, 0.0015);
      }
      newest = std::max(newest, m->stamp_s);
    }
  }
  EXPECT_EQ(delivered, 1000);  // late, never lost
  EXPECT_EQ(out_of_order, source.counts().late_frames);
  EXPECT_NEAR(out_of_order, 100, 40);
}

TEST(FaultyPoseSource, ANanFrameClaimsBothFramesValidWithNanFields) {
  FaultSpec spec;
  spec.nan_pose_at_s = {0.1};
  const auto frames = Deliveries(spec, 0.2);
  int nan_frames = 0;
  for (const auto& m : frames) {
    if (m.target.p_D_F.allFinite()) continue;
    ++nan_frames;
    EXPECT_TRUE(m.base.valid && m.target.valid);
    EXPECT_FALSE(m.base.p_D_F.allFinite());
    EXPECT_FALSE(m.target.q_D_F.coeffs().allFinite());
  }
  EXPECT_EQ(nan_frames, 1);
}

TEST(FaultyImu, PutsNanInEachFieldInTurn) {
  FaultSpec spec;
  spec.nan_imu_at_s = {0.010, 0.020, 0.030};
  FaultyImu imu(ImuParams{}, spec, 1);
  const World world;
  const QuadrotorPlant plant(QuadrotorParams{}, world);
  std::vector<core::ImuSample> broken;
  int samples = 0;
  for (int k = 0; k < 100; ++k) {
    if (auto s = imu.Poll(0.001 * k, plant)) {
      ++samples;
      if (!s->specific_force_D.allFinite() || !s->q_N_D.coeffs().allFinite() ||
          !s->omega_D.allFinite()) {
        broken.push_back(*s);
      }
    }
  }
  EXPECT_EQ(samples, 100);
  ASSERT_EQ(broken.size(), 3u);
  EXPECT_FALSE(broken[0].specific_force_D.allFinite());
  EXPECT_FALSE(broken[1].q_N_D.coeffs().allFinite());
  EXPECT_FALSE(broken[2].omega_D.allFinite());
  EXPECT_EQ(imu.nan_samples(), 3);
}

solvers::QpProblem BoxProblem() {
  solvers::QpProblem p(3, 1);
  p.u_nom << 0.05, 0.0, 0.0;
  p.A.row(0) << 1.0, 0.0, 0.0;
  p.b << 0.0;
  p.lo = Eigen::Vector3d::Constant(-0.1);
  p.hi = Eigen::Vector3d::Constant(0.1);
  return p;
}

TEST(FaultyQpSolver, FailsAndTimesOutAtTheRatesAskedAndOtherwiseSolves) {
  FaultyQpSolver solver(solvers::MakeQpSolver("analytic"), {0.2, 0.1, {}}, 11);
  EXPECT_EQ(solver.id(), "analytic");
  const solvers::QpProblem problem = BoxProblem();
  int solved = 0, failed = 0, timed_out = 0;
  for (int k = 0; k < 10000; ++k) {
    const solvers::QpResult r = solver.Solve(problem);
    if (r.status == solvers::QpStatus::kSolved) {
      ++solved;
      EXPECT_NEAR(r.u[0], 0.05, 1e-12);
    } else if (r.status == solvers::QpStatus::kSolverError) {
      ++failed;
      EXPECT_THAT(r.message, HasSubstr("injected failure"));
    } else {
      EXPECT_EQ(r.status, solvers::QpStatus::kIterationLimit);
      ++timed_out;
    }
  }
  EXPECT_NEAR(failed, 2000, 160);   // 4 standard deviations
  EXPECT_NEAR(timed_out, 1000, 120);
  EXPECT_EQ(failed, solver.failures());
  EXPECT_EQ(timed_out, solver.timeouts());
  EXPECT_EQ(solved + failed + timed_out, 10000);
}

TEST(FaultyQpSolver, FailsEverySolveInsideAWindowOnly) {
  FaultyQpSolver solver(solvers::MakeQpSolver("analytic"), {0.0, 0.0, {{1.0, 0.5}}}, 11);
  const solvers::QpProblem problem = BoxProblem();
  for (double t : {0.0, 0.99, 1.0, 1.25, 1.49, 1.5, 2.0}) {
    solver.set_time(t);
    const bool inside = t >= 1.0 && t < 1.5;
    EXPECT_EQ(solver.Solve(problem).ok(), !inside) << "t = " << t;
  }
}

}  // namespace
}  // namespace cbfnav::sim
