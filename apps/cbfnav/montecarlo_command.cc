#include "montecarlo_command.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cbfnav/sim/campaign/campaign.h"
#include "cbfnav/solvers/qp_solver_registry.h"
#include "mission_output.h"

namespace cbfnav::app {
namespace {

// NaN (a phase never entered, no landing) becomes null: JSON has no NaN.
nlohmann::json Number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json CampaignSummaryJson(const sim::CampaignSummary& s, const std::string& source) {
  nlohmann::json j;
  j["source"] = source;
  j["runs"] = s.runs;
  j["successes"] = s.successes;
  j["success_rate"] = s.success_rate;
  j["success_rate_ci95"] = {{"method", "wilson"}, {"low", s.success_ci95.low},
                            {"high", s.success_ci95.high}};
  j["landing_error_m"] = {{"runs_touched_down", s.landed},
                          {"p50", Number(s.landing_error_p50_m)},
                          {"p90", Number(s.landing_error_p90_m)},
                          {"p99", Number(s.landing_error_p99_m)},
                          {"max", Number(s.landing_error_max_m)}};
  nlohmann::json worst = nlohmann::json::object();
  for (const auto& [key, w] : s.worst_min_h) worst[key] = {{"min", w.value}, {"run", w.run}};
  j["worst_min_h_true"] = worst;
  nlohmann::json times = nlohmann::json::object();
  for (const auto& [phase, t] : s.mean_phase_time_s) times[phase] = t;
  j["mean_phase_time_s"] = times;
  j["failure_causes"] = s.failure_causes;
  return j;
}

// Re-flies the worst runs (each run's inputs come from its index alone, so this is the
// campaign's run bit for bit, which is checked) and writes their trajectories into
// out_dir/worst_runs/run_<index>.csv for the worst-runs figure. False when a file failed.
bool WriteWorstTrajectories(const std::vector<sim::RunOutcome>& runs,
                            const sim::CampaignConfig& config, const std::string& out_dir,
                            const MonteCarloCommand& o) {
  const std::vector<int> worst = sim::WorstRuns(runs, o.worst_runs);
  std::map<int, const sim::RunOutcome*> by_index;
  for (const sim::RunOutcome& r : runs) by_index[r.index] = &r;
  std::vector<sim::MissionResult> results;
  const std::vector<sim::RunOutcome> again =
      sim::RunCampaign(config.base, config.spec, worst, o.jobs, {}, &results);
  const std::filesystem::path dir = std::filesystem::path(out_dir) / "worst_runs";
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);  // no stale trajectories of an earlier campaign
  std::filesystem::create_directories(dir, ec);
  for (std::size_t k = 0; k < again.size(); ++k) {
    const int index = again[k].index;
    if (!(again[k] == *by_index.at(index))) {
      std::cerr << "cbfnav montecarlo: run " << index << " re-flown is not the run in runs.csv "
                << "(another config, seed or sensing?); its trajectory is not written\n";
      continue;
    }
    try {
      WriteTrajectoryCsv(results[k], (dir / ("run_" + std::to_string(index) + ".csv")).string());
    } catch (const std::exception& e) {
      std::cerr << "cbfnav montecarlo: " << e.what() << "\n";
      return false;
    }
  }
  return true;
}

// Writes runs.csv and summary.json into out_dir, then (unless told not to) re-flies the worst
// runs when the campaign's config is known and draws the figures.
int WriteCampaign(const std::vector<sim::RunOutcome>& runs, const std::string& out_dir,
                  const std::string& source, const MonteCarloCommand& o,
                  const sim::CampaignConfig* config) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  std::ofstream csv(out_dir + "/runs.csv");
  sim::WriteRunsCsv(runs, csv);
  csv.close();  // the figure script reads it
  const sim::CampaignSummary summary = sim::Summarize(runs);
  std::ofstream(out_dir + "/summary.json") << CampaignSummaryJson(summary, source).dump(2) << "\n";
  if (ec || csv.fail()) {
    std::cerr << "cbfnav montecarlo: cannot write " << out_dir << "/runs.csv\n";
    return 3;
  }
  if (!o.quiet) {
    std::printf("%d runs, %d succeeded: %.2f %% (Wilson 95 %%: %.2f-%.2f %%); landing error "
                "p50 %.4f p90 %.4f p99 %.4f max %.4f m\nwrote %s/runs.csv, %s/summary.json\n",
                summary.runs, summary.successes, 100 * summary.success_rate,
                100 * summary.success_ci95.low, 100 * summary.success_ci95.high,
                summary.landing_error_p50_m, summary.landing_error_p90_m,
                summary.landing_error_p99_m, summary.landing_error_max_m, out_dir.c_str(),
                out_dir.c_str());
  }
  if (o.plots && config != nullptr && o.worst_runs > 0) {
    if (!WriteWorstTrajectories(runs, *config, out_dir, o)) return 3;
  }
  if (o.plots) {
    // Debian's interpreter has Debian's matplotlib even when another python3 is first on PATH.
    const std::string python =
        std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
    const std::string command = python + " \"" + CBFNAV_SOURCE_DIR +
                                "/scripts/plot_campaign.py\" \"" + out_dir + "\"";
    if (std::system(command.c_str()) != 0) {
      std::cerr << "cbfnav montecarlo: the figure script failed (" << command << ")\n";
      return 3;
    }
    if (!o.quiet) std::printf("figures: %s/figures/*.png\n", out_dir.c_str());
  }
  return 0;
}

bool AllSucceeded(const std::vector<sim::RunOutcome>& runs) {
  for (const auto& r : runs) {
    if (!r.success) return false;
  }
  return true;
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
  return config;
}

int RunCampaignCommand(const MonteCarloCommand& o) {
  sim::CampaignConfig config;
  int shard = 0, shards = 1;
  try {
    config = LoadConfig(o);
    if (!o.shard.empty()) {
      char slash = 0;
      std::istringstream in(o.shard);
      if (!(in >> shard >> slash >> shards) || slash != '/' || !in.eof() || shards < 1 ||
          shard < 0 || shard >= shards) {
        throw std::invalid_argument("--shard " + o.shard + ": expected i/n with 0 <= i < n");
      }
    }
    // A bad base scenario is an input error, not 500 failed runs.
    sim::MissionSimulation check(config.base);
  } catch (const std::exception& e) {
    std::cerr << "cbfnav montecarlo: " << e.what() << "\n";
    return 2;
  }
  const std::vector<int> indices = sim::ShardIndices(config.spec.runs, shard, shards);
  const auto start = std::chrono::steady_clock::now();
  const auto progress = [&](int done, int total) {
    if (o.quiet) return;
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(stderr, "\r[%6.1f s] %d/%d runs", wall, done, total);
  };
  const std::vector<sim::RunOutcome> runs =
      sim::RunCampaign(config.base, config.spec, indices, o.jobs, progress);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!o.quiet) {
    std::fprintf(stderr, "\n");
    std::printf("shard %d/%d of %d runs, %s sensing, %d jobs: %.2f s wall\n", shard, shards,
                config.spec.runs, std::string(sim::ToString(config.base.sensing)).c_str(), o.jobs,
                wall);
  }
  if (const int status = WriteCampaign(runs, o.out, o.config, o, &config); status != 0) {
    return status;
  }
  return AllSucceeded(runs) ? 0 : 1;
}

int RunMerge(const MonteCarloCommand& o) {
  std::map<int, sim::RunOutcome> by_index;
  std::optional<sim::CampaignConfig> config;
  try {
    if (!o.config.empty()) config = LoadConfig(o);
    for (const std::string& dir : o.merge_inputs) {
      const std::string path = dir + "/runs.csv";
      std::ifstream in(path);
      if (!in) throw std::invalid_argument(path + ": cannot open");
      for (sim::RunOutcome& r : sim::ReadRunsCsv(in, path)) {
        const int index = r.index;
        if (!by_index.emplace(index, std::move(r)).second) {
          throw std::invalid_argument(path + ": run " + std::to_string(index) +
                                      " is also in an earlier shard");
        }
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "cbfnav montecarlo merge: " << e.what() << "\n";
    return 2;
  }
  std::vector<sim::RunOutcome> runs;
  for (auto& [index, r] : by_index) runs.push_back(std::move(r));
  const sim::CampaignConfig* refly = config ? &*config : nullptr;
  if (const int status = WriteCampaign(runs, o.out, "merge", o, refly); status != 0) {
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
  mc->add_option("--jobs", o->jobs, "Parallel runs (threads)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  mc->add_option("--out", o->out, "Output folder")->capture_default_str();
  mc->add_option("--shard", o->shard, "Run only the runs with index % n == i (i/n)");
  mc->add_option("--seed", o->seed, "Campaign seed (overrides the config)")
      ->check(CLI::NonNegativeNumber);
  mc->add_option("--sensing", o->sensing, "camera or ideal (overrides the config)")
      ->check(CLI::IsMember({"camera", "ideal"}));
  mc->add_option("--backend", o->backend, "QP backend of the CBF filter (overrides the config)")
      ->check(CLI::IsMember(solvers::KnownQpSolverIds()));
  mc->add_flag("!--no-plots", o->plots, "Skip the figures");
  mc->add_flag("--quiet", o->quiet, "No progress line or summary");
  mc->add_option("--worst-runs", o->worst_runs,
                 "Re-fly this many worst runs for the trajectory figure (0: none)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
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
