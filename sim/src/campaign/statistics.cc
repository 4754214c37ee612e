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

Tail TailOf(const std::vector<std::pair<int, double>>& values, bool lower_is_worse) {
  Tail t;
  t.runs = static_cast<int>(values.size());
  std::vector<double> v;
  for (const auto& [run, value] : values) {
    v.push_back(value);
    const bool worse = t.worst_run < 0 || (lower_is_worse ? value < t.worst : value > t.worst);
    if (worse) {
      t.worst = value;
      t.worst_run = run;
    }
    if (lower_is_worse ? value < 0.0 : value > 0.0) ++t.past_zero;
  }
  const auto worse_side = [&](double q) { return Quantile(v, lower_is_worse ? 1.0 - q : q); };
  t.p50 = worse_side(0.5);
  t.p90 = worse_side(0.9);
  t.p99 = worse_side(0.99);
  if (v.empty()) t.worst = std::numeric_limits<double>::quiet_NaN();
  return t;
}

CampaignSummary Summarize(const std::vector<RunOutcome>& runs) {
  CampaignSummary s;
  s.runs = static_cast<int>(runs.size());
  std::vector<double> errors;
  std::map<std::string, std::pair<double, int>> phase_sum;
  std::map<std::string, std::vector<std::pair<int, double>>> min_h, markers_out, lost_by_phase;
  std::vector<std::pair<int, double>> altitudes, nav_position, nav_velocity, pose_lost;
  for (const RunOutcome& r : runs) {
    if (r.success) ++s.successes;
    if (!r.cause.empty()) ++s.failure_causes[r.cause];
    if (r.outcome == "landed" || r.outcome == "landed_off_target") {
      errors.push_back(r.landing_error_m);
    }
    for (const auto& [key, h] : r.min_h) min_h[key].emplace_back(r.index, h);
    for (const auto& [key, t] : r.markers_out_s) markers_out[key].emplace_back(r.index, t);
    for (const auto& [key, t] : r.pose_lost_by_phase_s) lost_by_phase[key].emplace_back(r.index, t);
    if (r.outcome != "error") {
      altitudes.emplace_back(r.index, r.max_altitude_m);
      pose_lost.emplace_back(r.index, r.pose_lost_s);
    }
    if (!std::isnan(r.nav_position_error_m)) nav_position.emplace_back(r.index, r.nav_position_error_m);
    if (!std::isnan(r.nav_velocity_error_mps)) {
      nav_velocity.emplace_back(r.index, r.nav_velocity_error_mps);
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
  for (const auto& [key, values] : min_h) s.min_h[key] = TailOf(values, true);
  for (const auto& [key, values] : markers_out) s.markers_out_s[key] = TailOf(values, false);
  s.max_altitude_m = TailOf(altitudes, false);
  s.nav_position_error_m = TailOf(nav_position, false);
  s.nav_velocity_error_mps = TailOf(nav_velocity, false);
  s.pose_lost_s = TailOf(pose_lost, false);
  for (const auto& [key, values] : lost_by_phase) s.pose_lost_by_phase_s[key] = TailOf(values, false);
  return s;
}

}  // namespace cbfnav::sim
