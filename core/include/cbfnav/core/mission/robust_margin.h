#pragma once

#include <array>
#include <string>

namespace cbfnav::core {

/// The robust visual lock and funnel (docs/robust_lock.md). The paper's barriers hold for the
/// kinematic model p' = s u. The vehicle tracks u with an error d, and the camera's axis is not
/// where the mission sees the poses from (the autopilot's smoothed body frame): it is tilted from
/// it by an angle phi. So the mission enforces, for the VCBF,
///   s dh/dp . u >= -alpha (h - phi_hat) + ||dh/dp|| delta_hat,
/// which keeps h >= phi_hat against any |d| <= delta_hat, and then the true cone margin is at
/// least h - phi >= 0 while phi <= phi_hat. phi_hat and delta_hat are running estimates: the
/// largest phi and |v - u*| over the last window_s, never below their floors. Off in the paper
/// preset.
struct RobustMarginParams {
  bool enabled = false;
  double window_s = 1.0;                    ///< the running estimates' window, s
  /// phi_hat at least this, rad: 12 degrees, tuned on the nominal campaign's seed 2
  /// (docs/robust_lock.md): the braking tilt the running maximum does not yet know of.
  double tilt_floor_rad = 12.0 * 3.14159265358979323846 / 180.0;
  double tracking_error_floor_mps = 0.02;   ///< delta_hat at least this
  /// The DCBF gets the delta_hat term too (its gradient grows with K1: 2 K1 r, so this costs
  /// speed in the funnel's ring).
  bool descending = false;

  /// Empty when valid, otherwise which field is wrong, its value and the expected range.
  std::string Validate() const;
};

/// The largest value pushed over a trailing time window, without allocation: at most kCapacity
/// samples are kept (100 Hz for 2.5 s), the oldest overwritten first.
class RunningMax {
 public:
  static constexpr int kCapacity = 256;

  void Reset() { size_ = 0; }
  void Push(double t_s, double value);
  /// The largest value pushed at or after t_s - window_s; `floor` when there is none (or when it
  /// is larger).
  double Max(double t_s, double window_s, double floor) const;

 private:
  std::array<double, kCapacity> t_s_{};
  std::array<double, kCapacity> value_{};
  int head_ = 0;  // where the next sample goes
  int size_ = 0;
};

}  // namespace cbfnav::core
