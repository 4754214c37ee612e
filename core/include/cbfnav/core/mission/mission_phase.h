#pragma once

#include <string_view>

namespace cbfnav::core {

/// The phases of the base-to-target mission (paper, Problem Formulation and Fig. 2).
enum class MissionPhase {
  kTakeOff,      ///< climb over the base until its markers are tracked at the take-off altitude
  kAscending,    ///< frame W: the a-priori velocity, filtered by the VCBF, until the target is seen
  kApproaching,  ///< frame T: toward the focus point above the target, DCBF with K3 = focus alt.
  kLanding,      ///< frame T: vertical descent, DCBF with K3 = landing altitude
  kTouchdown,    ///< below the landing region: slow descent to contact, then thrust ramped down
  kLanded,       ///< resting on the target, motors off
};

std::string_view ToString(MissionPhase phase);

/// What the mission does when the pose it needs is missing or older than the timeout.
enum class PoseLossResponse {
  kNone,   ///< the pose is fresh: normal, filtered flight
  kHold,   ///< zero velocity (IMU-tracked) while the pose may come back
  kClimb,  ///< climb to widen the camera's footprint and reacquire the markers
};

std::string_view ToString(PoseLossResponse response);

}  // namespace cbfnav::core
