#pragma once

#include <cstdint>
#include <random>
#include <string>

#include <Eigen/Core>

#include "cbfnav/sim/wind/landing_gust.h"

namespace cbfnav::sim {

/// Mean wind plus Dryden turbulence (MIL-F-8785C, low-altitude model).
struct WindParams {
  double mean_speed_mps = 5.0;  ///< the paper: about 5 m/s
  /// Direction the air moves toward, in W's horizontal plane, from X_W toward Y_W, rad.
  double direction_rad = 0.0;
  bool turbulence = true;
  /// W20, the wind speed 20 ft above ground that sets the intensities: sigma_w = 0.1 W20,
  /// sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4 (h in ft).
  double w20_mps = 5.0;
  /// Height above ground for the scale lengths L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2
  /// (h in ft), m. The low-altitude model holds for 10 ft <= h <= 1000 ft; a drone hopping
  /// between robots flies below 10 ft, so the default is the model's floor.
  double altitude_m = 3.048;
  /// Speed of the frozen turbulence field past the drone (Taylor's hypothesis): the mean wind,
  /// but at least this, m/s.
  double min_airspeed_mps = 1.0;
  /// The shaping filters run at this rate and the wind is interpolated linearly between their
  /// samples: the turbulence's corners lie below 2 rad/s, so 100 Hz loses nothing and costs a
  /// tenth of drawing noise at the plant's 1 kHz.
  double sample_rate_hz = 100.0;
  std::uint64_t seed = 1;
  /// A discrete gust during the landing, beside the turbulence (off by default).
  LandingGustParams landing_gust;

  std::string Validate() const;
};

/// The wind velocity in W, advanced at a fixed sample period. The three turbulence components
/// (u along the mean wind, v across it, w vertical) are Dryden shaping filters driven by seeded
/// white Gaussian noise:
///   H_u = sigma_u sqrt(2 L_u / (pi V)) / (1 + (L_u/V) s)
///   H_v,w = sigma sqrt(L / (pi V)) (1 + sqrt(3) (L/V) s) / (1 + (L/V) s)^2
/// discretized at params.sample_rate_hz exactly (first order) or as two cascaded exact lags
/// (second order), with the output scaled so that its stationary variance is exactly sigma^2 at
/// the knots, and interpolated linearly in between. Step() does not allocate and never throws.
class DrydenWind {
 public:
  /// dt_s: the caller's step (the plant's). Throws std::invalid_argument when params.Validate()
  /// fails or dt_s is not positive.
  DrydenWind(const WindParams& params, double dt_s);

  /// Advances by dt_s; returns the wind velocity in W, m/s.
  const Eigen::Vector3d& Step();

  /// The current wind velocity in W (mean plus turbulence).
  const Eigen::Vector3d& velocity_W() const { return velocity_W_; }
  const Eigen::Vector3d& mean_W() const { return mean_W_; }

  /// Back to the seed's first draw (a fresh stationary start).
  void Reset();

  /// The model's intensities (u, v, w), m/s, and scale lengths (u, v, w), m.
  const Eigen::Vector3d& sigma_mps() const { return sigma_; }
  const Eigen::Vector3d& scale_length_m() const { return length_; }
  double airspeed_mps() const { return airspeed_; }
  const WindParams& params() const { return params_; }

 private:
  // One component: x' = A x + b n (n ~ N(0, 1)), output c . x; x starts as L z, z ~ N(0, I),
  // with L L^T the stationary covariance, so the turbulence is stationary from the first step.
  struct ShapingFilter {
    Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
    Eigen::Matrix2d L = Eigen::Matrix2d::Zero();
    Eigen::Vector2d b = Eigen::Vector2d::Zero();
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    Eigen::Vector2d x = Eigen::Vector2d::Zero();
  };
  Eigen::Vector3d AdvanceFilters();  // one sample period; returns the gust (u, v, w)
  static ShapingFilter MakeFilter(double sigma, double length_m, double airspeed_mps, double dt_s,
                                  bool second_order);

  WindParams params_;
  Eigen::Vector3d sigma_;
  Eigen::Vector3d length_;
  double airspeed_ = 1.0;
  Eigen::Vector3d mean_W_;
  Eigen::Matrix3d R_W_wind_;  ///< columns: u, v, w axes in W
  ShapingFilter filters_[3];
  double dt_s_ = 0.001;
  double period_s_ = 0.01;
  double phase_s_ = 0.0;  ///< time since gust_prev_'s knot, in [0, period)
  Eigen::Vector3d gust_prev_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d gust_next_ = Eigen::Vector3d::Zero();
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
  Eigen::Vector3d velocity_W_;
};

}  // namespace cbfnav::sim
