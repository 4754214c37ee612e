#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cbfnav/core/autopilot/autopilot.h"
#include "cbfnav/mavlink/connection.h"
#include "cbfnav/sim/mission/mission_simulation.h"
#include "offboard_adapter.h"
#include "offboard_session.h"

namespace cbfnav::app {

/// What `cbfnav offboard` records of a flight: the trajectory rows cbfnav fly writes (from the
/// navigator's estimates; the true columns stay NaN unless the simulator's truth is merged), the
/// mission's statistics, and the link's timing: latency from exposure to the command that first
/// used the frame, setpoint intervals, the frame rate received.
class OffboardFlightLog {
 public:
  OffboardFlightLog(const sim::MissionScenario& scenario, const core::Autopilot& autopilot);

  /// A camera frame received at vehicle time t_s; `exact`: its exposure time is known (tag and
  /// CAMERA_TRIGGER), else assumed.
  void OnFrame(double t_s, bool exact);
  void OnCameraEnd(long frames, long bad_frames);
  /// A position step of the autopilot, at t_s.
  void OnPositionStep(double t_s, const core::AutopilotOutput& out, const AttitudeSetpoint& setpoint);
  /// A setpoint went out at t_s (vehicle time); `exposures_s`: the frames first used by it.
  void OnSetpointSent(double t_s, const std::vector<double>& exposures_s);
  /// About once a second.
  bool ProgressDue(double t_s);

  /// The mission result as `cbfnav fly` reports it (no truth: no touchdown unless merged later).
  sim::MissionResult Finish(double t_end_s);
  /// summary.json's "offboard" section.
  nlohmann::json Json(const OffboardSession& session, const mavlink::Connection& link,
                      double speed, bool dry_run) const;

 private:
  const sim::MissionScenario& scenario_;
  const core::Autopilot& autopilot_;
  sim::MissionResult result_;
  std::vector<double> solve_times_s_;
  std::vector<double> frame_times_s_;
  std::vector<double> setpoint_times_s_;
  std::vector<double> latencies_s_;
  long exact_frames_ = 0;
  long frames_ = 0;
  long bad_frames_ = 0;
  double next_progress_s_ = 0.0;
  std::vector<double> thrust_normalized_;
};

}  // namespace cbfnav::app
