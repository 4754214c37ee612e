#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "barrier_options.h"

namespace cbfnav::app {

/// Adds `cbfnav fly` to the app; the returned callback runs it and returns the exit code.
/// An option value meaning "keep what the config file says".
inline const std::string kFromConfig = "(config)";

struct FlyCommand {
  std::string config;
  std::string backend;
  std::string out = "out/fly";
  std::string sensing;
  std::string filter;
  bool robust_lock = false;  ///< mission.robust_margin.enabled on
  BarrierOptions barriers;
  std::string fallback = kFromConfig;
  long long seed = -1;
  bool save_frames = false;
  bool plots = true;
  bool strict = false;
  bool quiet = false;
};

void AddFlyCommand(CLI::App* app, FlyCommand* options);

/// Exit codes: 0 landed on the target; 1 the mission ended otherwise (also when the simulation
/// stopped on an internal error); 2 bad input; 3 an output could not be written (a figure only
/// with --strict: without it a failed figure is a warning).
int RunFly(const FlyCommand& options);

}  // namespace cbfnav::app
