#pragma once

#include <string_view>

namespace cbfnav::core {

/// The phases of the base-to-target mission (paper, Problem Formulation and Fig. 2), plus the
/// failsafe descent the paper does not need (docs/mission.md).
enum class MissionPhase {
  kTakeOff,      ///< climb over the base until its markers are tracked at the take-off altitude
  kAscending,    ///< frame W: the a-priori velocity, filtered by the VCBF, until the target is seen
  kApproaching,  ///< the site's frame: toward the focus point above it, DCBF with K3 = focus alt.
  kLanding,      ///< the site's frame: vertical descent, DCBF with K3 = landing altitude
  kTouchdown,    ///< below the landing region: slow descent to contact, then thrust ramped down
  kFailsafe,     ///< no frame to fly on: descend in place on the IMU to contact, then motors off
  kLanded,       ///< resting (on the site after touchdown; wherever after the failsafe), motors off
};

std::string_view ToString(MissionPhase phase);

/// Where approaching, landing and touchdown lead: the target, or back to the base when the ascent
/// found no target within reach (docs/mission.md, "When the target is out of reach").
enum class LandingSite { kTarget, kBase };

std::string_view ToString(LandingSite site);

/// What the mission does when the pose it needs is missing or older than the timeout.
enum class PoseLossResponse {
  kNone,        ///< the pose is fresh: normal, filtered flight
  kPropagated,  ///< not fresh, but its IMU-propagated estimate is trusted: filtered flight on it
  kHold,        ///< zero velocity (IMU-tracked) while the pose may come back
  kClimb,       ///< climb (below the ceiling) to widen the camera's footprint and reacquire
};

std::string_view ToString(PoseLossResponse response);

}  // namespace cbfnav::core
