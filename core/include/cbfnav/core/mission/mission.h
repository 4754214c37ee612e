#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "cbfnav/core/barriers/barrier_function.h"
#include "cbfnav/core/barriers/descending_cbf.h"
#include "cbfnav/core/filters/passthrough_filter.h"
#include "cbfnav/core/filters/safety_filter.h"
#include "cbfnav/core/frames/relative_pose.h"
#include "cbfnav/core/mission/mission_guards.h"
#include "cbfnav/core/mission/mission_params.h"
#include "cbfnav/core/mission/mission_phase.h"

namespace cbfnav::core {

/// A robot frame's pose now and the time it was last measured.
struct StampedFramePose {
  FramePose pose;
  double stamp_s = 0.0;
  /// The navigator's 1-sigma uncertainty of the drone's position in the frame now, m (the
  /// largest axis): it grows while the frame is not seen.
  double position_sigma_m = 0.0;
  /// False while the frame rests only on an assumed pose (the drone's place on the base before
  /// the camera has seen it: AutopilotParams::start_on_base), not on a marker.
  bool from_markers = true;
};

/// What the mission sees at one position-loop step.
struct MissionObservation {
  double t_s = 0.0;
  /// W in D, the newest valid pose propagated to now by the IMU (stamped with its measurement
  /// time); none if never seen.
  std::optional<StampedFramePose> base;
  std::optional<StampedFramePose> target;  ///< T in D, likewise
  Eigen::Vector3d v_D = Eigen::Vector3d::Zero();  ///< the drone's velocity in D (IMU), m/s
  /// How far the drone has climbed since its first IMU sample, m: the navigator's height, dead
  /// reckoned and held by the barometer when there is one. The altitude the ceiling uses before
  /// the base is first seen, and the failsafe's.
  double climb_m = 0.0;
  /// The angle between the body's z axis and that of the frame the poses are seen from (the
  /// autopilot's smoothed body frame), rad: how far the camera's axis is from where the mission
  /// believes it is.
  double tilt_deviation_rad = 0.0;
  /// |v - u*| at this step, the velocity tracker's error against the last command, m/s.
  double tracking_error_mps = 0.0;
  /// The body's (and so the camera's) actual attitude seen from the frame the poses are seen
  /// from, R_D^Dbar, and the gyroscope's body rate in D, rad/s: what a barrier of the camera's
  /// view needs (BarrierContext; docs/rect_fov.md). The paper's barriers ignore both.
  Eigen::Matrix3d R_D_Dbar = Eigen::Matrix3d::Identity();
  Eigen::Vector3d omega_D = Eigen::Vector3d::Zero();
  /// The velocity tracker's last force and command, in Dbar's axes, and its gain K_v: what the
  /// tilt a new command will cause is predicted from (tilt_prediction.h). Zero before the first.
  Eigen::Vector3d tracker_force_Dbar_N = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_command_Dbar_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d tracker_gain_Ns_per_m = Eigen::Vector3d::Zero();
  /// The force the tracker would command with no velocity error, m_hat G + d_hat, in Dbar's
  /// axes, N: the hover attitude in the wind it has estimated. Zero before the first command.
  Eigen::Vector3d hover_force_Dbar_N = Eigen::Vector3d::Zero();
};

/// The frame a mission velocity is expressed in.
enum class VelocityFrame {
  kBody,    ///< D: take-off and ascending (p_W' = R_W^D u*, eq. des_vel)
  kTarget,  ///< T: approaching, landing, touchdown on the target (p_T' = u*)
  kBase,    ///< W (level): approaching, landing and touchdown on the base when returning
};

/// The frame whose x axis the desired heading refers to.
enum class HeadingFrame { kBase, kTarget };

struct PhaseSwitch {
  double t_s = 0.0;
  MissionPhase from = MissionPhase::kTakeOff;
  MissionPhase to = MissionPhase::kTakeOff;
  LandingSite site = LandingSite::kTarget;  ///< where the phase switched to leads
  DescendingCbfParams dcbf;  ///< the K1, K2, K3 set at this switch (meaningful into kApproaching
                             ///< and kLanding)
  /// The switching state: the drone in the site's frame (T, or W on return), when known.
  Eigen::Vector3d p_site_D = Eigen::Vector3d::Zero();
};

/// The mission's command for one position-loop step: the velocity to track and its diagnostics.
struct MissionCommand {
  MissionPhase phase = MissionPhase::kTakeOff;
  LandingSite site = LandingSite::kTarget;
  VelocityFrame frame = VelocityFrame::kBody;
  Eigen::Vector3d u_nom = Eigen::Vector3d::Zero();  ///< pseudo virtual velocity input, m/s
  Eigen::Vector3d u = Eigen::Vector3d::Zero();      ///< velocity to track, in `frame`, m/s
  HeadingFrame heading_frame = HeadingFrame::kBase;
  double yaw_des_rad = 0.0;  ///< desired yaw of D about the heading frame's z axis
  double thrust_scale = 1.0; ///< 1 in flight; ramps to 0 after touchdown contact
  PoseLossResponse pose_loss = PoseLossResponse::kNone;
  /// The pose was fresh, or its IMU-propagated estimate still trusted (pose_loss kNone or
  /// kPropagated), so u went through the safety filter: true even when the filter held (its
  /// status says so), false while the pose-loss policy holds, climbs or descends in place.
  bool pose_trusted = false;
  FilterResult filter;       ///< the filter's diagnostics when `pose_trusted`
  std::optional<double> h_v; ///< VCBF value this step, when evaluated
  std::optional<double> h_d; ///< DCBF value this step, when evaluated
  double altitude_m = 0.0;   ///< the altitude the ceiling used, m
  bool switched = false;     ///< the phase changed this step (see Mission::switches())
  /// The tilt-predicted rows conflicted with the others and this step was filtered without
  /// them (tilt_prediction).
  bool predicted_rows_dropped = false;
};

/// The switched-CBF mission of the paper: the phase machine with each phase's frame, nominal
/// velocity, barrier and exit guard, the ceiling, and the pose-loss policy. One Step() per
/// position-loop period; no allocation, no exception, never a non-finite command.
///
/// Pose-loss policy (docs/mission.md): a pose older than pose_timeout_s is not fresh; up to
/// pose_trust_s its IMU-propagated estimate is still flown on, filtered; after that the drone
/// holds, then climbs (never above max_altitude_m) to widen the camera's footprint, and after
/// failsafe_after_s at the ceiling without a pose it descends in place (kFailsafe). Landing
/// aborts to approaching after landing_loss_abort_s without a fresh pose (or when the drone
/// leaves the funnel's ring), re-parameterizing the DCBF for the focus altitude. Touchdown is
/// committed and needs no pose. An ascent that stalls at the ceiling without a target in view
/// returns to land on the base.
class Mission {
 public:
  /// Phase switches logged without allocation; later ones are counted (switches_dropped()).
  static constexpr std::size_t kSwitchLogCapacity = 256;

  /// Makes the barriers params names (mission_barriers.h). Throws std::invalid_argument when
  /// params.Validate() fails or `filter` is null.
  Mission(const MissionParams& params, std::unique_ptr<SafetyFilter> filter);

  /// Back to take-off with an empty switch log.
  void Reset();

  /// Advances the phase machine and computes this step's command.
  const MissionCommand& Step(const MissionObservation& observation);

  MissionPhase phase() const { return phase_; }
  LandingSite site() const { return site_; }
  /// The failsafe descent was entered (the mission then ends wherever the drone comes down).
  bool failsafe_engaged() const { return failsafe_engaged_; }
  /// The funnel gains of eq. (K1_K2) set at the last switch (K3 = the focus altitude before).
  const DescendingCbfParams& dcbf_params() const { return dcbf_params_; }
  const BarrierFunction& ascending_barrier() const { return *ascending_barrier_; }
  const BarrierFunction& descending_barrier() const { return *descending_barrier_; }
  const std::vector<PhaseSwitch>& switches() const { return switches_; }
  /// Switches beyond kSwitchLogCapacity, not logged.
  int switches_dropped() const { return switches_dropped_; }
  const MissionParams& params() const { return params_; }
  const SafetyFilter& filter() const { return *filter_; }

  /// The fastest climb the ceiling allows at `altitude_m`, m/s (>= 0).
  double MaxClimbSpeed(double altitude_m) const;
  // Taking off without ever having seen the base (blind_takeoff_ceiling_m applies).
  bool BlindTakeOff() const;
  // The ceiling this step: max_altitude_m, or lower while taking off blind.
  double Ceiling() const;

 private:
  MissionGuardValues EvaluateGuards(const MissionObservation& observation);
  void EvaluateSiteGuards(const MissionObservation& observation, MissionGuardValues* g);
  void EvaluateAscentGuards(const MissionObservation& observation, MissionGuardValues* g);
  /// Every corner of the target's marker switch_image_margin_rad inside each image edge, in
  /// the image of the camera turned to the switch's axis.
  bool TargetWellInsideTheImage(const MissionObservation& observation);
  /// The target's angle that the switching guard compares with switch_max_off_axis_rad.
  double SwitchOffAxisAngle(const MissionObservation& observation) const;
  /// The switch judged on the body's axis: switch_off_axis_from is body, or at the ceiling.
  bool SwitchJudgedOnTheBodyAxis() const;
  /// The axis switch_off_axis_from names (vertical or hover), in Dbar's axes.
  Eigen::Vector3d SwitchAxisInDbar(const MissionObservation& observation) const;
  // The switching guard's tracking test (switch_max_tracking_error_mps), with its time limit.
  bool TrackerSettled(const MissionObservation& observation);
  void Enter(const PhaseTransition& next, const MissionObservation& observation);
  void Command(const MissionObservation& observation);
  /// The pose-loss policy, then (pose trusted) the filter; outside_safe_set: the passthrough
  /// instead, the nominal clipped to the box (take-off while its barrier is below zero).
  void CommandInFrame(const std::optional<StampedFramePose>& pose, double t_s,
                      const Eigen::Vector3d& u_nom, const BarrierFunction& barrier,
                      const Eigen::Vector3d& barrier_argument, const BarrierContext& context,
                      double alpha, double h_margin, double disturbance_mps,
                      bool outside_safe_set = false);
  /// The robust margins' running estimates (RobustMarginParams), updated every step.
  void TrackMargins(const MissionObservation& observation);
  /// The robust condition's h margin m and disturbance bound delta at t_s; 0 when it is off.
  double TiltMargin(double t_s) const;
  double DisturbanceBound(double t_s) const;
  /// The target marker's rect_fov rows (descending_fov_rows) into extra_rows_.
  void AddTargetFovRows(const MissionObservation& observation, const FramePose& target_in_Dbar);
  /// `barrier`'s rows of the target's marker as the camera sees it now (docs/rect_fov.md): its
  /// origin from the drone in T's axes, the camera's true attitude in T, the body rate.
  /// The target marker's rows at the attitude the command will tilt the drone to
  /// (tilt_prediction) into extra_rows_: for each image edge, its nearest corner's.
  void AddTiltPredictedRows(const MissionObservation& observation,
                            const FramePose& target_in_Dbar);
  static void EvaluateTargetImageRows(const BarrierFunction& barrier,
                                      const MissionObservation& observation,
                                      const Eigen::Matrix3d& R_D_Dbar,
                                      const FramePose& target_in_Dbar, BarrierRows* rows);
  void CommandTouchdown(const MissionObservation& observation);
  void CommandFailsafe(const MissionObservation& observation);
  void DetectContact(const MissionObservation& observation);
  PoseLossResponse LossResponse(const std::optional<StampedFramePose>& pose, double t_s) const;
  /// The altitude above the frame the phase flies on (see MissionParams::max_altitude_m).
  double FlownAltitude(const MissionObservation& observation) const;
  bool AtCeiling() const;
  /// The pose the current phase flies on: the base while taking off and ascending, the site after.
  const std::optional<StampedFramePose>& FlownFrame(const MissionObservation& observation) const;
  const std::optional<StampedFramePose>& Site(const MissionObservation& observation) const;

  MissionParams params_;
  std::unique_ptr<SafetyFilter> filter_;
  std::unique_ptr<BarrierFunction> ascending_barrier_;   // take-off and ascending
  std::unique_ptr<BarrierFunction> takeoff_barrier_;     // take-off instead, when not null
  std::unique_ptr<BarrierFunction> descending_fov_;      // the target marker's rows, or null
  std::unique_ptr<BarrierFunction> switch_image_;        // the switching guard's, or null
  BarrierRows switch_image_rows_;
  // The switch to approaching the target took it by the switching guard's tests, not after a
  // stalled ascent (the tilt-predicted rows apply only then).
  bool approach_took_target_in_view_ = false;
  bool turned_to_ascend_ = false;  // take-off is high enough to turn to the ascent's heading
  FilterRows<CbfRow> extra_rows_;  // this step's rows beside the barrier's
  BarrierRows fov_rows_;           // the target marker's rows before their robust form
  std::unique_ptr<BarrierFunction> tilt_image_;  // the tilt-predicted rows' barrier, or null
  BarrierRows tilt_rows_;          // its rows at the attitude now
  BarrierRows takeoff_rows_;       // the take-off barrier's row, to see if it holds
  PassthroughFilter passthrough_;  // take-off's filter while that row is below zero
  int predicted_rows_ = 0;         // how many of extra_rows_, at its end, are tilt-predicted
  std::unique_ptr<BarrierFunction> descending_barrier_;  // approaching and landing
  DescendingCbfParams dcbf_params_;  // the switching rule's gains, handed to descending_barrier_
  MissionPhase phase_ = MissionPhase::kTakeOff;
  LandingSite site_ = LandingSite::kTarget;
  MissionCommand command_;
  RunningMax tilt_deviation_rad_;
  RunningMax tracking_error_mps_;
  std::vector<PhaseSwitch> switches_;
  int switches_dropped_ = 0;
  double altitude_m_ = 0.0;  // this step's FlownAltitude
  bool base_seen_ = false;   // the navigator has placed the base at least once
  VelocityFrame failsafe_frame_ = VelocityFrame::kBase;
  bool failsafe_engaged_ = false;
  // Ascending: the target's consecutive frames, and the farthest the drone got from the base
  // along the a-priori direction and when.
  int target_streak_ = 0;
  double target_streak_stamp_s_ = -1.0;
  bool target_tracked_once_ = false;
  std::optional<double> farthest_m_;
  double farthest_since_s_ = 0.0;
  // Since when the target has passed every switching test but the tracker's.
  std::optional<double> switchable_but_tracking_since_s_;
  // Without a pose to fly on at the ceiling since.
  std::optional<double> lost_at_ceiling_since_s_;
  // Touchdown: the descent starts once centred; the land detector fires after the descent was
  // seen and then no vertical motion for land_detect_time_s.
  bool descent_started_ = false;
  double touchdown_entered_s_ = 0.0;
  bool descent_seen_ = false;
  std::optional<double> still_since_s_;
  std::optional<double> contact_since_s_;
  std::optional<double> outside_funnel_since_s_;
};

/// Yaw of D about the z axis of a frame F, from F's rotation seen in D (R_D^F), rad in (-pi, pi].
double YawOfBodyIn(const FramePose& frame_in_D);

}  // namespace cbfnav::core
