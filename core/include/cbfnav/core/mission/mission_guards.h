#pragma once

#include "cbfnav/core/mission/mission_phase.h"

namespace cbfnav::core {

/// Everything the phase machine's transitions depend on, computed once per step by the mission
/// (docs/mission.md gives each guard's rule).
struct MissionGuardValues {
  double takeoff_altitude_m = 0;    ///< the take-off guard's threshold (from the params)
  bool base_fresh = false;          ///< a base pose newer than the timeout
  double altitude_over_base_m = 0;  ///< from the base pose (meaningful when base_fresh)

  // Ascending: the switch to approaching.
  /// The target was seen in switch_min_frames consecutive frames, the last one fresh ...
  bool target_tracked = false;
  /// Tracked now, or tracked so once and seen in some frame within switch_held_within_s, its
  /// pose still flown on: a small marker far off at the image's edge is detected in some frames
  /// only, and still is the target.
  bool target_held = false;
  /// ... and it is at most switch_max_off_axis_rad off the camera's axis, with every corner of
  /// its marker switch_image_margin_rad inside each edge of the image.
  bool target_switchable = false;
  /// At the ceiling, the filtered command has made no headway for ascent_stall_time_s: the
  /// visual lock and the ceiling allow the drone no farther.
  bool ascent_stalled = false;

  // Approaching and landing, on the landing site's frame (the target, or the base on return).
  bool site_fresh = false;          ///< a site pose newer than the timeout
  bool in_focus_region = false;     ///< within focus_radius_m of the focus point
  bool heading_aligned = false;     ///< yaw in the site's frame within heading_tolerance_rad
  bool in_landing_region = false;   ///< at or below the landing altitude (+ tolerance)
  /// Landing: the drone is outside the funnel's ring (by funnel_abort_ratio) for
  /// funnel_abort_delay_s, where the DCBF pushes it away from the site's axis.
  bool outside_landing_funnel = false;
  /// Landing: no site pose newer than landing_loss_abort_s.
  bool site_lost_in_landing = false;

  /// Any phase that flies on a frame: no pose of it to fly on, and at the ceiling, for
  /// failsafe_after_s (climbing to reacquire is over).
  bool lost_at_ceiling = false;
  /// Taking off without ever having seen the base, at blind_takeoff_ceiling_m.
  bool blind_takeoff_topped = false;
  bool thrust_ramp_done = false;    ///< touchdown or failsafe: the thrust has reached zero
};

/// A phase and where it leads.
struct PhaseTransition {
  MissionPhase phase = MissionPhase::kTakeOff;
  LandingSite site = LandingSite::kTarget;

  bool operator==(const PhaseTransition&) const = default;
};

/// The mission's transitions, all in one place: what follows `phase` (leading to `site`) given
/// `guards`.
PhaseTransition NextPhase(MissionPhase phase, LandingSite site, const MissionGuardValues& guards);

}  // namespace cbfnav::core
