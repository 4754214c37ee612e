#pragma once

#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "cbfnav/core/barriers/descending_cbf.h"
#include "cbfnav/core/barriers/visual_locking_cbf.h"
#include "cbfnav/core/filters/safety_filter.h"
#include "cbfnav/core/frames/relative_pose.h"
#include "cbfnav/core/mission/mission_params.h"
#include "cbfnav/core/mission/mission_phase.h"

namespace cbfnav::core {

/// A robot frame's latest valid pose and the time it was measured.
struct StampedFramePose {
  FramePose pose;
  double stamp_s = 0.0;
};

/// What the mission sees at one position-loop step.
struct MissionObservation {
  double t_s = 0.0;
  std::optional<StampedFramePose> base;    ///< W in D, the newest valid one; none if never seen
  std::optional<StampedFramePose> target;  ///< T in D, the newest valid one; none if never seen
  Eigen::Vector3d v_D = Eigen::Vector3d::Zero();  ///< the drone's velocity in D (IMU), m/s
};

/// The frame a mission velocity is expressed in.
enum class VelocityFrame {
  kBody,    ///< D: take-off and ascending (p_W' = R_W^D u*, eq. des_vel)
  kTarget,  ///< T: approaching, landing, touchdown (p_T' = u*)
};

/// The frame whose x axis the desired heading refers to.
enum class HeadingFrame { kBase, kTarget };

struct PhaseSwitch {
  double t_s = 0.0;
  MissionPhase from = MissionPhase::kTakeOff;
  MissionPhase to = MissionPhase::kTakeOff;
  DescendingCbfParams dcbf;  ///< the K1, K2, K3 set at this switch (meaningful into kApproaching
                             ///< and kLanding)
  Eigen::Vector3d p_T_D = Eigen::Vector3d::Zero();  ///< the switching state, when in frame T
};

/// The mission's command for one position-loop step: the velocity to track and its diagnostics.
struct MissionCommand {
  MissionPhase phase = MissionPhase::kTakeOff;
  VelocityFrame frame = VelocityFrame::kBody;
  Eigen::Vector3d u_nom = Eigen::Vector3d::Zero();  ///< pseudo virtual velocity input, m/s
  Eigen::Vector3d u = Eigen::Vector3d::Zero();      ///< velocity to track, in `frame`, m/s
  HeadingFrame heading_frame = HeadingFrame::kBase;
  double yaw_des_rad = 0.0;  ///< desired yaw of D about the heading frame's z axis
  double thrust_scale = 1.0; ///< 1 in flight; ramps to 0 after touchdown contact
  PoseLossResponse pose_loss = PoseLossResponse::kNone;
  bool filtered = false;     ///< u came from the safety filter (a fresh pose and a barrier)
  FilterResult filter;       ///< the filter's diagnostics when `filtered`
  std::optional<double> h_v; ///< VCBF value this step, when evaluated
  std::optional<double> h_d; ///< DCBF value this step, when evaluated
  bool switched = false;     ///< the phase changed this step (see Mission::switches())
};

/// Everything the phase machine's transitions depend on, computed once per step.
struct MissionGuardValues {
  double takeoff_altitude_m = 0;    ///< the take-off guard's threshold (from the params)
  bool base_fresh = false;          ///< a base pose newer than the timeout
  bool target_fresh = false;        ///< a target pose newer than the timeout
  double altitude_over_base_m = 0;  ///< from the base pose (meaningful when base_fresh)
  bool in_focus_region = false;     ///< within focus_radius_m of the focus point
  bool heading_aligned = false;     ///< yaw in T within heading_tolerance_rad
  bool in_landing_region = false;   ///< at or below the landing altitude (+ tolerance)
  /// Landing: the drone is outside the funnel's ring (by funnel_abort_ratio), where the DCBF
  /// pushes it away from the target's axis.
  bool outside_landing_funnel = false;
  /// Landing: no target pose newer than landing_loss_abort_s.
  bool target_lost_in_landing = false;
  bool thrust_ramp_done = false;    ///< touchdown: the thrust has reached zero
};

/// The switched-CBF mission of the paper: the phase machine with each phase's frame, nominal
/// velocity, barrier and exit guard, and the pose-loss policy. One Step() per position-loop
/// period; no allocation (once the switch log's reserve is used, a switch may allocate), no
/// exception, never a non-finite command.
///
/// Pose-loss policy (a pose older than pose_timeout_s is never flown on):
///  - take-off climbs on the IMU until the base is tracked (no pose needed to go up);
///  - ascending and approaching hold (zero velocity), and climb after climb_after_s to widen the
///    camera's footprint (up to max_altitude_m);
///  - landing holds, and after landing_loss_abort_s aborts to approaching, re-parameterizing the DCBF for the focus altitude from the
///    last state, which lifts the drone back toward the focus region (it also aborts when the
///    drone has drifted outside the landing funnel's ring, where the DCBF pushes outward);
///  - touchdown is committed and needs no pose.
class Mission {
 public:
  /// Throws std::invalid_argument when params.Validate() fails or `filter` is null.
  Mission(const MissionParams& params, std::unique_ptr<SafetyFilter> filter);

  /// Back to take-off with an empty switch log.
  void Reset();

  /// Advances the phase machine and computes this step's command.
  const MissionCommand& Step(const MissionObservation& observation);

  MissionPhase phase() const { return phase_; }
  const DescendingCbfParams& dcbf_params() const { return dcbf_.params(); }
  const std::vector<PhaseSwitch>& switches() const { return switches_; }
  const MissionParams& params() const { return params_; }
  const SafetyFilter& filter() const { return *filter_; }

 private:
  MissionGuardValues EvaluateGuards(const MissionObservation& observation);
  void Enter(MissionPhase next, const MissionObservation& observation);
  void Command(const MissionObservation& observation, const MissionGuardValues& guards);
  void CommandInFrame(const std::optional<StampedFramePose>& pose, double t_s,
                      const Eigen::Vector3d& u_nom, const BarrierFunction& barrier,
                      const Eigen::Vector3d& barrier_argument, double alpha);
  void CommandTouchdown(const MissionObservation& observation);
  PoseLossResponse LossResponse(const std::optional<StampedFramePose>& pose, double t_s) const;

  MissionParams params_;
  std::unique_ptr<SafetyFilter> filter_;
  VisualLockingCbf vcbf_;
  DescendingCbf dcbf_;
  MissionPhase phase_ = MissionPhase::kTakeOff;
  MissionCommand command_;
  std::vector<PhaseSwitch> switches_;
  // Touchdown: the descent starts once centred; the land detector fires after the descent was
  // seen and then no vertical motion for land_detect_time_s.
  bool descent_started_ = false;
  double touchdown_entered_s_ = 0.0;
  bool descent_seen_ = false;
  std::optional<double> still_since_s_;
  std::optional<double> contact_since_s_;
  std::optional<double> outside_funnel_since_s_;
  double last_altitude_m_ = 0.0;  // last known altitude above the phase's frame, m
};

/// The mission's transitions, all in one place: the phase that follows `phase` given `guards`.
MissionPhase NextPhase(MissionPhase phase, const MissionGuardValues& guards);

/// Yaw of D about the z axis of a frame F, from F's rotation seen in D (R_D^F), rad in (-pi, pi].
double YawOfBodyIn(const FramePose& frame_in_D);

}  // namespace cbfnav::core
