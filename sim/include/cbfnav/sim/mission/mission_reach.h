#pragma once

#include <Eigen/Core>

#include "cbfnav/core/mission/reachability.h"
#include "cbfnav/sim/mission/mission_simulation.h"

namespace cbfnav::sim {

/// The reach model of a scenario: its mission's visual lock, take-off altitude and ceiling, and
/// how its sensing sees the target (the ideal sensor's cone and range; the camera's shorter
/// half field of view and the ideal sensor's range, which models the camera's).
core::ReachParams ReachParamsOf(const MissionScenario& scenario);

/// The a-priori direction of the ascent in W: u_D's horizontal part, as the drone heads along
/// W's x axis while ascending.
Eigen::Vector2d AscentDirection_W(const MissionScenario& scenario);

/// Whether the scenario's true target is within reach with the switch rule's margin: seen within
/// switch_max_off_axis_rad (less `margin_m` of detection radius) somewhere on the modelled
/// ascent. A target within reach must be landed on; one beyond may also end in the return to
/// the base (docs/mission.md, "When the target is out of reach").
bool TargetWithinReach(const MissionScenario& scenario, double margin_m = 0.05);

}  // namespace cbfnav::sim
