#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "barrier_options.h"

namespace cbfnav::app {

/// `cbfnav montecarlo` and its `merge` step (docs/montecarlo.md).
struct MonteCarloCommand {
  std::string config;
  int runs = -1;        ///< -1: the config's
  int jobs = 2;
  std::string out = "out/montecarlo";
  std::string shard;    ///< "i/n", empty: all runs
  long long seed = -1;  ///< -1: the config's
  std::string sensing;
  std::string backend;
  std::string filter;        ///< empty: the config's
  bool robust_lock = false;  ///< mission.robust_margin.enabled on
  BarrierOptions barriers;
  bool plots = true;
  bool quiet = false;
  int worst_runs = 6;   ///< re-flown for the trajectory figure
  /// Re-fly only these runs of the campaign (each as the full campaign flies it), writing
  /// OUT/run_<index>/trajectory.csv and summary.json as `cbfnav fly` does; empty: a campaign.
  std::vector<int> only_runs;
  std::string worker;   ///< "k/J": this process is worker k of J (internal, campaign_workers.h)
  std::vector<std::string> merge_inputs;  ///< `merge`: the shards' folders
};

/// Adds `cbfnav montecarlo` (with its `merge` subcommand) to the app.
void AddMonteCarloCommand(CLI::App* app, MonteCarloCommand* options);

/// Runs whichever of the two was parsed. Exit codes: 0 every run succeeded, 1 some run failed,
/// 2 bad input (merge: shards missing, doubled or mixed), 3 output not written (or a worker
/// process failed).
int RunMonteCarlo(const CLI::App& app, const MonteCarloCommand& options);

}  // namespace cbfnav::app
