#include "cbfnav/sim/wind/landing_gust.h"

#include <cmath>
#include <numbers>

#include "cbfnav/config/param_check.h"

namespace cbfnav::sim {

std::string LandingGustParams::Validate() const {
  return config::ParamCheck()
      .InRange("peak_speed_mps", peak_speed_mps, 0.0, 30.0)
      .InRange("duration_s", duration_s, 0.1, 20.0)
      .InRange("delay_s", delay_s, 0.0, 60.0)
      .InRange("direction_rad", direction_rad, -8.0, 8.0)
      .message();
}

LandingGust::LandingGust(const LandingGustParams& params)
    : params_(params),
      direction_W_(std::cos(params.direction_rad), std::sin(params.direction_rad), 0.0) {}

void LandingGust::Arm(double t_s) {
  if (!onset_s_) onset_s_ = t_s + params_.delay_s;
}

std::optional<Eigen::Vector3d> LandingGust::VelocityAt(double t_s) const {
  if (!params_.enabled() || !onset_s_) return std::nullopt;
  const double into_s = t_s - *onset_s_;
  if (into_s < 0.0 || into_s > params_.duration_s) return std::nullopt;
  const double speed_mps = 0.5 * params_.peak_speed_mps *
                           (1.0 - std::cos(2.0 * std::numbers::pi * into_s / params_.duration_s));
  return Eigen::Vector3d(speed_mps * direction_W_);
}

}  // namespace cbfnav::sim
