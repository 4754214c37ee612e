#include "link_timing.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace cbfnav::app {

IntervalStats Stats(std::vector<double> v) {
  IntervalStats s;
  s.count = static_cast<int>(v.size());
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) {
    return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
  };
  s.mean_s = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  s.median_s = at(0.5);
  s.p99_s = at(0.99);
  s.max_s = v.back();
  double sum2 = 0.0;
  for (const double x : v) sum2 += (x - s.mean_s) * (x - s.mean_s);
  s.std_s = std::sqrt(sum2 / static_cast<double>(v.size()));
  return s;
}

IntervalStats Intervals(const std::vector<double>& times_s) {
  std::vector<double> d;
  for (std::size_t i = 1; i < times_s.size(); ++i) d.push_back(times_s[i] - times_s[i - 1]);
  return Stats(std::move(d));
}

nlohmann::json DecoderJson(const mavlink::DecoderStats& d) {
  return {{"frames", d.frames},           {"bytes_skipped", d.bytes_skipped},
          {"crc_errors", d.crc_errors},   {"unknown_ids", d.unknown_ids},
          {"bad_lengths", d.bad_lengths}, {"unsupported", d.unsupported},
          {"truncated", d.truncated}};
}

std::string DefaultVehicleFile() { return std::string(CBFNAV_SOURCE_DIR) + "/configs/px4/x500.yaml"; }

void VehicleClock::Observe(double vehicle_stamp_s, double wall_s) {
  const double offset = speed_ * wall_s - vehicle_stamp_s;
  if (!synced_ || offset < offset_s_ || offset > offset_s_ + 1.0 + speed_) {
    offset_s_ = offset;
    synced_ = true;
  }
}

}  // namespace cbfnav::app
