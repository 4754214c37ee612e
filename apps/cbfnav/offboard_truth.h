#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "cbfnav/sim/mission/mission_simulation.h"

namespace cbfnav::app {

/// One row of the simulator's truth.csv (`cbfnav sitl`), vehicle time.
struct TruthRow {
  double t_s = 0.0;
  Eigen::Vector3d p_W_D = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_T_D = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_D_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
  double h_v = 0.0;
  int feet_in_contact = 0;
  sim::Surface surface = sim::Surface::kNone;
};

/// Reads truth.csv, waiting up to wait_s (wall) for the simulator to have written a row at or
/// after until_s. Throws std::runtime_error naming the file when it cannot be read.
std::vector<TruthRow> ReadTruth(const std::string& path, double until_s, double wait_s);

/// For judging a flight of the onboard app against the simulator's truth: fills every row's
/// true columns from the truth row nearest in time, h_d_true from the mission's descending
/// barrier (the one `mission` names, with the row's own switching parameters),
/// the minimum true barrier values per phase, and the touchdown (the first contact once the
/// mission descends to it), landing error and outcome as `cbfnav fly` computes them.
void MergeTruth(const std::vector<TruthRow>& truth, const core::MissionParams& mission,
                sim::MissionResult* result);

}  // namespace cbfnav::app
