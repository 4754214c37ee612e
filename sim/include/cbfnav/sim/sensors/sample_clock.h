#pragma once

namespace cbfnav::sim {

/// A fixed-rate sampling schedule for sensors polled at a faster rate: samples at 0, 1/rate,
/// 2/rate, ... counted in whole periods so no drift accumulates.
class SampleClock {
 public:
  explicit SampleClock(double rate_hz = 1.0) : period_s_(1.0 / rate_hz) {}

  /// True when a sample is due at t_s (then the next one is scheduled).
  bool Due(double t_s) {
    // Half a microsecond of slack absorbs the rounding of t accumulated in whole steps.
    if (t_s + 5e-7 < static_cast<double>(next_) * period_s_) return false;
    next_ = static_cast<long long>((t_s + 5e-7) / period_s_) + 1;
    return true;
  }

  void Reset() { next_ = 0; }
  double period_s() const { return period_s_; }

 private:
  double period_s_;
  long long next_ = 0;
};

}  // namespace cbfnav::sim
