#include "offboard_flight_log.h"

#include <cmath>

#include "link_timing.h"

namespace cbfnav::app {
namespace {

const Eigen::Vector3d kUnknown = Eigen::Vector3d::Constant(NAN);

nlohmann::json StatsJson(const IntervalStats& s) {
  return {{"count", s.count}, {"mean_s", s.mean_s}, {"median_s", s.median_s},
          {"p99_s", s.p99_s}, {"max_s", s.max_s},   {"std_s", s.std_s}};
}

}  // namespace

OffboardFlightLog::OffboardFlightLog(const sim::MissionScenario& scenario,
                                     const core::Autopilot& autopilot)
    : scenario_(scenario), autopilot_(autopilot) {}

void OffboardFlightLog::OnFrame(double t_s, bool exact) {
  frame_times_s_.push_back(t_s);
  exact_frames_ += exact ? 1 : 0;
}

void OffboardFlightLog::OnCameraEnd(long frames, long bad_frames) {
  frames_ = frames;
  bad_frames_ = bad_frames;
}

void OffboardFlightLog::OnPositionStep(double t_s, const core::AutopilotOutput& out,
                                       const AttitudeSetpoint& setpoint) {
  const core::MissionCommand& command = autopilot_.mission_command();
  sim::TrajectoryRow row = sim::OnboardRow(t_s, autopilot_, out);
  row.p_W_D_true = row.p_T_D_true = row.p_D_W_true = row.v_W_true = kUnknown;  // onboard: no truth
  row.h_v_true = row.h_d_true = NAN;
  row.wind_speed_mps = NAN;  // not measured onboard
  thrust_normalized_.push_back(setpoint.normalized);
  const double period = 1.0 / scenario_.autopilot.position_rate_hz;
  const std::string phase(core::ToString(command.phase));
  result_.phase_time_s[phase] += period;
  if (command.pose_loss != core::PoseLossResponse::kNone) result_.pose_lost_s[phase] += period;
  if (command.pose_trusted) {
    solve_times_s_.push_back(row.solve_time_s);
    ++result_.filter_status_counts[std::string(core::ToString(row.filter_status))];
    ++result_.qp_status_counts[std::string(solvers::ToString(row.qp_status))];
    if (row.fallback_used) ++result_.fallback_events;
    else if (row.filter_status == core::FilterStatus::kFilterFailed) ++result_.backend_hold_events;
  }
  result_.rows.push_back(row);
}

void OffboardFlightLog::OnSetpointSent(double t_s, const std::vector<double>& exposures_s) {
  setpoint_times_s_.push_back(t_s);
  for (const double e : exposures_s) latencies_s_.push_back(t_s - e);
}

bool OffboardFlightLog::ProgressDue(double t_s) {
  if (t_s < next_progress_s_) return false;
  next_progress_s_ = t_s + 1.0;
  return true;
}

sim::MissionResult OffboardFlightLog::Finish(double t_end_s) {
  sim::MissionResult r = result_;
  const bool landed = autopilot_.mission().phase() == core::MissionPhase::kLanded;
  r.outcome = landed ? "landed" : "stopped";
  r.landed = landed;  // by the mission's land detector; the truth, when merged, decides
  r.mission_time_s = r.rows.empty() ? 0.0 : r.rows.back().t_s - r.rows.front().t_s;
  r.switches = autopilot_.mission().switches();
  const IntervalStats solve = Stats(solve_times_s_);
  r.solve_time = {solve.median_s, solve.p99_s, solve.max_s, solve.count};
  r.position_overruns = autopilot_.overruns();
  sim::RecordNavigatorCounts(autopilot_.navigator(), &r);
  r.camera_frames = static_cast<int>(frame_times_s_.size());
  (void)t_end_s;
  return r;
}

nlohmann::json OffboardFlightLog::Json(const OffboardSession& session,
                                       const mavlink::Connection& link, double speed,
                                       bool dry_run) const {
  const IntervalStats frames = Intervals(frame_times_s_);
  const double span = frame_times_s_.size() > 1 ? frame_times_s_.back() - frame_times_s_.front() : 0.0;
  return {
      {"state", ToString(session.state())},
      {"error", session.error()},
      {"dry_run", dry_run},
      {"speed", speed},
      {"latency_exposure_to_command_s", StatsJson(Stats(latencies_s_))},
      {"setpoint_interval_s", StatsJson(Intervals(setpoint_times_s_))},
      {"setpoints_sent", static_cast<long>(setpoint_times_s_.size())},
      {"frames_received", static_cast<long>(frame_times_s_.size())},
      {"frames_with_exposure_time", exact_frames_},
      {"frames_bad_size", bad_frames_},
      {"frame_rate_hz", span > 0.0 ? static_cast<double>(frame_times_s_.size() - 1) / span : 0.0},
      {"frame_interval_s", StatsJson(frames)},
      {"messages_sent", link.sent()},
      {"send_failures", link.send_failures()},
      {"decoder", DecoderJson(link.stats())},
  };
}

}  // namespace cbfnav::app
