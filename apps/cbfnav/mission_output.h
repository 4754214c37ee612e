#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "cbfnav/sim/mission/mission_simulation.h"

namespace cbfnav::app {

/// Writes result.rows as CSV (one row per position-loop step; the header names each column
/// with its frame and unit). Throws std::runtime_error when the file cannot be written.
void WriteTrajectoryCsv(const sim::MissionResult& result, const std::string& path);

/// The summary.json document: outcome, landing error, switches with their K1 K2 K3, minimum
/// barrier values per phase, solver time statistics and status counts, the faults injected and
/// how they were handled (rejected inputs, fallback and hold events), timing.
nlohmann::json SummaryJson(const sim::MissionScenario& scenario, const sim::MissionResult& result);

/// Runs the figure script (scripts/plot_mission.py) on an output folder; 0 when it succeeded,
/// 3 (with a message naming `who` and the command) when it did not.
int MakeFigures(const std::string& out_dir, bool quiet, const std::string& who);

}  // namespace cbfnav::app
