#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>

namespace cbfnav::sim {

/// A discrete gust that hits the landing (the funnel family of docs/montecarlo.md): the
/// 1-cosine shape of MIL-F-8785C's discrete gust, horizontal, added to the mean wind and the
/// turbulence. It starts delay_s after the mission enters its landing phase, so that it meets
/// the drone inside the DCBF's funnel, where a gust the filter does not brace for pushes the
/// vehicle out of the camera's view of the target and off the platform.
struct LandingGustParams {
  double peak_speed_mps = 0.0;  ///< the gust's peak; 0: no gust
  double duration_s = 1.0;      ///< from onset back to calm
  double delay_s = 0.0;         ///< after the landing phase starts
  /// Direction the air moves toward, in W's horizontal plane, from X_W toward Y_W, rad.
  double direction_rad = 0.0;

  bool enabled() const { return peak_speed_mps > 0.0; }
  std::string Validate() const;
};

/// The gust's velocity in W over time, once armed. Never throws, no allocation.
class LandingGust {
 public:
  explicit LandingGust(const LandingGustParams& params);

  /// The landing phase started at t_s; later calls keep the first start.
  void Arm(double t_s);
  bool armed() const { return onset_s_.has_value(); }

  /// v(t) = A/2 (1 - cos(2 pi (t - t0) / T)) along the gust's direction for t0 <= t <= t0 + T,
  /// with t0 = the landing's start + delay_s; nullopt outside it (and before Arm).
  std::optional<Eigen::Vector3d> VelocityAt(double t_s) const;

 private:
  LandingGustParams params_;
  Eigen::Vector3d direction_W_;
  std::optional<double> onset_s_;
};

}  // namespace cbfnav::sim
