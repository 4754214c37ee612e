#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace cbfnav::app {

/// `cbfnav sitl`: the simulator as a MAVLink vehicle in its own process (docs/hardware.md).
struct SitlCommand {
  std::string config;
  std::string vehicle;
  std::string mavlink = "udpout://127.0.0.1:14540";
  std::string video = "udp://127.0.0.1:5600";
  std::string out = "out/sitl";
  double speed = 1.0;      ///< vehicle seconds per wall second; the offboard app must agree
  double max_time_s = -1;  ///< vehicle seconds; -1: the mission file's run.max_time_s
  long long seed = -1;
  bool keep_running = false;  ///< do not exit once landed and disarmed
  bool quiet = false;
};

void AddSitlCommand(CLI::App* app, SitlCommand* options);

/// Exit codes: 0 the vehicle flew and is disarmed on the ground (or stopped by a signal),
/// 1 it crashed or the time ran out, 2 bad input, 3 output not written.
int RunSitl(const SitlCommand& options);

}  // namespace cbfnav::app
