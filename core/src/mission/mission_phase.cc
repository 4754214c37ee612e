#include "cbfnav/core/mission/mission_phase.h"

namespace cbfnav::core {

std::string_view ToString(MissionPhase phase) {
  switch (phase) {
    case MissionPhase::kTakeOff: return "takeoff";
    case MissionPhase::kAscending: return "ascending";
    case MissionPhase::kApproaching: return "approaching";
    case MissionPhase::kLanding: return "landing";
    case MissionPhase::kTouchdown: return "touchdown";
    case MissionPhase::kFailsafe: return "failsafe";
    case MissionPhase::kLanded: return "landed";
  }
  return "unknown";
}

std::string_view ToString(LandingSite site) {
  return site == LandingSite::kTarget ? "target" : "base";
}

std::string_view ToString(PoseLossResponse response) {
  switch (response) {
    case PoseLossResponse::kNone: return "none";
    case PoseLossResponse::kPropagated: return "propagated";
    case PoseLossResponse::kHold: return "hold";
    case PoseLossResponse::kClimb: return "climb";
  }
  return "unknown";
}

}  // namespace cbfnav::core
