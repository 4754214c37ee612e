#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace cbfnav::app {

/// `cbfnav offboard`: the onboard software on a companion computer, flying a PX4 vehicle over
/// MAVLink with a camera stream (docs/hardware.md).
struct OffboardCommand {
  std::string config;       ///< mission file (mission, controller, filter, camera layouts)
  std::string calibration;  ///< camera intrinsics file; empty: the mission file's
  std::string vehicle;      ///< vehicle file; empty: configs/px4/x500.yaml
  std::string mavlink = "udp://0.0.0.0:14540";
  std::string video = "udp:5600";
  std::string out = "out/offboard";
  std::string truth;        ///< the simulator's truth.csv, merged into the outputs for judging
  double speed = 1.0;
  double max_time_s = -1;   ///< vehicle seconds; -1: the mission file's run.max_time_s
  bool arm = false;
  bool dry_run = false;
  bool plots = true;
  bool quiet = false;
};

void AddOffboardCommand(CLI::App* app, OffboardCommand* options);

/// Exit codes: 0 landed (and disarmed), 1 the mission failed or the vehicle refused or left
/// OFFBOARD, 2 bad input, 3 output not written, 4 the vehicle link was lost or never came up.
int RunOffboard(const OffboardCommand& options);

}  // namespace cbfnav::app
