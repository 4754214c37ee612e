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

/// Runs the figure script (scripts/plot_mission.py, found through DataDir()) on an output folder;
/// true when it succeeded, otherwise false with a warning naming `who` and the command.
bool MakeFigures(const std::string& out_dir, bool quiet, const std::string& who);

/// Writes summary.json; throws std::runtime_error naming the file when it cannot be written.
void WriteSummary(const nlohmann::json& summary, const std::string& path);

}  // namespace cbfnav::app
