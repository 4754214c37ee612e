#include "cbfnav/core/barriers/descending_cbf.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "cbfnav/frames/format.h"

namespace cbfnav::core {

std::string DescendingCbfParams::Validate() const {
  const auto check = [](const char* name, double value) -> std::string {
    if (std::isfinite(value) && value >= 0.0) return {};
    return std::string(name) + " = " + FormatNumber(value) + " must be finite and >= 0";
  };
  for (const std::string& why : {check("K1", K1), check("K2", K2), check("K3", K3)}) {
    if (!why.empty()) return why;
  }
  return {};
}

DescendingCbf::DescendingCbf(const DescendingCbfParams& params) { set_params(params); }

void DescendingCbf::set_params(const DescendingCbfParams& params) {
  if (const std::string why = params.Validate(); !why.empty()) {
    throw std::invalid_argument("DescendingCbf: " + why);
  }
  params_ = params;
}

BarrierEvaluation DescendingCbf::Evaluate(const Eigen::Vector3d& p_T_D) const {
  const auto& [K1, K2, K3] = params_;
  const double x = p_T_D.x();
  const double y = p_T_D.y();
  const double l = x * x + y * y;  // l_T^D
  const double decay = std::exp(-K1 * l);

  BarrierEvaluation out;
  out.h = -p_T_D.z() - K1 * K2 * l * decay - K3;  // eq. (dcbf)
  const double radial = 2.0 * K1 * K2 * (K1 * l - 1.0) * decay;  // eq. (hd_derivative)
  out.dh_dp = Eigen::Vector3d(radial * x, radial * y, -1.0);
  return out;
}

DescendingCbfParams SwitchDescendingParams(const Eigen::Vector3d& p_T_D_at_switch, double K3,
                                           double min_l_m2) {
  const double x = p_T_D_at_switch.x();
  const double y = p_T_D_at_switch.y();
  const double l = x * x + y * y;
  // Below the K3 altitude the peak would lie under the drone: the paper clamps z* to -K3.
  const double z_peak = std::min(p_T_D_at_switch.z(), -K3);

  DescendingCbfParams params;
  params.K1 = 1.0 / std::max(l, min_l_m2);   // eq. (K1_K2)
  params.K2 = std::max(0.0, -std::numbers::e * (z_peak + K3));  // +0, not -0, at z* = -K3
  params.K3 = K3;
  return params;
}

}  // namespace cbfnav::core
