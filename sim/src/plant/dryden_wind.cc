#include "cbfnav/sim/wind/dryden_wind.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cbfnav/frames/format.h"
#include "cbfnav/config/param_check.h"

namespace cbfnav::sim {
namespace {

constexpr double kFeetPerMeter = 1.0 / 0.3048;
constexpr double kMinAltitude_m = 3.048;  // the model's 10 ft floor
constexpr double kMaxAltitude_m = 1000.0 / kFeetPerMeter;  // and its 1000 ft ceiling

}  // namespace

std::string WindParams::Validate() const {
  const std::string gust = landing_gust.Validate();
  if (!gust.empty()) return "landing_gust." + gust;
  return config::ParamCheck()
      .InRange("mean_speed_mps", mean_speed_mps, 0.0, 50.0)
      .InRange("direction_rad", direction_rad, -8.0, 8.0)
      .InRange("w20_mps", w20_mps, 0.0, 50.0)
      .InRange("altitude_m", altitude_m, kMinAltitude_m, kMaxAltitude_m)
      .Positive("min_airspeed_mps", min_airspeed_mps)
      .InRange("sample_rate_hz", sample_rate_hz, 1.0, 100000.0)
      .message();
}

DrydenWind::ShapingFilter DrydenWind::MakeFilter(double sigma, double length_m,
                                                 double airspeed_mps, double dt_s,
                                                 bool second_order) {
  const double a = std::exp(-dt_s * airspeed_mps / length_m);  // one lag with T = L / V
  ShapingFilter f;
  f.b = {1.0, 0.0};
  if (!second_order) {
    // x_k+1 = a x_k + n_k has stationary variance 1 / (1 - a^2).
    f.A(0, 0) = a;
    f.L(0, 0) = 1.0 / std::sqrt(1.0 - a * a);
    f.c = {sigma * std::sqrt(1.0 - a * a), 0.0};
    return f;
  }
  // (1 + sqrt(3) T s) / (1 + T s)^2 = sqrt(3) / (1 + T s) + (1 - sqrt(3)) / (1 + T s)^2:
  // y1 = one lag of the noise, y2 = one lag of y1, output sqrt(3) y1 + (1 - sqrt(3)) y2.
  f.A << a, 0.0, 1.0 - a, a;
  const Eigen::Vector2d shape(std::sqrt(3.0), 1.0 - std::sqrt(3.0));
  // The stationary covariance P = A P A^T + b b^T, solved by hand for this A.
  const double p11 = 1.0 / (1.0 - a * a);
  const double p12 = a * p11 / (1.0 + a);
  const double p22 = ((1.0 - a) * p11 + 2.0 * a * p12) / (1.0 + a);
  Eigen::Matrix2d P;
  P << p11, p12, p12, p22;
  f.c = shape * (sigma / std::sqrt(shape.dot(P * shape)));
  f.L(0, 0) = std::sqrt(p11);
  f.L(1, 0) = p12 / f.L(0, 0);
  f.L(1, 1) = std::sqrt(p22 - f.L(1, 0) * f.L(1, 0));
  return f;
}

DrydenWind::DrydenWind(const WindParams& params, double dt_s)
    : params_(params), dt_s_(dt_s), period_s_(1.0 / params.sample_rate_hz) {
  if (const std::string why = params.Validate(); !why.empty()) {
    throw std::invalid_argument("WindParams: " + why);
  }
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    throw std::invalid_argument("DrydenWind: dt_s = " + FormatNumber(dt_s) +
                                ": expected a finite number > 0");
  }
  // MIL-F-8785C low altitude, lengths in ft.
  const double h_ft = params.altitude_m * kFeetPerMeter;
  const double shape = 0.177 + 0.000823 * h_ft;
  const double sigma_w = 0.1 * params.w20_mps;
  const double sigma_uv = sigma_w / std::pow(shape, 0.4);
  const double length_uv = h_ft / std::pow(shape, 1.2) / kFeetPerMeter;
  sigma_ = {sigma_uv, sigma_uv, sigma_w};
  length_ = {length_uv, length_uv, params.altitude_m};
  airspeed_ = std::max(params.mean_speed_mps, params.min_airspeed_mps);

  const Eigen::Vector3d along(std::cos(params.direction_rad), std::sin(params.direction_rad), 0.0);
  R_W_wind_.col(0) = along;
  R_W_wind_.col(1) = Eigen::Vector3d(-along.y(), along.x(), 0.0);
  R_W_wind_.col(2) = Eigen::Vector3d::UnitZ();
  mean_W_ = params.mean_speed_mps * along;
  for (int i = 0; i < 3; ++i) {
    filters_[i] = MakeFilter(sigma_[i], length_[i], airspeed_, period_s_, /*second_order=*/i > 0);
  }
  Reset();
}

void DrydenWind::Reset() {
  rng_.seed(params_.seed);
  normal_.reset();
  for (ShapingFilter& f : filters_) {
    const double z0 = normal_(rng_);
    const double z1 = normal_(rng_);
    f.x = params_.turbulence ? Eigen::Vector2d(f.L * Eigen::Vector2d(z0, z1))
                             : Eigen::Vector2d::Zero();
  }
  gust_prev_ = Eigen::Vector3d(filters_[0].c.dot(filters_[0].x), filters_[1].c.dot(filters_[1].x),
                               filters_[2].c.dot(filters_[2].x));
  gust_next_ = params_.turbulence ? AdvanceFilters() : gust_prev_;
  phase_s_ = 0.0;
  velocity_W_ = mean_W_ + R_W_wind_ * gust_prev_;
}

Eigen::Vector3d DrydenWind::AdvanceFilters() {
  Eigen::Vector3d gust;  // u, v, w: the mean-wind axes
  for (int i = 0; i < 3; ++i) {
    ShapingFilter& f = filters_[i];
    f.x = f.A * f.x + f.b * normal_(rng_);
    gust[i] = f.c.dot(f.x);
  }
  return gust;
}

const Eigen::Vector3d& DrydenWind::Step() {
  if (!params_.turbulence) return velocity_W_;
  phase_s_ += dt_s_;
  // Half a nanosecond of slack: a step that lands on a knot counts as reaching it.
  while (phase_s_ >= period_s_ - 5e-10) {
    phase_s_ = std::max(0.0, phase_s_ - period_s_);
    gust_prev_ = gust_next_;
    gust_next_ = AdvanceFilters();
  }
  const double s = phase_s_ / period_s_;
  velocity_W_ = mean_W_ + R_W_wind_ * ((1.0 - s) * gust_prev_ + s * gust_next_);
  return velocity_W_;
}

}  // namespace cbfnav::sim
