#pragma once

#include <numbers>
#include <string>

#include <Eigen/Core>

#include "cbfnav/core/barriers/visual_locking_cbf.h"
#include "cbfnav/core/mission/robust_margin.h"
#include "cbfnav/core/mission/tilt_prediction.h"
#include "cbfnav/config/parameter_map.h"

namespace cbfnav::core {

/// The mission's parameters. Defaults are the paper's (the `paper` preset) where it gives them;
/// the others are cbfnav's choices, recorded in docs/deviations.md.
/// The heading the body holds while taking off and ascending.
enum class AscendingHeading {
  /// The base's heading (the paper's: D's axes are W's, u_D is a direction in both).
  kBase,
  /// The camera's wider image axis along the a-priori direction: the body's y axis with the
  /// default mount (the image's width, 90 degrees against 65), so the base's array recedes and
  /// the target comes in along the image's 45 degree half-width (docs/rect_fov.md, "Ascending
  /// along the image's width"). The base's axis nearest u_D is put on its line, either way along
  /// it: the body turns by a quarter turn or not at all, and the base's square array stays
  /// square in the image.
  kWideImageAxis,
};

/// The axis the switching guard measures the target's angle from.
enum class SwitchAxis {
  /// The axis of the frame the poses are seen from (the paper's): it tilts with the drone, so a
  /// braking tilt toward the target flatters the angle.
  kBody,
  /// The vertical of the target's level frame, from the camera to the target's origin: the angle
  /// once the drone flies level.
  kVertical,
  /// The axis the body has while the tracker holds the drone still against the wind it has
  /// estimated (-(m_hat G + d_hat) / |.|), from the camera: the angle once the approach's
  /// accelerations are over.
  kHover,
};

struct MissionParams {
  // Take-off.
  double takeoff_altitude_m = 1.0;       ///< camera-tracked altitude above the base to reach, m

  // The ceiling, in every phase.
  /// Never climb above this, m: above the frame the drone flies in (the base while taking off
  /// and ascending, the landing site after), estimated from its IMU-propagated pose, or from the
  /// IMU's dead-reckoned climb before the base is first seen.
  double max_altitude_m = 2.5;
  /// Before the base is first seen, the take-off climbs blind (on the IMU's dead-reckoned climb)
  /// only this high, m, and at it, still without the base, begins the failsafe descent: a
  /// navigator without a fix drifts (docs/navigation.md), and climbing on it into the wind loses
  /// the vehicle (docs/montecarlo.md, the camera's take-off failures). Negative: up to
  /// max_altitude_m, then failsafe_after_s, as in the other phases.
  double blind_takeoff_ceiling_m = 1.0;
  /// Near the ceiling the climb speed is at most this gain times the distance to it, 1/s: the
  /// admissible box's climb bound shrinks to zero at the ceiling (the box is the vehicle's limit,
  /// so every filtered phase and every reacquisition climb keeps it).
  double ceiling_gain_per_s = 1.0;

  // The barriers, by their names in the registry (barrier_registry.h; mission_barriers.h makes
  // them). The paper's: the VCBF while taking off and ascending, the DCBF after.
  /// The barrier of take-off and ascending. Its argument is the base seen from the drone, p_D^W.
  std::string ascending_barrier = "visual_locking";
  /// Its parameters. "visual_locking" takes its cone from `vcbf` (which the reachability check
  /// and the switching guard use too), so these may not set p_D_C or theta_f_rad for it.
  config::ParameterMap ascending_barrier_params;
  /// The barrier of approaching and landing. Its argument is the drone in the landing site's
  /// frame, p_T^D (p_W^D on return); the switching rule sets its K1, K2, K3 (eq. K1_K2).
  std::string descending_barrier = "descending";
  config::ParameterMap descending_barrier_params;  ///< its parameters at construction

  // Ascending (frame W, VCBF).
  /// A-priori velocity toward the target, m/s: in the body frame at the base's heading (the
  /// paper's u_D; with ascending_heading kBase that is the body frame while ascending).
  Eigen::Vector3d u_D_apriori{1.0, 0.0, 0.0};
  AscendingHeading ascending_heading = AscendingHeading::kBase;
  /// The body's yaw in the base's frame while taking off and ascending, rad: 0 for kBase, and
  /// for kWideImageAxis -pi/2 or 0: the one that puts the line of the body's y axis on the
  /// base's axis nearest u_D_apriori.
  double AscendingYaw() const;
  /// u_D_apriori in the axes of a body at yaw body_yaw_rad in the base's frame (kBase: as given,
  /// the paper's body-frame u_D).
  Eigen::Vector3d AscendingVelocity_D(double body_yaw_rad) const;
  VisualLockingCbfParams vcbf;                 ///< p_D^C and theta_f (paper: 50 deg)
  double alpha_v = 5.0;                        ///< VCBF class-K gain, 1/s (paper: 5)
  /// The robust form of the barriers' conditions (off: the paper's).
  RobustMarginParams robust_margin;
  /// The switch to approaching waits for this many target frames in a row (the paper switches
  /// at the first detection: a detection at the edge of the view, then a loss, committed it).
  int switch_min_frames = 5;
  /// ... with the target at most this far off the camera's axis, rad: flying on brings it toward
  /// the axis, unless the ascent has stalled (then any tracked target is taken).
  double switch_max_off_axis_rad = 25.0 * std::numbers::pi / 180.0;
  /// Which axis that angle is measured from (docs/rect_fov.md, "The approach's start").
  SwitchAxis switch_off_axis_from = SwitchAxis::kBody;
  /// ... and with every corner of the target's marker this far inside each edge of the camera's
  /// rectangular image, rad (rect_fov's edges, docs/rect_fov.md): the approach's first
  /// acceleration tilts the camera, and a marker taken at the image's edge may then leave it.
  /// Negative (the default): no image test, the cone alone (the paper's rule). 6 degrees changed
  /// nothing measurable on the nominal campaign (docs/rect_fov.md), so it stays off.
  double switch_image_margin_rad = -1.0;
  /// ... and the velocity tracker within this of its last command, m/s (the drone not in the
  /// middle of a reversal, whose tilt swing would take the target out of the image;
  /// docs/rect_fov.md, "The approach's start"). Negative: no such test.
  double switch_max_tracking_error_mps = -1.0;
  /// ... for at most this long, s, after the other tests first allowed the switch.
  double switch_max_tracking_wait_s = 0.5;
  /// A stalled ascent approaches a target tracked in switch_min_frames frames in a row once and
  /// seen in some frame within this long, s (with the camera a small far marker at the image's
  /// edge is detected in some frames only); negative: only one tracked now (the streak).
  double switch_held_within_s = 1.0;
  /// The ascent has stalled when, at the ceiling, the drone has got no farther from the base
  /// along the a-priori direction by this much, m, ...
  double ascent_stall_distance_m = 0.1;
  /// ... for this long, s: the VCBF and the ceiling allow no farther, so a target not seen by
  /// then is out of reach and the drone returns to land on the base. (Gusts move the drone about
  /// the cone's edge by decimetres, so the test is on its farthest point, not on the command.)
  double ascent_stall_time_s = 5.0;

  // Approaching and landing (frame T, DCBF).
  double focus_altitude_m = 1.75;    ///< K3 while approaching, m (paper: 1.75)
  double landing_altitude_m = 0.35;  ///< K3 while landing, m (paper: 0.35)
  double focus_radius_m = 0.1;       ///< ball around the focus point that allows landing, m
  double heading_tolerance_rad = 5.0 * std::numbers::pi / 180.0;  ///< yaw error to land
  double alpha_d = 3.5;              ///< DCBF class-K gain, 1/s (paper: 3.5)
  /// Beside the DCBF, rect_fov rows that keep the target marker's corners in the image while
  /// approaching and landing on the target (docs/rect_fov.md; off: the paper's). The marker is
  /// configs/layouts/target_marker.yaml's, the camera the ascending barrier's defaults.
  bool descending_fov_rows = false;
  /// Beside the DCBF, the target marker's image rows at the attitude the command will tilt the
  /// drone to, while approaching the target and seeing it (tilt_prediction.h; off: the paper's).
  TiltPredictionParams tilt_prediction;
  Eigen::Vector3d K_nominal{1.2, 1.2, 1.2};  ///< diagonal of K in u_T = K (p_goal - p_T), 1/s
  /// How close to the landing altitude counts as the landing region, m. The DCBF's safe set
  /// narrows to a point at K3: d metres above it, h_d >= 0 holds only within sqrt(d / (K1 K2))
  /// of the axis, 2.9 cm at 8 cm with the usual K1 K2 = 96 /m (docs/deviations.md, "The landing
  /// region"). Below that the funnel is narrower than a gust moves the drone, and the touchdown's
  /// position hold lands it.
  double landing_region_tolerance_m = 0.08;
  /// The landing funnel's ring radius 1/sqrt(K1) is at least this, m (eq. K1_K2 with
  /// l >= r^2): twice the focus ball, so the drone starts its descent well inside the ring.
  /// Approaching's too: a return to a base seen nearly below would get a ring of centimetres.
  double min_funnel_radius_m = 0.2;
  /// The funnel's ring is put at this many times the switching state's radius (eq. K1_K2 with
  /// l -> ratio^2 l; 1: the paper's rule, the ring through the drone). With the drone on the
  /// ring's crest, h_d = 0 and a gust's outward push puts it on the outer slope, where the DCBF
  /// lets it descend only while moving away from the axis (docs/deviations.md).
  double funnel_ring_ratio = 1.25;
  /// Landing aborts to approaching beyond this many ring radii from the axis ...
  double funnel_abort_ratio = 1.25;
  /// ... seen for this long, s: one wrong detection that slips through the navigator's gate
  /// must not abort a landing (about 6 frames at 30 Hz).
  double funnel_abort_delay_s = 0.2;

  // Touchdown.
  double touchdown_speed_mps = 0.1;  ///< descent speed below the landing region, m/s
  /// Horizontal gain of the touchdown's position hold u_xy = -k p_xy, 1/s. Not the paper's K:
  /// the last 20 cm (from the landing region to the pad) are flown blind to the DCBF, and gusts
  /// push hardest relative to the pad here.
  double touchdown_position_gain_per_s = 3.0;
  /// Touchdown descends once within this of the target's axis (or after the timeout), m.
  double touchdown_alignment_m = 0.01;
  double touchdown_align_timeout_s = 5.0;
  double thrust_ramp_s = 1.0;        ///< time to ramp the thrust to zero after contact, s
  /// Land detector: after the descent has been seen, a vertical speed below this ...
  double land_detect_speed_mps = 0.03;
  double land_detect_time_s = 0.3;  ///< ... for this long means contact, s

  // The admissible velocity box U, symmetric, in the phase's velocity frame (paper: 0.1 m/s).
  Eigen::Vector3d v_max_mps{0.1, 0.1, 0.1};

  // Pose loss.
  double pose_timeout_s = 0.25;  ///< a pose older than this is not fresh, s
  /// A pose not fresh is still flown on, filtered, as the navigator propagates it with the IMU,
  /// while the navigator's 1-sigma position uncertainty in its frame stays within this, m:
  /// moving toward where the frame is brings it back into view ...
  double max_position_sigma_m = 0.1;
  /// ... and at most this long after its last measurement, s (however certain the filter is:
  /// its model is a model).
  double pose_trust_s = 10.0;
  double climb_after_s = 1.0;    ///< pose missing this long (and not trusted): climb, s
  /// At the ceiling without a pose to fly on for this long, the drone gives up and descends in
  /// place on the IMU (the failsafe phase), s.
  double failsafe_after_s = 10.0;
  /// The failsafe's descent speed, m/s: blind, the horizontal dead reckoning drifts (several
  /// cm/s^2 on the MEMS IMU), so the time in the air is what costs; a flight controller's own
  /// land mode descends faster still (PX4's MPC_LAND_SPEED, 0.7 m/s).
  double failsafe_descent_speed_mps = 0.3;
  /// ... down to this height above the start (climb_m), m; then at touchdown_speed_mps: the
  /// start is on the base, and the ground below may be lower by the base's height.
  double failsafe_slow_height_m = 0.3;
  /// Landing holds this long without a fresh target pose before it aborts, s: near the bottom of
  /// the funnel a gust's tilt can take the marker out of the frame for a few frames.
  double landing_loss_abort_s = 1.0;

  /// Empty when valid, otherwise the first bad field, its value and the expected range (for a
  /// barrier: its name and why the registry cannot make it).
  std::string Validate() const;
};

}  // namespace cbfnav::core
