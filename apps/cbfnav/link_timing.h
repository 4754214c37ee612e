#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cbfnav/mavlink/codec.h"

namespace cbfnav::app {

/// Order statistics of a sample (latencies, intervals), s.
struct IntervalStats {
  int count = 0;
  double mean_s = 0.0, median_s = 0.0, p99_s = 0.0, max_s = 0.0, std_s = 0.0;
};

/// Statistics of the values themselves.
IntervalStats Stats(std::vector<double> values);
/// Statistics of the intervals between consecutive times.
IntervalStats Intervals(const std::vector<double>& times_s);

/// The decoder's counts by reason, for summary.json and truth.json.
nlohmann::json DecoderJson(const mavlink::DecoderStats& stats);

/// configs/px4/x500.yaml of this source tree.
std::string DefaultVehicleFile();

/// The vehicle's clock as the companion computer sees it: vehicle time = speed * wall time -
/// offset, the offset the smallest seen between a message's stamp and its arrival (the link's
/// least delay), so a late message never moves the clock back. On one machine the offset error
/// is the loopback latency; a vehicle reboot (its clock going back by more than a second)
/// restarts the estimate.
class VehicleClock {
 public:
  explicit VehicleClock(double speed) : speed_(speed) {}
  void Observe(double vehicle_stamp_s, double wall_s);
  bool synced() const { return synced_; }
  double Now(double wall_s) const { return speed_ * wall_s - offset_s_; }
  double speed() const { return speed_; }

 private:
  double speed_;
  double offset_s_ = 0.0;
  bool synced_ = false;
};

}  // namespace cbfnav::app
