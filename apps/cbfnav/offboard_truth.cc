#include "offboard_truth.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "cbfnav/core/mission/mission_barriers.h"

namespace cbfnav::app {
namespace {

sim::Surface SurfaceFromName(const std::string& name) {
  for (const sim::Surface s : {sim::Surface::kGround, sim::Surface::kBasePlatform,
                               sim::Surface::kTargetPlatform}) {
    if (name == sim::ToString(s)) return s;
  }
  return sim::Surface::kNone;
}

std::vector<TruthRow> Parse(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read the simulator's truth");
  std::vector<TruthRow> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream split(line);
    for (std::string cell; std::getline(split, cell, ',');) cells.push_back(cell);
    if (cells.size() != 23) continue;  // a row being written
    try {
      TruthRow r;
      r.t_s = std::stod(cells[0]);
      Eigen::Vector3d* vectors[4] = {&r.p_W_D, &r.p_T_D, &r.p_D_W, &r.v_W};
      for (int k = 0; k < 4; ++k) {
        *vectors[k] = {std::stod(cells[3 + 3 * k]), std::stod(cells[4 + 3 * k]),
                       std::stod(cells[5 + 3 * k])};
      }
      r.h_v = std::stod(cells[19]);
      r.feet_in_contact = std::stoi(cells[20]);
      r.surface = SurfaceFromName(cells[21]);
      rows.push_back(r);
    } catch (const std::exception&) {
      // a partial row
    }
  }
  return rows;
}

}  // namespace

std::vector<TruthRow> ReadTruth(const std::string& path, double until_s, double wait_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
  std::vector<TruthRow> rows = Parse(path);
  while ((rows.empty() || rows.back().t_s < until_s) && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    rows = Parse(path);
  }
  return rows;
}

namespace {

// Where the mission was leading at time t: the site of the last phase switch before it.
core::LandingSite SiteAt(const std::vector<core::PhaseSwitch>& switches, double t_s) {
  core::LandingSite site = core::LandingSite::kTarget;
  for (const core::PhaseSwitch& s : switches) {
    if (s.t_s <= t_s) site = s.site;
  }
  return site;
}

}  // namespace

void MergeTruth(const std::vector<TruthRow>& truth, const core::MissionParams& mission,
                sim::MissionResult* result) {
  if (truth.empty()) return;
  const std::unique_ptr<core::BarrierFunction> descending =
      core::MakeDescendingBarrier(mission);
  result->min_h_v.clear();
  result->min_h_d.clear();
  const auto keep_min = [](std::map<std::string, double>* mins, const std::string& phase, double v) {
    const auto [it, inserted] = mins->try_emplace(phase, v);
    if (!inserted) it->second = std::min(it->second, v);
  };
  const auto nearest = [&](double t) {
    auto it = std::lower_bound(truth.begin(), truth.end(), t,
                               [](const TruthRow& r, double time) { return r.t_s < time; });
    if (it == truth.end()) return std::prev(it);
    if (it != truth.begin() && t - std::prev(it)->t_s < it->t_s - t) return std::prev(it);
    return it;
  };
  std::optional<double> descent_s;
  for (sim::TrajectoryRow& row : result->rows) {
    const TruthRow& x = *nearest(row.t_s);
    row.p_W_D_true = x.p_W_D;
    row.p_T_D_true = x.p_T_D;
    row.p_D_W_true = x.p_D_W;
    row.v_W_true = x.v_W;
    row.h_v_true = x.h_v;
    descending->SetSwitchingParams(row.dcbf);
    // The DCBF's argument is the drone in the landing site's frame: T, or W on a return to the
    // base (as the simulator's judge evaluates it).
    row.h_d_true = descending->Evaluate(SiteAt(result->switches, row.t_s) == core::LandingSite::kBase
                                            ? x.p_W_D
                                            : x.p_T_D)
                       .h;
    const std::string phase(core::ToString(row.phase));
    if (row.phase == core::MissionPhase::kTakeOff || row.phase == core::MissionPhase::kAscending) {
      keep_min(&result->min_h_v, phase, row.h_v_true);
    }
    if (row.phase == core::MissionPhase::kApproaching || row.phase == core::MissionPhase::kLanding) {
      keep_min(&result->min_h_d, phase, row.h_d_true);
    }
    const bool landing = row.phase == core::MissionPhase::kTouchdown ||
                         row.phase == core::MissionPhase::kLanded;
    if (landing && !descent_s) descent_s = row.t_s;
  }
  result->touchdown.reset();
  if (descent_s) {
    // The landing's touchdown: the first contact after a row in the air, once descending.
    for (std::size_t i = 1; i < truth.size(); ++i) {
      if (truth[i].t_s < *descent_s - 1.0) continue;
      if (truth[i].feet_in_contact > 0 && truth[i - 1].feet_in_contact == 0) {
        sim::Touchdown td;
        td.t_s = truth[i].t_s;
        td.surface = truth[i].surface;
        td.p_W_D = truth[i].p_W_D;
        td.p_T_D = truth[i].p_T_D;
        td.v_W = truth[i - 1].v_W;
        td.vertical_speed_mps = truth[i - 1].v_W.z();
        result->touchdown = td;
        break;
      }
    }
  }
  if (result->touchdown) {
    result->landing_error_m = result->touchdown->p_T_D.head<2>().norm();
    result->touchdown_speed_mps = result->touchdown->vertical_speed_mps;
  }
  const bool last_landed = !result->rows.empty() && result->rows.back().phase == core::MissionPhase::kLanded;
  result->landed = result->touchdown && result->touchdown->surface == sim::Surface::kTargetPlatform &&
                   last_landed && truth.back().feet_in_contact > 0;
  if (result->outcome.empty() || result->outcome == "landed" || result->outcome == "landed_off_target") {
    result->outcome = result->landed ? "landed" : (last_landed ? "landed_off_target" : result->outcome);
  }
}

}  // namespace cbfnav::app
