#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "cbfnav/core/control/vehicle_state.h"
#include "cbfnav/sim/plant/quadrotor_plant.h"
#include "cbfnav/sim/sensors/sample_clock.h"
#include "cbfnav/sim/sensors/sensor_noise.h"

namespace cbfnav::sim {

/// What the flight controller's IMU and estimator report: velocity in W, attitude R_W^D and body
/// rate, each with a constant bias and white Gaussian noise (per axis standard deviations).
struct ImuParams {
  double rate_hz = 1000.0;
  Eigen::Vector3d velocity_noise_mps{0.01, 0.01, 0.01};
  Eigen::Vector3d velocity_bias_mps = Eigen::Vector3d::Zero();
  double attitude_noise_rad = 0.002;  ///< per axis of a body-frame rotation vector
  Eigen::Vector3d attitude_bias_rad = Eigen::Vector3d::Zero();  ///< a body-frame rotation vector
  double gyro_noise_radps = 0.003;
  Eigen::Vector3d gyro_bias_radps = Eigen::Vector3d::Zero();
  std::uint64_t seed = 2;

  std::string Validate() const;
};

/// The IMU-like sensor: velocity v_W + b_v + n_v, attitude R_W^D Exp(b_R + n_R), body rate
/// omega_D + b_w + n_w, sampled at rate_hz (no latency), stamped with the sample time. In the
/// simulator the estimator's navigation frame is W itself. No allocation per Poll().
class ImuSensor {
 public:
  /// Throws std::invalid_argument when params.Validate() fails.
  explicit ImuSensor(const ImuParams& params = {});

  /// The sample taken at t_s, or nullopt when none is due.
  std::optional<core::InertialState> Poll(double t_s, const PlantState& truth);

  /// Restarts the clock and the noise seed.
  void Reset();

  const ImuParams& params() const { return params_; }

 private:
  ImuParams params_;
  SampleClock clock_;
  SensorNoise noise_;
};

}  // namespace cbfnav::sim
