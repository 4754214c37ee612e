#pragma once

#include <map>
#include <string>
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

/// The statistics of summary.json.
struct CampaignSummary {
  int runs = 0, successes = 0;
  double success_rate = 0.0;
  Interval success_ci95;
  int landed = 0;  ///< runs that touched down on the target (the landing errors' sample)
  double landing_error_p50_m = 0.0, landing_error_p90_m = 0.0, landing_error_p99_m = 0.0,
         landing_error_max_m = 0.0;
  struct Worst {
    double value = 0.0;
    int run = -1;
  };
  std::map<std::string, Worst> worst_min_h;        ///< per "h_v_takeoff" etc.
  std::map<std::string, double> mean_phase_time_s;  ///< over the runs that entered the phase
  std::map<std::string, int> failure_causes;
};
CampaignSummary Summarize(const std::vector<RunOutcome>& runs);

}  // namespace cbfnav::sim
