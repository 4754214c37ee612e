#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace cbfnav::app {

/// `cbfnav reach`: how far away a target can be found under a mission's visual lock, ceiling and
/// sensing (docs/mission.md, "When the target is out of reach").
struct ReachCommand {
  std::string config;
  std::string sensing;
  double min_ceiling_m = 1.5;
  double max_ceiling_m = 5.0;
  double step_m = 0.25;
  bool csv = false;
};

void AddReachCommand(CLI::App* app, ReachCommand* options);

/// Exit codes: 0 the mission's target is within reach, 1 it is not, 2 bad input.
int RunReach(const ReachCommand& options);

}  // namespace cbfnav::app
