#include "cbfnav/core/mission/mission_guards.h"

namespace cbfnav::core {

PhaseTransition NextPhase(MissionPhase phase, LandingSite site, const MissionGuardValues& g) {
  const PhaseTransition stay{phase, site};
  const PhaseTransition failsafe{MissionPhase::kFailsafe, site};
  switch (phase) {
    case MissionPhase::kTakeOff:
      if (g.base_fresh && g.altitude_over_base_m >= g.takeoff_altitude_m) {
        return {MissionPhase::kAscending, site};
      }
      return g.lost_at_ceiling || g.blind_takeoff_topped ? failsafe : stay;
    case MissionPhase::kAscending:
      // Proximity assumption: the target comes into view while the base is tracked. A target at
      // the edge of the view waits until flying on brings it inward, unless the ascent can get
      // no closer; an ascent that can get no closer and holds no target returns to the base.
      if (g.target_switchable || (g.ascent_stalled && g.target_held)) {
        return {MissionPhase::kApproaching, LandingSite::kTarget};
      }
      if (g.ascent_stalled) return {MissionPhase::kApproaching, LandingSite::kBase};
      return g.lost_at_ceiling ? failsafe : stay;
    case MissionPhase::kApproaching:
      if (g.site_fresh && g.in_focus_region && g.heading_aligned) {
        return {MissionPhase::kLanding, site};
      }
      return g.lost_at_ceiling ? failsafe : stay;
    case MissionPhase::kLanding:
      // Abort to the focus region when the site is lost or the drone left the funnel.
      if (g.site_lost_in_landing || g.outside_landing_funnel) {
        return {MissionPhase::kApproaching, site};
      }
      return g.site_fresh && g.in_landing_region ? PhaseTransition{MissionPhase::kTouchdown, site}
                                                 : stay;
    case MissionPhase::kTouchdown:
    case MissionPhase::kFailsafe:
      return g.thrust_ramp_done ? PhaseTransition{MissionPhase::kLanded, site} : stay;
    case MissionPhase::kLanded:
      return stay;
  }
  return stay;
}

}  // namespace cbfnav::core
