#pragma once

#include <array>
#include <cstdint>
#include <numbers>
#include <string>

#include "cbfnav/sim/plant/world.h"
#include "cbfnav/sim/sensors/relative_pose_source.h"
#include "cbfnav/sim/sensors/sample_clock.h"
#include "cbfnav/sim/sensors/sensor_noise.h"

namespace cbfnav::sim {

struct IdealPoseSensorParams {
  double rate_hz = 30.0;             ///< the paper's camera runs at 30 FPS
  double latency_s = 0.03;           ///< from taking a sample to delivering it
  double position_noise_m = 0.005;   ///< per axis, in D
  double rotation_noise_rad = 0.005;  ///< per axis of a rotation vector in D
  /// A frame is seen when its origin lies within this angle of the body's down axis Z_D (the
  /// camera looks down, parallel to the body axes) and within max_range_m; pi: always seen.
  double visibility_half_angle_rad = std::numbers::pi;
  /// When >= 0, the image's rectangle instead of the cone: a frame is seen when its origin lies
  /// within visibility_half_angle_rad of Z_D along the body's x axis (the image's height with
  /// the default mount) and within this along its y axis (the image's width); negative: the cone.
  double visibility_half_width_rad = -1.0;
  double max_range_m = 100.0;
  std::uint64_t seed = 3;

  /// Empty when valid; latency_s * rate_hz must stay below the in-flight capacity.
  std::string Validate() const;
};

/// A relative-pose sensor that measures the truth: W and T in D with Gaussian noise
/// (position in D, rotation as R_D^F <- Exp(dtheta) R_D^F), sampled at rate_hz, delivered after
/// latency_s. The covariance field carries the configured noise. No allocation per Poll().
class IdealPoseSensor final : public RelativePoseSource {
 public:
  /// At most this many measurements can be in flight (taken, not yet delivered).
  static constexpr int kCapacity = 16;

  /// Throws std::invalid_argument when params.Validate() fails. `world` must outlive the sensor.
  IdealPoseSensor(const IdealPoseSensorParams& params, const World& world);

  std::optional<core::RelativePoseMeasurement> Poll(double t_s, const PlantState& truth) override;
  void Reset() override;
  std::string_view name() const override { return "ideal"; }

  const IdealPoseSensorParams& params() const { return params_; }

 private:
  void AddNoise(core::FramePose* pose);
  bool Visible(const Eigen::Vector3d& p_D_F) const;

  IdealPoseSensorParams params_;
  const World* world_;
  SampleClock clock_;
  std::array<core::RelativePoseMeasurement, kCapacity> in_flight_;
  int head_ = 0;   // oldest in flight
  int count_ = 0;
  SensorNoise noise_;
  Eigen::Matrix<double, 6, 6> covariance_;
};

/// The noiseless relative pose of the truth: p_D^W = -R_D^W p_W^D, R_D^W = (R_W^D)^T,
/// p_D^T = R_D^W (p_W^T - p_W^D), R_D^T = R_D^W R_W^T; both frames valid.
core::RelativePoseMeasurement TrueRelativePose(const PlantState& truth, const World& world,
                                               double stamp_s);

}  // namespace cbfnav::sim
