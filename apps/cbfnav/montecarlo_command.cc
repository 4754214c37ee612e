#include "montecarlo_command.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "campaign_output.h"
#include "campaign_workers.h"
#include "mission_output.h"
#include "cbfnav/sim/campaign/campaign.h"
#include "cbfnav/solvers/qp_solver_registry.h"
#include "shard_manifest.h"

namespace cbfnav::app {
namespace {

bool AllSucceeded(const std::vector<sim::RunOutcome>& runs) {
  for (const auto& r : runs) {
    if (!r.success) return false;
  }
  return true;
}

// "i/n" with 0 <= i < n; throws std::invalid_argument naming the option.
std::pair<int, int> ParsePart(const std::string& option, const std::string& text) {
  int part = 0, parts = 1;
  char slash = 0;
  std::istringstream in(text);
  if (!(in >> part >> slash >> parts) || slash != '/' || !in.eof() || parts < 1 || part < 0 ||
      part >= parts) {
    throw std::invalid_argument(option + " " + text + ": expected i/n with 0 <= i < n");
  }
  return {part, parts};
}

BarrierOptions BarriersOf(const sim::ShardIdentity& identity) {
  return {identity.ascending_barrier, identity.descending_barrier};
}

// The campaign file with the command line's overrides.
sim::CampaignConfig LoadConfig(const MonteCarloCommand& o) {
  if (o.config.empty()) throw std::invalid_argument("--config: a campaign file is required");
  sim::CampaignConfig config = sim::LoadCampaignConfig(o.config);
  if (o.runs > 0) config.spec.runs = o.runs;
  if (o.seed >= 0) config.spec.seed = static_cast<std::uint64_t>(o.seed);
  if (!o.sensing.empty()) {
    config.base.sensing = o.sensing == "camera" ? sim::Sensing::kCamera : sim::Sensing::kIdeal;
  }
  if (!o.backend.empty()) config.base.filter_options.backend = o.backend;
  if (!o.filter.empty()) config.base.filter = o.filter;
  if (o.robust_lock) config.base.autopilot.mission.robust_margin.enabled = true;
  SetBarriers(o.barriers, &config.base.autopilot.mission);
  return config;
}

// The options that make a worker load exactly this campaign and shard.
std::vector<std::string> WorkerArguments(const MonteCarloCommand& o,
                                         const sim::CampaignConfig& config, int shard,
                                         int shards) {
  const core::MissionParams& mission = config.base.autopilot.mission;
  std::vector<std::string> arguments = {
      "--config",  o.config,
      "--runs",    std::to_string(config.spec.runs),
      "--seed",    std::to_string(config.spec.seed),
      "--sensing", std::string(sim::ToString(config.base.sensing)),
      "--backend", config.base.filter_options.backend,
      "--filter",  config.base.filter,
      "--shard",   std::to_string(shard) + "/" + std::to_string(shards),
      "--quiet",   "--no-plots"};
  if (mission.robust_margin.enabled) arguments.push_back("--robust-lock");
  // Only what the command line changed: the file's parameters stay with the file's barrier.
  if (!o.barriers.ascending.empty()) {
    arguments.insert(arguments.end(), {"--ascending-barrier", mission.ascending_barrier});
  }
  if (!o.barriers.descending.empty()) {
    arguments.insert(arguments.end(), {"--descending-barrier", mission.descending_barrier});
  }
  return arguments;
}

// `--only-runs`: the chosen runs, each flown as the campaign flies it (its inputs come from its
// index alone), written as `cbfnav fly` writes a flight, for looking into one run. In threads
// (one, for a backend that is not thread-safe): the trajectories stay in this process.
int FlyChosenRuns(const MonteCarloCommand& o, const sim::CampaignConfig& config, bool threads) {
  for (const int index : o.only_runs) {
    if (index < 0 || index >= config.spec.runs) {
      std::cerr << "cbfnav montecarlo: --only-runs " << index << ": expected run indices in [0, "
                << config.spec.runs << ")\n";
      return 2;
    }
  }
  std::vector<sim::MissionResult> results;
  std::vector<sim::RunOutcome> runs;
  try {
    runs = sim::RunCampaign(config.base, config.spec, o.only_runs, threads ? o.jobs : 1, {},
                            &results);
  } catch (const std::exception& e) {
    std::cerr << "cbfnav montecarlo: " << e.what() << "\n";
    return 3;
  }
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const int index = runs[k].index;
    const std::string dir = o.out + "/run_" + std::to_string(index);
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    try {
      if (ec) throw std::runtime_error("cannot create " + dir + ": " + ec.message());
      WriteTrajectoryCsv(results[k], dir + "/trajectory.csv");
      nlohmann::json summary =
          SummaryJson(sim::SampleScenario(config.base, config.spec, index), results[k]);
      summary["campaign"] = {{"run", index}, {"success", runs[k].success},
                             {"cause", runs[k].cause}};
      WriteSummary(summary, dir + "/summary.json");
    } catch (const std::exception& e) {
      std::cerr << "cbfnav montecarlo: " << e.what() << "\n";
      return 3;
    }
    if (!o.quiet) {
      std::printf("run %d: %s%s%s, landing error %.4f m -> %s\n", index,
                  results[k].outcome.c_str(), runs[k].success ? "" : " (",
                  runs[k].success ? "" : (runs[k].cause + ")").c_str(),
                  results[k].landing_error_m, dir.c_str());
    }
  }
  return AllSucceeded(runs) ? 0 : 1;
}

int RunCampaignCommand(const MonteCarloCommand& o) {
  sim::CampaignConfig config;
  int shard = 0, shards = 1;
  std::optional<std::pair<int, int>> worker;
  bool threads = true;
  sim::ShardIdentity identity;
  try {
    config = LoadConfig(o);
    if (!o.shard.empty()) std::tie(shard, shards) = ParsePart("--shard", o.shard);
    if (!o.worker.empty()) worker = ParsePart("--worker", o.worker);
    // A bad base scenario is an input error, not 500 failed runs.
    sim::MissionSimulation check(config.base);
    threads = sim::IsThreadSafe(config.base);
    identity = IdentityOf(o.config, config, shard, shards);
  } catch (const std::exception& e) {
    std::cerr << "cbfnav montecarlo: " << e.what() << "\n";
    return 2;
  }
  if (!o.only_runs.empty()) {
    if (!o.shard.empty()) {
      std::cerr << "cbfnav montecarlo: --only-runs and --shard: give one\n";
      return 2;
    }
    return FlyChosenRuns(o, config, threads);
  }
  const std::vector<int> indices = sim::ShardIndices(config.spec.runs, shard, shards);
  if (worker) return RunWorker(config, WorkerIndices(indices, worker->first, worker->second));

  const auto start = std::chrono::steady_clock::now();
  const auto progress = [&](int done, int total) {
    if (o.quiet) return;
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(stderr, "\r[%6.1f s] %d/%d runs", wall, done, total);
  };
  // A backend that is not thread-safe flies in worker processes (docs/montecarlo.md).
  const int jobs = std::max(1, std::min<int>(o.jobs, static_cast<int>(indices.size())));
  const bool processes = !threads && jobs > 1;
  std::vector<sim::RunOutcome> runs;
  try {
    runs = processes ? FlyInWorkers(WorkerArguments(o, config, shard, shards), indices, jobs,
                                    progress)
                     : sim::RunCampaign(config.base, config.spec, indices, jobs, progress);
  } catch (const std::exception& e) {
    std::cerr << "\ncbfnav montecarlo: " << e.what() << "\n";
    return 3;
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!o.quiet) {
    std::fprintf(stderr, "\n");
    std::printf("shard %d/%d of %d runs, %s sensing, %s backend, %d %s: %.2f s wall\n", shard,
                shards, config.spec.runs, std::string(sim::ToString(config.base.sensing)).c_str(),
                config.base.filter_options.backend.c_str(), jobs,
                processes ? "worker processes (a backend is not thread-safe)" : "threads", wall);
  }
  if (const int status = WriteCampaign(runs, o.out, o.config, identity, o, &config);
      status != 0) {
    return status;
  }
  return AllSucceeded(runs) ? 0 : 1;
}

// The shards' folders read back: identity and runs. Throws std::invalid_argument.
std::vector<sim::ShardFolder> ReadShards(const std::vector<std::string>& folders) {
  std::vector<sim::ShardFolder> shards;
  for (const std::string& folder : folders) {
    sim::ShardFolder s;
    s.folder = folder;
    s.identity = ReadShardManifest(folder);
    const std::string path = folder + "/runs.csv";
    std::ifstream in(path);
    if (!in) throw std::invalid_argument(path + ": cannot open");
    s.runs = sim::ReadRunsCsv(in, path);
    shards.push_back(std::move(s));
  }
  return shards;
}

int RunMerge(const MonteCarloCommand& o) {
  std::vector<sim::RunOutcome> runs;
  std::optional<sim::CampaignConfig> config;
  sim::ShardIdentity identity;
  try {
    const std::vector<sim::ShardFolder> shards = ReadShards(o.merge_inputs);
    if (const std::string why = sim::CheckShards(shards); !why.empty()) {
      throw std::invalid_argument(why);
    }
    identity = shards.front().identity;
    identity.shard = 0;
    identity.shards = 1;
    if (!o.config.empty()) {
      // Re-fly the worst runs of exactly this campaign: the shards' file, with their overrides.
      config = sim::LoadCampaignConfig(o.config);
      const sim::ShardIdentity given = IdentityOf(o.config, *config, 0, 1);
      if (given.campaign_sha256 != identity.campaign_sha256 ||
          given.mission_sha256 != identity.mission_sha256) {
        throw std::invalid_argument("--config " + o.config + ": not the shards' campaign (" +
                                    identity.campaign_file + ") or mission file: their "
                                    "content differs (sha256)");
      }
      config->spec.seed = identity.seed;
      config->spec.runs = identity.runs;
      config->base.sensing =
          identity.sensing == "camera" ? sim::Sensing::kCamera : sim::Sensing::kIdeal;
      config->base.filter_options.backend = identity.backend;
      config->base.filter = identity.filter;
      config->base.autopilot.mission.robust_margin.enabled = identity.robust_lock;
      SetBarriers(BarriersOf(identity), &config->base.autopilot.mission);
    }
    for (const sim::ShardFolder& s : shards) runs.insert(runs.end(), s.runs.begin(), s.runs.end());
  } catch (const std::exception& e) {
    std::cerr << "cbfnav montecarlo merge: " << e.what() << "\n";
    return 2;
  }
  std::sort(runs.begin(), runs.end(),
            [](const sim::RunOutcome& a, const sim::RunOutcome& b) { return a.index < b.index; });
  const sim::CampaignConfig* refly = config ? &*config : nullptr;
  if (const int status = WriteCampaign(runs, o.out, "merge", identity, o, refly); status != 0) {
    return status;
  }
  return AllSucceeded(runs) ? 0 : 1;
}

}  // namespace

void AddMonteCarloCommand(CLI::App* app, MonteCarloCommand* o) {
  CLI::App* mc = app->add_subcommand(
      "montecarlo", "Fly a Monte Carlo campaign of sampled missions (or merge its shards)");
  mc->add_option("--config", o->config, "Campaign file (e.g. configs/campaign_nominal.yaml)")
      ->check(CLI::ExistingFile);
  mc->add_option("--runs", o->runs, "Number of runs (overrides the config)")
      ->check(CLI::PositiveNumber);
  mc->add_option("--jobs", o->jobs,
                 "Parallel runs (threads; worker processes for a backend that is not thread-safe)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  mc->add_option("--out", o->out, "Output folder")->capture_default_str();
  mc->add_option("--shard", o->shard, "Run only the runs with index % n == i (i/n)");
  mc->add_option("--seed", o->seed, "Campaign seed (overrides the config)")
      ->check(CLI::NonNegativeNumber);
  mc->add_option("--sensing", o->sensing, "camera or ideal (overrides the config)")
      ->check(CLI::IsMember({"camera", "ideal"}));
  mc->add_option("--filter", o->filter, "Safety filter by name (overrides the config)");
  mc->add_flag("--robust-lock", o->robust_lock,
               "Fly the ascent's VCBF in its robust form (mission.robust_margin, "
               "docs/robust_lock.md)");
  mc->add_option("--backend", o->backend, "QP backend of the CBF filter (overrides the config)")
      ->check(CLI::IsMember(solvers::KnownQpSolverIds()));
  AddBarrierOptions(mc, &o->barriers);
  mc->add_flag("!--no-plots", o->plots, "Skip the figures");
  mc->add_flag("--quiet", o->quiet, "No progress line or summary");
  mc->add_option("--only-runs", o->only_runs,
                 "Re-fly only these runs (e.g. --only-runs 13 47), each as the campaign flies "
                 "it, into OUT/run_<index>/ (trajectory.csv, summary.json)")
      ->delimiter(',');
  mc->add_option("--worst-runs", o->worst_runs,
                 "Re-fly this many worst runs for the trajectory figure (0: none)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  // Internal: the app re-runs itself as worker k of J (campaign_workers.h).
  mc->add_option("--worker", o->worker)->group("");
  CLI::App* merge =
      mc->add_subcommand("merge", "Combine shards' runs.csv into one and recompute the summary");
  merge->add_option("--out", o->out, "Output folder")->required();
  merge->add_option("shards", o->merge_inputs, "The shards' output folders")->required();
  merge->add_flag("!--no-plots", o->plots, "Skip the figures");
  merge->add_flag("--quiet", o->quiet, "No summary");
  merge->add_option("--config", o->config,
                    "The shards' campaign file: re-fly the worst runs for the trajectory figure")
      ->check(CLI::ExistingFile);
  merge->add_option("--worst-runs", o->worst_runs, "How many worst runs to re-fly")
      ->check(CLI::NonNegativeNumber);
}

int RunMonteCarlo(const CLI::App& app, const MonteCarloCommand& o) {
  const CLI::App* mc = app.get_subcommand("montecarlo");
  return mc->got_subcommand("merge") ? RunMerge(o) : RunCampaignCommand(o);
}

}  // namespace cbfnav::app
