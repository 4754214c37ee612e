#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "cbfnav/sim/campaign/run_outcome.h"

namespace cbfnav::sim {

/// Wilson score interval of a binomial proportion at normal quantile z (1.96: 95 %).
struct Interval {
  double low = 0.0, high = 0.0;
};
Interval WilsonInterval(int successes, int trials, double z = 1.96);

/// Linear-interpolated quantile q in [0, 1] of `values` (NaN when empty).
double Quantile(std::vector<double> values, double q);

/// The tail of one per-run quantity over the runs that have it, read on its worse side: for a
/// minimum (lower is worse) p90 is the value that 90 % of those runs stay above (their 10 %
/// quantile), for a time or an altitude (higher is worse) their 90 % quantile.
struct Tail {
  int runs = 0;  ///< runs that have the quantity (e.g. entered the phase)
  double p50 = 0.0, p90 = 0.0, p99 = 0.0, worst = 0.0;  ///< NaN when no run has it
  int worst_run = -1;  ///< the run with the worst value (the lowest index of a tie)
  int past_zero = 0;   ///< runs worse than 0: a minimum below 0, a time above 0
};
/// The Tail of (run index, value) pairs.
Tail TailOf(const std::vector<std::pair<int, double>>& values, bool lower_is_worse);

/// The statistics of summary.json.
struct CampaignSummary {
  int runs = 0, successes = 0;
  double success_rate = 0.0;
  Interval success_ci95;
  int landed = 0;  ///< runs that touched down on the target (the landing errors' sample)
  double landing_error_p50_m = 0.0, landing_error_p90_m = 0.0, landing_error_p99_m = 0.0,
         landing_error_max_m = 0.0;
  std::map<std::string, Tail> min_h;          ///< true barrier minima, per "h_v_takeoff" etc.
  std::map<std::string, Tail> markers_out_s;  ///< per "base_ascending" etc. (RunOutcome)
  Tail max_altitude_m;
  /// The navigator's error at touchdown (runs that touched down on a site it had seen), and the
  /// time flown without a fresh pose (every run that flew).
  Tail nav_position_error_m, nav_velocity_error_mps, pose_lost_s;
  /// The time without a fresh pose per phase, over the runs that entered it.
  std::map<std::string, Tail> pose_lost_by_phase_s;
  std::map<std::string, double> mean_phase_time_s;  ///< over the runs that entered the phase
  std::map<std::string, int> failure_causes;
};
CampaignSummary Summarize(const std::vector<RunOutcome>& runs);

}  // namespace cbfnav::sim
