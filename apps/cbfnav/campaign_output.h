#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cbfnav/sim/campaign/campaign.h"
#include "montecarlo_command.h"

namespace cbfnav::app {

/// summary.json: the statistics of sim::Summarize (docs/montecarlo.md, "Output").
nlohmann::json CampaignSummaryJson(const sim::CampaignSummary& summary, const std::string& source);

/// Writes a campaign folder: runs.csv, summary.json and, last, shard.json (a folder with a
/// shard.json is complete: it is removed first and written only once the rest is); then, unless
/// told not to, re-flies the worst runs when the campaign's config is known and draws the
/// figures. Every write is checked: 0, or 3 with the file named on stderr.
int WriteCampaign(const std::vector<sim::RunOutcome>& runs, const std::string& out_dir,
                  const std::string& source, const sim::ShardIdentity& identity,
                  const MonteCarloCommand& options, const sim::CampaignConfig* config);

}  // namespace cbfnav::app
