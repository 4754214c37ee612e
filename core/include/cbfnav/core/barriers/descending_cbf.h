#pragma once

#include <string>

#include "cbfnav/core/barriers/barrier_function.h"

namespace cbfnav::core {

/// The parameters of eq. (dcbf): K1 scales the funnel horizontally (1/m^2), K2 vertically (m),
/// K3 shifts it (m: the altitude above the target that the drone must keep).
struct DescendingCbfParams {
  double K1 = 0.0;
  double K2 = 0.0;
  double K3 = 1.75;

  /// Empty when valid (all finite and >= 0), otherwise which one is wrong and its value.
  std::string Validate() const;
};

/// The descending CBF h_d of eq. (dcbf):
///   h_d = -z_T - K1 K2 l exp(-K1 l) - K3,  l = x_T^2 + y_T^2,
/// with p_T = [x_T, y_T, z_T] the drone's position in the target frame T (z-down: the drone above
/// the target has z_T < 0). h_d >= 0 keeps the drone at least K3 above the target, and higher
/// still on a ring of radius 1/sqrt(K1) where the bump peaks at K2/e. p_T' = u (sign +1).
class DescendingCbf final : public BarrierFunction {
 public:
  /// Throws std::invalid_argument when params.Validate() fails.
  explicit DescendingCbf(const DescendingCbfParams& params = {});

  std::string_view name() const override { return "descending"; }
  BarrierEvaluation Evaluate(const Eigen::Vector3d& p_T_D) const override;
  void SetSwitchingParams(const DescendingCbfParams& params) override { set_params(params); }

  /// Re-parameterizes the barrier at a phase switch. Throws std::invalid_argument when invalid.
  void set_params(const DescendingCbfParams& params);
  const DescendingCbfParams& params() const { return params_; }

 private:
  DescendingCbfParams params_;
};

/// The smallest squared horizontal distance l_T^D used by the switching rule, m^2 (1 cm radius):
/// K1 = 1/l diverges as the drone switches straight above the target.
inline constexpr double kMinSwitchingSquaredDistance_m2 = 1e-4;

/// The switching rule of eq. (K1_K2): the funnel's peak is put at the switching state p_T^*, so
/// h_d(p_T^*) = 0 and the boundary is level there:
///   K1 = 1 / max(l^*, min_l),  K2 = -e (z^* + K3),  and K2 = 0 when z^* > -K3
/// (the drone is already below the K3 altitude: the barrier becomes the plane z_T = -K3).
DescendingCbfParams SwitchDescendingParams(const Eigen::Vector3d& p_T_D_at_switch, double K3,
                                           double min_l_m2 = kMinSwitchingSquaredDistance_m2);

}  // namespace cbfnav::core
