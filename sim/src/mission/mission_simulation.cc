#include "cbfnav/sim/mission/mission_simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "cbfnav/sim/plant/denormals.h"
#include "mission_flight.h"

namespace cbfnav::sim {

void RecordNavigatorCounts(const core::RelativeNavigator& navigator, MissionResult* result) {
  result->poses_rejected = navigator.rejected_count();
  result->poses_invalid = navigator.invalid_count();
  result->poses_out_of_order = navigator.out_of_order_count();
  result->imu_samples_rejected = navigator.rejected_imu_count();
}

TrajectoryRow OnboardRow(double t_s, const core::Autopilot& autopilot,
                         const core::AutopilotOutput& out) {
  const core::MissionCommand& command = autopilot.mission_command();
  TrajectoryRow row;
  row.t_s = t_s;
  row.phase = command.phase;
  if (auto p_W_D = autopilot.navigator().PositionInFrame(core::RobotFrame::kBase)) {
    row.p_W_D_est = *p_W_D;
  }
  if (auto p_T_D = autopilot.navigator().PositionInFrame(core::RobotFrame::kTarget)) {
    row.p_T_D_est = *p_T_D;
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
  row.pose_trusted = command.pose_trusted;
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
  const ScopedFlushDenormals flush_denormals;
  const auto wall_start = std::chrono::steady_clock::now();
  MissionResult result;
  internal::MissionFlight flight(scenario_, std::move(observer), &result);
  const auto steps_per_progress = static_cast<long>(std::llround(1.0 / flight.dt_s()));  // 1 s
  for (long step = 0;; ++step) {
    const core::AutopilotOutput& out = flight.Control();
    if (out.position_step) flight.RecordPositionStep(out);
    if (progress && step % steps_per_progress == 0) progress(flight.Progress());
    flight.Advance(out);
    if (flight.Ended()) break;
  }
  flight.Summarize();
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  result.real_time_factor = flight.time_s() / std::max(result.wall_time_s, 1e-9);
  return result;
}

}  // namespace cbfnav::sim
