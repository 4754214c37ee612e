#pragma once

#include <cstdint>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "cbfnav/core/navigation/imu_sample.h"
#include "cbfnav/sim/plant/quadrotor_plant.h"
#include "cbfnav/sim/sensors/sample_clock.h"
#include "cbfnav/sim/sensors/sensor_noise.h"

namespace cbfnav::sim {

/// What the flight controller's sensors report (docs/navigation.md, "The IMU model").
enum class ImuModel {
  kMems,           ///< an accelerometer and a gyroscope with a MEMS part's errors (the default)
  kIdealVelocity,  ///< as kMems, plus the true velocity with white noise: the old sensor
};

std::string_view ToString(ImuModel model);

/// One inertial sensor axis triple's errors: white noise, a turn-on bias drawn per run, a bias
/// random walk, a scale error and an axis misalignment drawn per run.
struct InertialAxesErrors {
  double noise_density = 0.0;        ///< per sqrt(Hz)
  double turn_on_bias_sigma = 0.0;   ///< per axis, drawn once per run
  double bias_random_walk = 0.0;     ///< per sqrt(s)
  double scale_error_sigma = 0.0;    ///< relative, per axis, drawn once per run
  double misalignment_sigma_rad = 0.0;  ///< cross-axis terms of the sensitivity matrix, per run

  std::string Validate(std::string_view prefix) const;
};

/// The flight controller's attitude estimator (docs/navigation.md, "The IMU model"): a
/// complementary filter on the simulated IMU, as the flight controller runs one on its own
/// sensors. It integrates the gyroscope, levels roll and pitch toward the accelerometer's
/// gravity direction (with time constant tilt_time_constant_s, only while the specific force is
/// within 20 % of 1 g), estimates the gyroscope's bias with an integral term, and steers the
/// heading toward a magnetometer's: the heading in N, which starts heading_offset_rad from W's
/// and random-walks. So its roll and pitch err the way a real estimator's do: by the
/// accelerometer's own errors at rest, and by a fraction of a degree in accelerations.
struct AttitudeEstimatorParams {
  double tilt_time_constant_s = 5.0;
  double gyro_bias_time_constant_s = 60.0;  ///< of the integral term that learns the gyro bias
  double heading_time_constant_s = 10.0;
  double magnetometer_noise_rad = 0.01;     ///< white, of the magnetometer's heading
  double heading_offset_rad = 0.0;          ///< N's heading from W's at the start
  double heading_random_walk = 0.0;         ///< of N against W, rad/sqrt(s)

  std::string Validate() const;
};

/// The flight controller's barometer: its pressure altitude above the boot point (PX4:
/// HIGHRES_IMU.pressure_alt, less the boot reading), up positive: on by default, as every flight
/// controller has one (docs/navigation.md, "The barometer"). Its noise comes from its own
/// generator, so turning it off leaves the IMU's samples as they were.
struct BarometerParams {
  bool enabled = true;
  double rate_hz = 50.0;
  /// White noise per sample, m: the MS5611's 0.012 mbar RMS at its highest oversampling.
  double noise_m = 0.1;
  /// Random walk of the reading against the truth, m/sqrt(s): the weather and the sensor's
  /// temperature drift over a flight.
  double bias_random_walk = 0.01;

  std::string Validate() const;
};

struct ImuParams {
  ImuModel model = ImuModel::kMems;
  double rate_hz = 1000.0;
  /// Bosch BMI088 (Pixhawk 6C/6X), from its data sheet; the biases are what remains after
  /// PX4's calibration (configs/plant/x500.yaml cites each figure).
  InertialAxesErrors accel{.noise_density = 1.7e-3,
                           .turn_on_bias_sigma = 0.03,
                           .bias_random_walk = 1e-3,
                           .scale_error_sigma = 0.005,
                           .misalignment_sigma_rad = 0.005};
  InertialAxesErrors gyro{.noise_density = 0.014 * std::numbers::pi / 180.0,
                          .turn_on_bias_sigma = 0.1 * std::numbers::pi / 180.0,
                          .bias_random_walk = 5.7e-4 * std::numbers::pi / 180.0,
                          .scale_error_sigma = 0.01,
                          .misalignment_sigma_rad = 0.01};
  AttitudeEstimatorParams attitude{.heading_offset_rad = 0.35, .heading_random_walk = 1e-3};
  /// kIdealVelocity: the velocity measurement's noise and bias in N, m/s.
  Eigen::Vector3d velocity_noise_mps{0.01, 0.01, 0.01};
  Eigen::Vector3d velocity_bias_mps = Eigen::Vector3d::Zero();
  BarometerParams barometer;
  std::uint64_t seed = 2;

  std::string Validate() const;
};

/// The simulated flight controller's IMU and attitude estimator, sampled at rate_hz: specific
/// force f = (I + S_a) f_true + b_a + n_a and rate w = (I + S_g) w_true + b_g + n_g in D (S the
/// scale and misalignment, b the bias, turned on per run and then random-walking), the attitude
/// R_N^D from the estimator of AttitudeEstimatorParams, and with kIdealVelocity the velocity in
/// N. No allocation per Poll().
class ImuSensor {
 public:
  /// Throws std::invalid_argument when params.Validate() fails.
  explicit ImuSensor(const ImuParams& params = {});

  /// The sample at t_s (its specific force from the plant's last step), or nullopt when none is
  /// due.
  std::optional<core::ImuSample> Poll(double t_s, const QuadrotorPlant& plant);

  /// Restarts the clock and the noise seed, and draws the run's turn-on errors again.
  void Reset();

  const ImuParams& params() const { return params_; }
  /// The truth of this run's errors, for tests and for judging the navigator.
  const Eigen::Vector3d& accel_bias_D() const { return accel_bias_; }
  const Eigen::Vector3d& gyro_bias_D() const { return gyro_bias_; }
  double heading_offset_rad() const { return heading_offset_; }
  /// R_N^W now: the flight controller's frame N against the base's W.
  const Eigen::Matrix3d& R_N_W() const { return R_N_W_; }

 private:
  void SetHeadingOffset(double heading_offset_rad);

  ImuParams params_;
  SampleClock clock_;
  SensorNoise noise_;
  double last_t_s_ = 0.0;
  double slow_elapsed_s_ = 0.0;  // since the slow errors last moved
  Eigen::Vector3d accel_bias_, gyro_bias_;
  Eigen::Matrix3d accel_sensitivity_, gyro_sensitivity_;
  double heading_offset_ = 0.0;
  // R_N^W and its quaternion, recomputed only when the heading offset moves (100 Hz, not 1 kHz).
  Eigen::Matrix3d R_N_W_ = Eigen::Matrix3d::Identity();
  Eigen::Quaterniond q_N_W_ = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond q_N_D_estimate_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d gyro_bias_estimate_ = Eigen::Vector3d::Zero();
  bool estimator_started_ = false;
  SampleClock baro_clock_;
  SensorNoise baro_noise_;
  double baro_bias_m_ = 0.0;
  double boot_altitude_m_ = 0.0;
};

}  // namespace cbfnav::sim
