#include "mission_flight.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "cbfnav/core/filters/cbf_qp_filter.h"
#include "cbfnav/core/mission/mission_barriers.h"
#include "cbfnav/sim/sensors/ideal_pose_sensor.h"

namespace cbfnav::sim::internal {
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

WindParams SeededWind(const MissionScenario& s) {
  WindParams params = s.sim.wind;
  params.seed = DeriveSeed(s.seed, kWindSeed);
  return params;
}

ImuParams SeededImu(const MissionScenario& s) {
  ImuParams params = s.sim.imu;
  params.seed = DeriveSeed(s.seed, kImuSeed);
  return params;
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

// The real camera (ideal sensing has none: the mission's camera model stands in).
const estimation::CameraModel& RealCamera(const MissionScenario& s) {
  return s.sensing == Sensing::kCamera && s.camera.true_camera.has_value() ? *s.camera.true_camera
                                                                          : s.camera.camera;
}

void RecordFilterEvent(const TrajectoryRow& row, const core::FilterResult& filter,
                       MissionResult* result) {
  if (filter.fallback_used) {
    ++result->fallback_events;
  } else if (filter.status == core::FilterStatus::kFilterFailed) {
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

// The outer corners of the layout the phase keeps in view, in the real image (base while
// climbing, target while descending to it).
std::array<Eigen::Vector2d, 4> ProtectedCornersPx(const MarkerVisibility& visibility,
                                                  const Eigen::Isometry3d& T_W_D,
                                                  MissionPhase phase) {
  switch (phase) {
    case MissionPhase::kTakeOff:
    case MissionPhase::kAscending:
      return visibility.BaseOuterCornersPx(T_W_D);
    case MissionPhase::kApproaching:
    case MissionPhase::kLanding:
    case MissionPhase::kTouchdown:
      return visibility.TargetOuterCornersPx(T_W_D);
    default:
      return TrajectoryRow::NanCorners();
  }
}

// The barrier's value at the true state: the smallest of its rows, with the true body frame for
// the camera's (camera axes are body axes) and R_D^W to place what is fixed in W.
double TrueValue(const core::BarrierFunction& barrier, const Eigen::Vector3d& p_D_W,
                 const Eigen::Matrix3d& R_D_W) {
  core::BarrierContext context;
  context.R_B_F = R_D_W;
  core::BarrierRows rows;
  barrier.EvaluateRows(p_D_W, context, &rows);
  double h = rows.rows[0].h;
  for (int i = 1; i < rows.size; ++i) h = std::min(h, rows.rows[i].h);
  return h;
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

// The frames a phase flies on (docs/mission.md): take-off the base's; approaching, landing
// and touchdown the site's; ascending (which looks for the target) and the failsafe either.
// Touchdown keeps seeking the site although it is committed: the poses its re-searches find
// centre the last 0.3 m (without them 5 of 100 camera campaign runs landed up to 17 mm further
// off). Resting on the base before lift-off (`resting`: the flight controller's land detector,
// here the contact model) the camera is too close to see a whole marker and its view does not
// change: nothing is sought, and the search stays at its every-N-frames rate.
RelativePoseSource::SoughtFrames FramesSought(const core::MissionCommand& command, bool resting) {
  switch (command.phase) {
    case MissionPhase::kTakeOff:
      return {!resting, false};
    case MissionPhase::kApproaching:
    case MissionPhase::kLanding:
    case MissionPhase::kTouchdown:
      return {command.site == core::LandingSite::kBase, command.site == core::LandingSite::kTarget};
    case MissionPhase::kLanded:
      return {false, false};
    case MissionPhase::kAscending:
    case MissionPhase::kFailsafe:
      break;
  }
  return {};
}

bool OnGround(const QuadrotorPlant& plant) {
  for (int foot = 0; foot < 4; ++foot) {
    if (plant.contact().foot_surface(foot) == Surface::kGround) return true;
  }
  return false;
}

}  // namespace

MissionFlight::MissionFlight(const MissionScenario& scenario,
                             CameraPoseSource::FrameObserver observer, MissionResult* result)
    : s_(scenario),
      result_(result),
      world_(scenario.sim.world),
      plant_(scenario.sim.plant, world_),
      wind_(SeededWind(scenario), plant_.dt_s()),
      gust_(scenario.sim.wind.landing_gust),
      imu_(SeededImu(scenario), scenario.faults, DeriveSeed(scenario.seed, kImuFaultSeed)),
      pose_source_(MakePoseSource(scenario, world_)),
      camera_(dynamic_cast<CameraPoseSource*>(pose_source_.get())),
      filter_(MakeFilter(scenario)),
      autopilot_(scenario.autopilot, std::move(filter_.filter)),
      true_vcbf_(core::MakeAscendingBarrier(scenario.autopilot.mission)),
      true_dcbf_(core::MakeDescendingBarrier(scenario.autopilot.mission)),
      visibility_(RealCamera(scenario), scenario.camera.base_layout,
                  scenario.camera.target_layout, world_) {
  if (camera_ != nullptr && observer) camera_->set_frame_observer(std::move(observer));
  if (s_.faults.AnyPoseFault()) {
    auto faulty = std::make_unique<FaultyPoseSource>(std::move(pose_source_), s_.faults,
                                                     DeriveSeed(s_.seed, kPoseFaultSeed));
    pose_faults_ = faulty.get();
    pose_source_ = std::move(faulty);
  }
  plant_.Reset(
      plant_.RestingState(s_.start_xy_W_m.x(), s_.start_xy_W_m.y(), 0.0, s_.start_yaw_rad));
  result_->rows.reserve(static_cast<std::size_t>(s_.max_time_s * s_.autopilot.position_rate_hz) +
                        16);
  solve_times_.reserve(result_->rows.capacity());
  result_->max_altitude_m = -plant_.state().p_W_D.z();
}

MissionProgress MissionFlight::Progress() const {
  return {plant_.time_s(), autopilot_.mission_command().phase,
          world_.ToTarget(plant_.state().p_W_D)};
}

const core::AutopilotOutput& MissionFlight::Control() {
  const double t = plant_.time_s();
  if (filter_.primary != nullptr) filter_.primary->set_time(t);
  if (const auto sample = imu_.Poll(t, plant_)) autopilot_.OnImu(*sample);
  pose_source_->Seek(
      FramesSought(autopilot_.mission_command(), plant_.contact().feet_in_contact() > 0));
  if (const auto measurement = pose_source_->Poll(t, plant_.state())) {
    autopilot_.OnPose(*measurement);
  }
  return autopilot_.Step(t, plant_.dt_s());
}

void MissionFlight::RecordPositionStep(const core::AutopilotOutput& out) {
  const PlantState& truth = plant_.state();
  const core::MissionCommand& command = autopilot_.mission_command();
  TrajectoryRow row = OnboardRow(plant_.time_s(), autopilot_, out);
  row.p_W_D_true = truth.p_W_D;
  row.p_T_D_true = world_.ToTarget(truth.p_W_D);
  row.p_D_W_true = -(truth.q_W_D.conjugate() * truth.p_W_D);
  row.v_W_true = truth.v_W;
  row.h_v_true = TrueValue(*true_vcbf_, row.p_D_W_true, truth.q_W_D.conjugate().toRotationMatrix());
  true_dcbf_->SetSwitchingParams(autopilot_.mission().dcbf_params());
  // The DCBF's argument is the drone in the landing site's frame: T, or W on return.
  row.h_d_true = true_dcbf_
                     ->Evaluate(command.site == core::LandingSite::kTarget ? row.p_T_D_true
                                                                           : row.p_W_D_true)
                     .h;
  row.wind_speed_mps = WindNow_W().norm();
  row.rotor_speed_radps = out.rotor_speed_radps;

  const double period_s = 1.0 / s_.autopilot.position_rate_hz;
  const std::string_view phase = core::ToString(command.phase);
  result_->phase_time_s[std::string(phase)] += period_s;
  if (command.pose_loss != core::PoseLossResponse::kNone) {
    result_->pose_lost_s[std::string(phase)] += period_s;
  }
  const Eigen::Isometry3d T_W_D = BodyPose(truth);
  RecordMarkersOut(visibility_, T_W_D, command.phase, period_s, result_);
  row.protected_corners_px = ProtectedCornersPx(visibility_, T_W_D, command.phase);
  if (command.phase == MissionPhase::kTakeOff || command.phase == MissionPhase::kAscending) {
    KeepMin(&result_->min_h_v, phase, row.h_v_true);
  }
  if (command.phase == MissionPhase::kApproaching || command.phase == MissionPhase::kLanding) {
    KeepMin(&result_->min_h_d, phase, row.h_d_true);
  }
  if (command.pose_trusted) {
    solve_times_.push_back(row.solve_time_s);
    ++result_->filter_status_counts[std::string(core::ToString(row.filter_status))];
    ++result_->qp_status_counts[std::string(solvers::ToString(row.qp_status))];
    RecordFilterEvent(row, command.filter, result_);
  }
  result_->rows.push_back(row);
}

Eigen::Vector3d MissionFlight::WindNow_W() const {
  const auto gust_W = gust_.VelocityAt(plant_.time_s());
  return gust_W ? Eigen::Vector3d(wind_.velocity_W() + *gust_W) : wind_.velocity_W();
}

void MissionFlight::Advance(const core::AutopilotOutput& out) {
  const double t = plant_.time_s();
  const MissionPhase phase = autopilot_.mission_command().phase;
  if (phase == MissionPhase::kLanding) gust_.Arm(t);
  wind_.Step();
  plant_.Step(out.rotor_speed_radps, WindNow_W());
  result_->max_altitude_m = std::max(result_->max_altitude_m, -plant_.state().p_W_D.z());

  if (phase == MissionPhase::kLanded && !motors_off_s_) motors_off_s_ = t;
  // The landing's touchdown is the first contact once the mission descends to it (a take-off
  // can bounce on the base too).
  const bool landing = phase == MissionPhase::kTouchdown || phase == MissionPhase::kFailsafe ||
                       phase == MissionPhase::kLanded;
  if (landing && !result_->touchdown && plant_.contact().touchdown_count() > touchdowns_before_) {
    result_->touchdown = plant_.contact().last_touchdown();
    RecordNavigatorErrorAtTouchdown();
  }
  if (!landing) touchdowns_before_ = plant_.contact().touchdown_count();
}

void MissionFlight::RecordNavigatorErrorAtTouchdown() {
  const bool on_target = autopilot_.mission().site() == core::LandingSite::kTarget;
  const core::RobotFrame frame = on_target ? core::RobotFrame::kTarget : core::RobotFrame::kBase;
  const core::RelativeNavigator& navigator = autopilot_.navigator();
  const auto estimate = navigator.Frame(frame);
  if (!estimate) return;
  const PlantState& truth = plant_.state();
  const Eigen::Matrix3d R_F_W =
      on_target ? Eigen::Matrix3d(world_.R_W_T().transpose()) : Eigen::Matrix3d::Identity();
  const Eigen::Vector3d p_F_D_true = on_target ? world_.ToTarget(truth.p_W_D) : truth.p_W_D;
  result_->touchdown_nav_position_error_m = (estimate->pose.p_F_D() - p_F_D_true).norm();
  result_->touchdown_nav_velocity_error_mps =
      (navigator.StateIn(frame).v_i - R_F_W * truth.v_W).norm();
}

bool MissionFlight::Ended() {
  const bool on_ground = OnGround(plant_);
  const Eigen::Vector3d z_D_W = plant_.state().q_W_D * Eigen::Vector3d::UnitZ();
  // Reaching the ground is the failsafe's landing, and a crash in every other phase.
  if ((on_ground && !autopilot_.mission().failsafe_engaged()) ||
      z_D_W.z() < std::cos(80.0 * std::numbers::pi / 180.0)) {
    result_->outcome = on_ground ? "crashed" : "flipped";
    return true;
  }
  if (motors_off_s_ && plant_.time_s() - *motors_off_s_ >= s_.settle_after_landing_s) return true;
  if (plant_.time_s() >= s_.max_time_s) {
    result_->outcome = "timeout";
    return true;
  }
  return false;
}

void MissionFlight::Summarize() {
  MissionResult& result = *result_;
  const core::Mission& mission = autopilot_.mission();
  result.mission_time_s = motors_off_s_.value_or(plant_.time_s());
  if (result.touchdown) {
    // From the origin of the site the mission was landing on (W after a return to the base).
    const bool on_base = mission.site() == core::LandingSite::kBase;
    result.landing_error_m =
        (on_base ? result.touchdown->p_W_D : result.touchdown->p_T_D).head<2>().norm();
    result.touchdown_speed_mps = result.touchdown->vertical_speed_mps;
  }
  if (result.outcome.empty()) result.outcome = LandingOutcome(mission, result, plant_);
  result.landed = result.outcome == "landed";
  result.switches = mission.switches();
  result.switches_dropped = mission.switches_dropped();
  result.solve_time = Stats(std::move(solve_times_));
  result.position_overruns = autopilot_.overruns();
  result.rotor_command_replacements = autopilot_.rotor_command_replacements();
  RecordNavigatorCounts(autopilot_.navigator(), &result);
  if (pose_faults_ != nullptr) result.faults_injected = pose_faults_->counts();
  result.faults_injected.nan_imu_samples = imu_.nan_samples();
  if (filter_.primary != nullptr) {
    result.faults_injected.backend_failures = filter_.primary->failures();
    result.faults_injected.backend_timeouts = filter_.primary->timeouts();
  }
  if (filter_.fallback != nullptr) {
    result.faults_injected.fallback_failures = filter_.fallback->failures();
  }
  if (camera_ != nullptr) {
    result.camera_frames = camera_->frames();
    result.camera_full_frames = camera_->full_frames();
    result.camera_whole_renders = camera_->whole_renders();
    result.render_time_s = camera_->render_time_s();
    result.estimate_time_s = camera_->estimate_time_s();
  }
}

}  // namespace cbfnav::sim::internal
