#include "campaign_output.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <sstream>

#include "data_dir.h"
#include "mission_output.h"
#include "shard_manifest.h"

namespace cbfnav::app {
namespace {

// NaN (a phase never entered, no landing) becomes null: JSON has no NaN.
nlohmann::json Number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json TailJson(const sim::Tail& t, const char* past_zero_name) {
  return {{"runs", t.runs},          {"p50", Number(t.p50)},   {"p90", Number(t.p90)},
          {"p99", Number(t.p99)},    {"worst", Number(t.worst)}, {"worst_run", t.worst_run},
          {past_zero_name, t.past_zero}};
}

// Writes `text` to `path` through a temporary file renamed into place, so that a failed write
// never leaves a truncated file. False (with the file and the reason on stderr) when it failed.
bool WriteChecked(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path temporary = path.string() + ".partial";
  std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  std::error_code ec;
  if (out.fail()) {
    ec = std::error_code(errno, std::generic_category());
  } else {
    std::filesystem::rename(temporary, path, ec);
  }
  if (ec || out.fail()) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    std::cerr << "cbfnav montecarlo: cannot write " << path.string() << ": " << ec.message()
              << "\n";
    return false;
  }
  return true;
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
  if (ec) {
    std::cerr << "cbfnav montecarlo: cannot create " << dir.string() << ": " << ec.message()
              << "\n";
    return false;
  }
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

void PrintTails(const char* title, const std::map<std::string, sim::Tail>& tails,
                const char* past_zero) {
  std::printf("%s (p50 / p90 / p99 / worst, run):\n", title);
  for (const auto& [key, t] : tails) {
    std::printf("  %-20s %9.4f / %9.4f / %9.4f / %9.4f, run %d; %d of %d runs %s\n",
                key.c_str(), t.p50, t.p90, t.p99, t.worst, t.worst_run, t.past_zero, t.runs,
                past_zero);
  }
}

void PrintSummary(const sim::CampaignSummary& s, const std::string& out_dir) {
  std::printf("%d runs, %d succeeded: %.2f %% (Wilson 95 %%: %.2f-%.2f %%); landing error "
              "p50 %.4f p90 %.4f p99 %.4f max %.4f m\n",
              s.runs, s.successes, 100 * s.success_rate, 100 * s.success_ci95.low,
              100 * s.success_ci95.high, s.landing_error_p50_m, s.landing_error_p90_m,
              s.landing_error_p99_m, s.landing_error_max_m);
  if (!s.failure_causes.empty()) {
    std::printf("failures:");
    for (const auto& [cause, count] : s.failure_causes) std::printf(" %s %d", cause.c_str(), count);
    std::printf("\n");
  }
  PrintTails("true barrier minimum per phase", s.min_h, "below 0");
  PrintTails("markers out of the real image per phase, s", s.markers_out_s, "ever out");
  std::printf("max true altitude over the base: p50 %.3f p99 %.3f max %.3f m (run %d)\n",
              s.max_altitude_m.p50, s.max_altitude_m.p99, s.max_altitude_m.worst,
              s.max_altitude_m.worst_run);
  std::printf("navigator error at touchdown: position p50 %.4f p99 %.4f max %.4f m (%d runs), "
              "velocity p50 %.4f p99 %.4f max %.4f m/s\n",
              s.nav_position_error_m.p50, s.nav_position_error_m.p99,
              s.nav_position_error_m.worst, s.nav_position_error_m.runs,
              s.nav_velocity_error_mps.p50, s.nav_velocity_error_mps.p99,
              s.nav_velocity_error_mps.worst);
  std::printf("time without a fresh pose: p50 %.2f p90 %.2f p99 %.2f max %.2f s (run %d)\n",
              s.pose_lost_s.p50, s.pose_lost_s.p90, s.pose_lost_s.p99, s.pose_lost_s.worst,
              s.pose_lost_s.worst_run);
  PrintTails("time without a fresh pose per phase, s", s.pose_lost_by_phase_s, "lost it");
  std::printf("wrote %s/runs.csv, %s/summary.json, %s/shard.json\n", out_dir.c_str(),
              out_dir.c_str(), out_dir.c_str());
}

}  // namespace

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
  nlohmann::json worst = nlohmann::json::object(), tails = nlohmann::json::object(),
                 out = nlohmann::json::object();
  for (const auto& [key, t] : s.min_h) {
    worst[key] = {{"min", Number(t.worst)}, {"run", t.worst_run}};
    tails[key] = TailJson(t, "runs_below_0");
  }
  for (const auto& [key, t] : s.markers_out_s) out[key] = TailJson(t, "runs_ever_out");
  j["worst_min_h_true"] = worst;
  j["min_h_true"] = tails;
  j["markers_out_of_image_s"] = out;
  j["max_altitude_m"] = TailJson(s.max_altitude_m, "runs_above_0");
  j["navigator_error_at_touchdown"] = {
      {"position_m", TailJson(s.nav_position_error_m, "runs_above_0")},
      {"velocity_mps", TailJson(s.nav_velocity_error_mps, "runs_above_0")}};
  j["pose_lost_s"] = TailJson(s.pose_lost_s, "runs_without_a_pose");
  nlohmann::json lost = nlohmann::json::object();
  for (const auto& [phase, t] : s.pose_lost_by_phase_s) {
    lost[phase] = TailJson(t, "runs_without_a_pose");
  }
  j["pose_lost_by_phase_s"] = lost;
  nlohmann::json times = nlohmann::json::object();
  for (const auto& [phase, t] : s.mean_phase_time_s) times[phase] = t;
  j["mean_phase_time_s"] = times;
  j["failure_causes"] = s.failure_causes;
  return j;
}

int WriteCampaign(const std::vector<sim::RunOutcome>& runs, const std::string& out_dir,
                  const std::string& source, const sim::ShardIdentity& identity,
                  const MonteCarloCommand& o, const sim::CampaignConfig* config) {
  const std::filesystem::path dir(out_dir);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    std::cerr << "cbfnav montecarlo: cannot create " << out_dir << ": " << ec.message() << "\n";
    return 3;
  }
  std::filesystem::remove(dir / "shard.json", ec);
  if (ec) {
    std::cerr << "cbfnav montecarlo: cannot remove the old " << (dir / "shard.json").string()
              << ": " << ec.message() << "\n";
    return 3;
  }
  std::ostringstream csv;
  sim::WriteRunsCsv(runs, csv);
  const sim::CampaignSummary summary = sim::Summarize(runs);
  if (!WriteChecked(dir / "runs.csv", csv.str()) ||
      !WriteChecked(dir / "summary.json", CampaignSummaryJson(summary, source).dump(2) + "\n") ||
      !WriteChecked(dir / "shard.json", ShardManifestJson(identity))) {
    return 3;
  }
  if (!o.quiet) PrintSummary(summary, out_dir);
  if (o.plots && config != nullptr && o.worst_runs > 0) {
    if (!WriteWorstTrajectories(runs, *config, out_dir, o)) return 3;
  }
  if (o.plots) {
    // Debian's interpreter has Debian's matplotlib even when another python3 is first on PATH.
    const std::string python =
        std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
    const std::string command = python + " \"" +
                                (DataDir() / "scripts" / "plot_campaign.py").string() + "\" \"" +
                                out_dir + "\"";
    if (std::system(command.c_str()) != 0) {
      std::cerr << "cbfnav montecarlo: the figure script failed (" << command << ")\n";
      return 3;
    }
    if (!o.quiet) std::printf("figures: %s/figures/*.png\n", out_dir.c_str());
  }
  return 0;
}

}  // namespace cbfnav::app
