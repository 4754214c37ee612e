#include "cbfnav/core/mission/robust_margin.h"

#include <algorithm>
#include <cmath>

#include "cbfnav/config/param_check.h"

namespace cbfnav::core {

std::string RobustMarginParams::Validate() const {
  return config::ParamCheck()
      .InRange("window_s", window_s, 0.0, 2.5)
      .InRange("tilt_floor_rad", tilt_floor_rad, 0.0, 0.5)
      .InRange("tracking_error_floor_mps", tracking_error_floor_mps, 0.0, 1.0)
      .message();
}

void RunningMax::Push(double t_s, double value) {
  if (!std::isfinite(value)) return;
  t_s_[head_] = t_s;
  value_[head_] = value;
  head_ = (head_ + 1) % kCapacity;
  size_ = std::min(size_ + 1, kCapacity);
}

double RunningMax::Max(double t_s, double window_s, double floor) const {
  double best = floor;
  for (int k = 0; k < size_; ++k) {
    if (t_s_[k] >= t_s - window_s) best = std::max(best, value_[k]);
  }
  return best;
}

}  // namespace cbfnav::core
