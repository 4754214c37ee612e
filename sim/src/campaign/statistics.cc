#include "cbfnav/sim/campaign/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace cbfnav::sim {

Interval WilsonInterval(int successes, int trials, double z) {
  if (trials <= 0) return {0.0, 1.0};
  const double n = trials, p = successes / n, z2 = z * z;
  const double center = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z / (1 + z2 / n) * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n));
  return {std::max(0.0, center - half), std::min(1.0, center + half)};
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

CampaignSummary Summarize(const std::vector<RunOutcome>& runs) {
  CampaignSummary s;
  s.runs = static_cast<int>(runs.size());
  std::vector<double> errors;
  std::map<std::string, std::pair<double, int>> phase_sum;
  for (const RunOutcome& r : runs) {
    if (r.success) ++s.successes;
    if (!r.cause.empty()) ++s.failure_causes[r.cause];
    if (r.outcome == "landed" || r.outcome == "landed_off_target") {
      errors.push_back(r.landing_error_m);
    }
    for (const auto& [key, h] : r.min_h) {
      auto [it, inserted] = s.worst_min_h.try_emplace(key, CampaignSummary::Worst{h, r.index});
      if (!inserted && h < it->second.value) it->second = {h, r.index};
    }
    for (const auto& [phase, t] : r.phase_time_s) {
      phase_sum[phase].first += t;
      ++phase_sum[phase].second;
    }
  }
  s.landed = static_cast<int>(errors.size());
  s.success_rate = s.runs > 0 ? static_cast<double>(s.successes) / s.runs : 0.0;
  s.success_ci95 = WilsonInterval(s.successes, s.runs);
  s.landing_error_p50_m = Quantile(errors, 0.5);
  s.landing_error_p90_m = Quantile(errors, 0.9);
  s.landing_error_p99_m = Quantile(errors, 0.99);
  s.landing_error_max_m = Quantile(errors, 1.0);
  for (const auto& [phase, sum] : phase_sum) s.mean_phase_time_s[phase] = sum.first / sum.second;
  return s;
}

}  // namespace cbfnav::sim
