#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "cbfnav/core/mission/mission_params.h"

namespace cbfnav::app {

/// The barriers a command line names (empty: the mission file's).
struct BarrierOptions {
  std::string ascending;
  std::string descending;
};

/// Adds --ascending-barrier and --descending-barrier (registered names) to a command.
void AddBarrierOptions(CLI::App* command, BarrierOptions* options);

/// Puts the named barriers into the mission. A barrier other than the file's takes its own
/// default parameters: the file's were written for the one it names.
void SetBarriers(const BarrierOptions& options, core::MissionParams* mission);

}  // namespace cbfnav::app
