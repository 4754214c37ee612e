#include "cbfnav/sim/mission/mission_simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "cbfnav/core/filters/cbf_qp_filter.h"
#include "cbfnav/core/mission/mission_barriers.h"
#include "cbfnav/sim/faults/faulty_imu.h"
#include "cbfnav/sim/faults/faulty_pose_source.h"
#include "cbfnav/sim/faults/faulty_qp_solver.h"
#include "cbfnav/sim/mission/marker_visibility.h"
#include "cbfnav/sim/plant/denormals.h"
#include "cbfnav/sim/plant/quadrotor_plant.h"
#include "cbfnav/sim/sensors/ideal_pose_sensor.h"
#include "cbfnav/sim/sensors/imu_sensor.h"
#include "cbfnav/sim/wind/dryden_wind.h"

namespace cbfnav::sim {
namespace {

using core::MissionPhase;

// Indices of the random sources, so that adding one never reshuffles the others.
enum SeedIndex : std::uint64_t {
  kWindSeed = 1,
  kImuSeed,
  kPoseSensorSeed,
  kRenderSeed,
  kPoseFaultSeed,
  kImuFaultSeed,
  kBackendFaultSeed,
  kFallbackFaultSeed,
};

TimeStats Stats(std::vector<double> samples) {
  TimeStats stats;
  stats.count = static_cast<int>(samples.size());
  if (samples.empty()) return stats;
  std::sort(samples.begin(), samples.end());
  const auto at = [&](double q) {
    return samples[static_cast<std::size_t>(q * static_cast<double>(samples.size() - 1) + 0.5)];
  };
  stats.median_s = at(0.5);
  stats.p99_s = at(0.99);
  stats.max_s = samples.back();
  return stats;
}

void KeepMin(std::map<std::string, double>* mins, std::string_view phase, double value) {
  const auto [it, inserted] = mins->try_emplace(std::string(phase), value);
  if (!inserted) it->second = std::min(it->second, value);
}

std::unique_ptr<RelativePoseSource> MakePoseSource(const MissionScenario& s, const World& world) {
  if (s.sensing == Sensing::kIdeal) {
    IdealPoseSensorParams params = s.sim.pose_sensor;
    params.seed = DeriveSeed(s.seed, kPoseSensorSeed);
    return std::make_unique<IdealPoseSensor>(params, world);
  }
  CameraSensingParams params = s.camera;
  params.render.seed = DeriveSeed(s.seed, kRenderSeed);
  return std::make_unique<CameraPoseSource>(params, world);
}

// The configured filter; with backend faults, the cbf_qp filter is built here around the
// fault-injecting decorators (the registry builds the same filter without them).
struct SafetyFilterWithFaults {
  std::unique_ptr<core::SafetyFilter> filter;
  FaultyQpSolver* primary = nullptr;   // owned by filter; null without backend faults
  FaultyQpSolver* fallback = nullptr;  // owned by filter; null without fallback faults
};

SafetyFilterWithFaults MakeFilter(const MissionScenario& s) {
  const FaultSpec& f = s.faults;
  if (!f.AnyBackendFault()) return {core::MakeSafetyFilter(s.filter, s.filter_options)};
  SafetyFilterWithFaults out;
  auto primary = std::make_unique<FaultyQpSolver>(
      solvers::MakeQpSolver(s.filter_options.backend, s.filter_options.backend_options),
      FaultyQpSolver::Faults{f.backend_failure_probability, f.backend_timeout_probability,
                             f.backend_failures},
      DeriveSeed(s.seed, kBackendFaultSeed));
  out.primary = primary.get();
  std::unique_ptr<solvers::QpSolver> fallback;
  if (!s.filter_options.fallback_backend.empty()) {
    fallback = solvers::MakeQpSolver(s.filter_options.fallback_backend);
    if (f.fallback_failure_probability > 0.0) {
      auto faulty = std::make_unique<FaultyQpSolver>(
          std::move(fallback), FaultyQpSolver::Faults{f.fallback_failure_probability, 0.0, {}},
          DeriveSeed(s.seed, kFallbackFaultSeed));
      out.fallback = faulty.get();
      fallback = std::move(faulty);
    }
  }
  out.filter = std::make_unique<core::CbfQpFilter>(std::move(primary), std::move(fallback));
  return out;
}

void RecordFilterEvent(const TrajectoryRow& row, const core::FilterResult& filter,
                       MissionResult* result) {
  if (filter.fallback_used) {
    ++result->fallback_events;
  } else if (filter.status == core::FilterStatus::kHold) {
    ++result->backend_hold_events;
  } else {
    return;
  }
  if (result->filter_events.size() < MissionResult::kMaxFilterEvents) {
    result->filter_events.push_back(
        {row.t_s, row.phase, filter.status, filter.qp_status, filter.message});
  }
}

// Adds dt to the phase's time with markers out of the real image (an entry for every phase
// entered, 0 while they stay in view).
void RecordMarkersOut(const MarkerVisibility& visibility, const Eigen::Isometry3d& T_W_D,
                      MissionPhase phase, double dt, MissionResult* result) {
  const std::string name(core::ToString(phase));
  if (visibility.has_base()) {
    result->base_markers_out_s[name] += visibility.BaseInImage(T_W_D) ? 0.0 : dt;
  }
  if (visibility.has_target() &&
      (phase == MissionPhase::kApproaching || phase == MissionPhase::kLanding)) {
    result->target_markers_out_s[name] += visibility.TargetInImage(T_W_D) ? 0.0 : dt;
  }
}

// How a mission that ended at rest ended: on the site it was landing on, or elsewhere.
std::string LandingOutcome(const core::Mission& mission, const MissionResult& result,
                           const QuadrotorPlant& plant) {
  const bool at_rest = mission.phase() == MissionPhase::kLanded &&
                       plant.contact().feet_in_contact() > 0 && result.touchdown.has_value();
  if (!at_rest) return "landed_off_target";
  if (mission.failsafe_engaged()) return "failsafe_landed";
  const Surface surface = result.touchdown->surface;
  if (mission.site() == core::LandingSite::kTarget && surface == Surface::kTargetPlatform) {
    return "landed";
  }
  if (mission.site() == core::LandingSite::kBase && surface == Surface::kBasePlatform) {
    return "returned_to_base";
  }
  return "landed_off_target";
}

}  // namespace

TrajectoryRow OnboardRow(double t_s, const core::Autopilot& autopilot,
                         const core::AutopilotOutput& out) {
  const core::MissionCommand& command = autopilot.mission_command();
  TrajectoryRow row;
  row.t_s = t_s;
  row.phase = command.phase;
  if (auto base = autopilot.navigator().Frame(core::RobotFrame::kBase)) {
    row.p_W_D_est = base->pose.p_F_D();
  }
  if (auto target = autopilot.navigator().Frame(core::RobotFrame::kTarget)) {
    row.p_T_D_est = target->pose.p_F_D();
  }
  row.u_nom = command.u_nom;
  row.u = command.u;
  row.v_des_i = out.v_des_i;
  row.e_i = out.velocity.e_i;
  row.h_v = command.h_v;
  row.h_d = command.h_d;
  row.dcbf = autopilot.mission().dcbf_params();
  row.kappa_hat_N = out.velocity.kappa_hat_N;
  row.m_hat_kg = out.velocity.m_hat_kg;
  row.filtered = command.filtered;
  row.filter_status = command.filter.status;
  row.qp_status = command.filter.qp_status;
  row.fallback_used = command.filter.fallback_used;
  row.solve_time_s = command.filter.solve_time_s;
  row.pose_loss = command.pose_loss;
  return row;
}

std::string_view ToString(Sensing sensing) {
  return sensing == Sensing::kCamera ? "camera" : "ideal";
}

std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t index) {
  // splitmix64 of the pair: independent streams from one user-facing seed.
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ull + index * 0xBF58476D1CE4E5B9ull + 1;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::string MissionScenario::Validate() const {
  if (!(std::isfinite(max_time_s) && max_time_s > 0.0 && max_time_s <= 36000.0)) {
    return "run.max_time_s = " + std::to_string(max_time_s) + " is outside (0, 36000]";
  }
  if (!start_xy_W_m.allFinite() || !std::isfinite(start_yaw_rad)) {
    return "start: position and yaw must be finite";
  }
  if (std::string why = autopilot.Validate(); !why.empty()) return "autopilot." + why;
  if (std::string why = autopilot.mission.Validate(); !why.empty()) return "mission." + why;
  if (sensing == Sensing::kCamera) {
    if (std::string why = camera.Validate(); !why.empty()) return "camera." + why;
  }
  if (std::string why = faults.Validate(); !why.empty()) return "faults." + why;
  if (faults.AnyBackendFault() && filter != "cbf_qp") {
    return "faults: backend faults need filter.name = cbf_qp (the filter is '" + filter + "')";
  }
  if (faults.fallback_failure_probability > 0.0 && filter_options.fallback_backend.empty()) {
    return "faults.fallback_failure_probability = " +
           std::to_string(faults.fallback_failure_probability) +
           ": needs a filter.fallback_backend to fail";
  }
  return {};
}

MissionSimulation::MissionSimulation(const MissionScenario& scenario) : scenario_(scenario) {
  if (std::string why = scenario_.Validate(); !why.empty()) {
    throw std::invalid_argument(scenario_.name + ": " + why);
  }
}

MissionSimulation::~MissionSimulation() = default;

MissionResult MissionSimulation::Run(const std::function<void(const MissionProgress&)>& progress,
                                     CameraPoseSource::FrameObserver observer) {
  const MissionScenario& s = scenario_;
  const ScopedFlushDenormals flush_denormals;
  const auto wall_start = std::chrono::steady_clock::now();

  const World world(s.sim.world);
  QuadrotorPlant plant(s.sim.plant, world);
  WindParams wind_params = s.sim.wind;
  wind_params.seed = DeriveSeed(s.seed, kWindSeed);
  DrydenWind wind(wind_params, plant.dt_s());
  ImuParams imu_params = s.sim.imu;
  imu_params.seed = DeriveSeed(s.seed, kImuSeed);
  FaultyImu imu(imu_params, s.faults, DeriveSeed(s.seed, kImuFaultSeed));
  std::unique_ptr<RelativePoseSource> pose_source = MakePoseSource(s, world);
  auto* camera = dynamic_cast<CameraPoseSource*>(pose_source.get());
  if (camera != nullptr && observer) camera->set_frame_observer(std::move(observer));
  FaultyPoseSource* pose_faults = nullptr;
  if (s.faults.AnyPoseFault()) {
    auto faulty = std::make_unique<FaultyPoseSource>(std::move(pose_source), s.faults,
                                                     DeriveSeed(s.seed, kPoseFaultSeed));
    pose_faults = faulty.get();
    pose_source = std::move(faulty);
  }
  SafetyFilterWithFaults filter = MakeFilter(s);
  core::Autopilot autopilot(s.autopilot, std::move(filter.filter));
  // The mission's barriers at the true state, for the judge.
  const std::unique_ptr<core::BarrierFunction> true_vcbf =
      core::MakeAscendingBarrier(s.autopilot.mission);
  const std::unique_ptr<core::BarrierFunction> true_dcbf =
      core::MakeDescendingBarrier(s.autopilot.mission);
  // The real camera, for the time the markers were out of its image (ideal sensing has none:
  // the mission's camera model stands in).
  const MarkerVisibility visibility(
      s.sensing == Sensing::kCamera ? s.camera.true_camera.value_or(s.camera.camera)
                                    : s.camera.camera,
      s.camera.base_layout, s.camera.target_layout, world);

  plant.Reset(plant.RestingState(s.start_xy_W_m.x(), s.start_xy_W_m.y(), 0.0, s.start_yaw_rad));

  MissionResult result;
  const double dt = plant.dt_s();
  const auto steps_per_progress = static_cast<long>(std::llround(1.0 / dt));  // 1 s
  result.rows.reserve(static_cast<std::size_t>(s.max_time_s *
                                               s.autopilot.position_rate_hz) + 16);
  std::vector<double> solve_times;
  solve_times.reserve(result.rows.capacity());
  std::optional<double> motors_off_s;
  result.max_altitude_m = -plant.state().p_W_D.z();
  int touchdowns_before = 0;
  long step = 0;

  while (true) {
    const double t = plant.time_s();
    const PlantState& truth = plant.state();
    if (filter.primary != nullptr) filter.primary->set_time(t);
    if (const auto sample = imu.Poll(t, plant)) autopilot.OnImu(*sample);
    if (const auto measurement = pose_source->Poll(t, truth)) autopilot.OnPose(*measurement);
    const core::AutopilotOutput& out = autopilot.Step(t, dt);
    const core::MissionCommand& command = autopilot.mission_command();

    if (out.position_step) {
      TrajectoryRow row = OnboardRow(t, autopilot, out);
      row.p_W_D_true = truth.p_W_D;
      row.p_T_D_true = world.ToTarget(truth.p_W_D);
      row.p_D_W_true = -(truth.q_W_D.conjugate() * truth.p_W_D);
      row.v_W_true = truth.v_W;
      row.h_v_true = true_vcbf->Evaluate(row.p_D_W_true).h;
      true_dcbf->SetSwitchingParams(autopilot.mission().dcbf_params());
      // The DCBF's argument is the drone in the landing site's frame: T, or W on return.
      row.h_d_true = true_dcbf
                         ->Evaluate(command.site == core::LandingSite::kTarget ? row.p_T_D_true
                                                                               : row.p_W_D_true)
                         .h;
      row.wind_speed_mps = wind.velocity_W().norm();
      row.rotor_speed_radps = out.rotor_speed_radps;

      const std::string_view phase = core::ToString(command.phase);
      result.phase_time_s[std::string(phase)] += 1.0 / s.autopilot.position_rate_hz;
      if (command.pose_loss != core::PoseLossResponse::kNone) {
        result.pose_lost_s[std::string(phase)] += 1.0 / s.autopilot.position_rate_hz;
      }
      RecordMarkersOut(visibility, BodyPose(truth), command.phase,
                       1.0 / s.autopilot.position_rate_hz, &result);
      if (command.phase == MissionPhase::kTakeOff || command.phase == MissionPhase::kAscending) {
        KeepMin(&result.min_h_v, phase, row.h_v_true);
      }
      if (command.phase == MissionPhase::kApproaching || command.phase == MissionPhase::kLanding) {
        KeepMin(&result.min_h_d, phase, row.h_d_true);
      }
      if (command.filtered) {
        solve_times.push_back(row.solve_time_s);
        ++result.filter_status_counts[std::string(core::ToString(row.filter_status))];
        ++result.qp_status_counts[std::string(solvers::ToString(row.qp_status))];
        RecordFilterEvent(row, command.filter, &result);
      }
      result.rows.push_back(row);
    }
    if (progress && step % steps_per_progress == 0) {
      progress({t, command.phase, world.ToTarget(truth.p_W_D)});
    }

    plant.Step(out.rotor_speed_radps, wind.Step());
    ++step;
    result.max_altitude_m = std::max(result.max_altitude_m, -plant.state().p_W_D.z());

    if (command.phase == MissionPhase::kLanded && !motors_off_s) motors_off_s = t;
    // The landing's touchdown is the first contact once the mission descends to it (a take-off
    // can bounce on the base too).
    const bool landing = command.phase == MissionPhase::kTouchdown ||
                         command.phase == MissionPhase::kFailsafe ||
                         command.phase == MissionPhase::kLanded;
    if (landing && !result.touchdown && plant.contact().touchdown_count() > touchdowns_before) {
      result.touchdown = plant.contact().last_touchdown();
    }
    if (!landing) touchdowns_before = plant.contact().touchdown_count();
    const bool on_ground = [&] {
      for (int foot = 0; foot < 4; ++foot) {
        if (plant.contact().foot_surface(foot) == Surface::kGround) return true;
      }
      return false;
    }();
    const Eigen::Vector3d z_D_W = plant.state().q_W_D * Eigen::Vector3d::UnitZ();
    // Reaching the ground is the failsafe's landing, and a crash in every other phase.
    if ((on_ground && !autopilot.mission().failsafe_engaged()) || z_D_W.z() < std::cos(80.0 * std::numbers::pi / 180.0)) {
      result.outcome = on_ground ? "crashed" : "flipped";
      break;
    }
    if (motors_off_s && plant.time_s() - *motors_off_s >= s.settle_after_landing_s) break;
    if (plant.time_s() >= s.max_time_s) {
      result.outcome = "timeout";
      break;
    }
  }

  result.mission_time_s = motors_off_s.value_or(plant.time_s());
  if (result.touchdown) {
    // From the origin of the site the mission was landing on (W after a return to the base).
    const bool on_base = autopilot.mission().site() == core::LandingSite::kBase;
    result.landing_error_m =
        (on_base ? result.touchdown->p_W_D : result.touchdown->p_T_D).head<2>().norm();
    result.touchdown_speed_mps = result.touchdown->vertical_speed_mps;
  }
  if (result.outcome.empty()) result.outcome = LandingOutcome(autopilot.mission(), result, plant);
  result.landed = result.outcome == "landed";
  result.switches = autopilot.mission().switches();
  result.switches_dropped = autopilot.mission().switches_dropped();
  result.solve_time = Stats(std::move(solve_times));
  result.position_overruns = autopilot.overruns();
  result.rotor_command_replacements = autopilot.rotor_command_replacements();
  const core::RelativeNavigator& navigator = autopilot.navigator();
  result.poses_rejected = navigator.rejected_count();
  result.poses_invalid = navigator.invalid_count();
  result.poses_out_of_order = navigator.out_of_order_count();
  result.imu_samples_rejected = navigator.rejected_imu_count();
  if (pose_faults != nullptr) result.faults_injected = pose_faults->counts();
  result.faults_injected.nan_imu_samples = imu.nan_samples();
  if (filter.primary != nullptr) {
    result.faults_injected.backend_failures = filter.primary->failures();
    result.faults_injected.backend_timeouts = filter.primary->timeouts();
  }
  if (filter.fallback != nullptr) {
    result.faults_injected.fallback_failures = filter.fallback->failures();
  }
  if (camera != nullptr) {
    result.camera_frames = camera->frames();
    result.render_time_s = camera->render_time_s();
    result.estimate_time_s = camera->estimate_time_s();
  }
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  result.real_time_factor = plant.time_s() / std::max(result.wall_time_s, 1e-9);
  return result;
}

}  // namespace cbfnav::sim
