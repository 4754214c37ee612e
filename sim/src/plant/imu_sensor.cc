#include "cbfnav/sim/sensors/imu_sensor.h"

#include <cmath>
#include <stdexcept>

#include "cbfnav/config/param_check.h"
#include "cbfnav/core/control/vehicle_state.h"
#include "cbfnav/core/navigation/relative_navigator.h"

namespace cbfnav::sim {
namespace {

// How often the slow errors (the biases' and the heading's random walks) move, s; a nanosecond
// short, so that ten 1 ms steps summed in floating point reach it.
constexpr double kSlowErrorPeriod_s = 0.01 - 1e-9;

// I + diag(scale errors) + off-diagonal misalignments, drawn once per run.
Eigen::Matrix3d SensitivityMatrix(const InertialAxesErrors& e, SensorNoise* noise) {
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  S.diagonal() += noise->Draw(e.scale_error_sigma);
  const Eigen::Vector3d upper = noise->Draw(e.misalignment_sigma_rad);
  const Eigen::Vector3d lower = noise->Draw(e.misalignment_sigma_rad);
  S(0, 1) = upper.x(), S(0, 2) = upper.y(), S(1, 2) = upper.z();
  S(1, 0) = lower.x(), S(2, 0) = lower.y(), S(2, 1) = lower.z();
  return S;
}

}  // namespace

std::string_view ToString(ImuModel model) {
  return model == ImuModel::kMems ? "mems" : "ideal_velocity";
}

std::string InertialAxesErrors::Validate(std::string_view prefix) const {
  const std::string p(prefix);
  return config::ParamCheck()
      .NonNegative(p + "noise_density", noise_density)
      .NonNegative(p + "turn_on_bias_sigma", turn_on_bias_sigma)
      .NonNegative(p + "bias_random_walk", bias_random_walk)
      .InRange(p + "scale_error_sigma", scale_error_sigma, 0.0, 0.2)
      .InRange(p + "misalignment_sigma_rad", misalignment_sigma_rad, 0.0, 0.2)
      .message();
}

std::string AttitudeEstimatorParams::Validate() const {
  return config::ParamCheck()
      .InRange("attitude.tilt_time_constant_s", tilt_time_constant_s, 0.01, 1e4)
      .InRange("attitude.gyro_bias_time_constant_s", gyro_bias_time_constant_s, 0.01, 1e5)
      .InRange("attitude.heading_time_constant_s", heading_time_constant_s, 0.01, 1e4)
      .InRange("attitude.magnetometer_noise_rad", magnetometer_noise_rad, 0.0, 1.0)
      .InRange("attitude.heading_offset_rad", heading_offset_rad, -7.0, 7.0)
      .InRange("attitude.heading_random_walk", heading_random_walk, 0.0, 0.1)
      .message();
}

std::string BarometerParams::Validate() const {
  return config::ParamCheck()
      .InRange("barometer.rate_hz", rate_hz, 0.1, 1000.0)
      .InRange("barometer.noise_m", noise_m, 0.0, 100.0)
      .InRange("barometer.bias_random_walk", bias_random_walk, 0.0, 10.0)
      .message();
}

std::string ImuParams::Validate() const {
  if (std::string why = barometer.Validate(); !why.empty()) return why;
  if (std::string why = accel.Validate("accel."); !why.empty()) return why;
  if (std::string why = gyro.Validate("gyro."); !why.empty()) return why;
  if (std::string why = attitude.Validate(); !why.empty()) return why;
  return config::ParamCheck()
      .InRange("rate_hz", rate_hz, 1.0, 100000.0)
      .NonNegative("velocity_noise_mps", velocity_noise_mps)
      .Finite("velocity_bias_mps", velocity_bias_mps)
      .message();
}

ImuSensor::ImuSensor(const ImuParams& params)
    : params_(params), clock_(params.rate_hz), baro_clock_(params.barometer.rate_hz) {
  if (const std::string why = params.Validate(); !why.empty()) {
    throw std::invalid_argument("ImuParams: " + why);
  }
  Reset();
}

void ImuSensor::Reset() {
  clock_.Reset();
  noise_.Reset(params_.seed);
  baro_clock_.Reset();
  baro_noise_.Reset(params_.seed ^ 0xba50ba50ba50ba50ULL);
  baro_bias_m_ = 0.0;
  last_t_s_ = 0.0;
  slow_elapsed_s_ = 0.0;
  // The run's turn-on errors first, in a fixed order, so each run is reproducible from its seed.
  accel_bias_ = noise_.Draw(params_.accel.turn_on_bias_sigma);
  gyro_bias_ = noise_.Draw(params_.gyro.turn_on_bias_sigma);
  accel_sensitivity_ = SensitivityMatrix(params_.accel, &noise_);
  gyro_sensitivity_ = SensitivityMatrix(params_.gyro, &noise_);
  SetHeadingOffset(params_.attitude.heading_offset_rad);
  gyro_bias_estimate_.setZero();
  estimator_started_ = false;
}

void ImuSensor::SetHeadingOffset(double heading_offset_rad) {
  heading_offset_ = heading_offset_rad;
  R_N_W_ = Eigen::AngleAxisd(heading_offset_, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  q_N_W_ = Eigen::Quaterniond(R_N_W_);
}

std::optional<core::ImuSample> ImuSensor::Poll(double t_s, const QuadrotorPlant& plant) {
  if (!clock_.Due(t_s)) return std::nullopt;
  const double dt = std::max(t_s - last_t_s_, 0.0);
  last_t_s_ = t_s;
  const PlantState& truth = plant.state();
  const double sqrt_rate = std::sqrt(params_.rate_hz);

  // The slow errors move by their random walks, at 100 Hz: over 10 ms they move by micro-units,
  // and drawing them at the IMU's 1 kHz took 9 of its 18 normal draws per sample.
  const AttitudeEstimatorParams& a = params_.attitude;
  slow_elapsed_s_ += dt;
  if (slow_elapsed_s_ >= kSlowErrorPeriod_s) {
    const double sqrt_elapsed = std::sqrt(slow_elapsed_s_);
    accel_bias_ += noise_.Draw(params_.accel.bias_random_walk * sqrt_elapsed);
    gyro_bias_ += noise_.Draw(params_.gyro.bias_random_walk * sqrt_elapsed);
    SetHeadingOffset(heading_offset_ + noise_.DrawScalar(a.heading_random_walk * sqrt_elapsed));
    slow_elapsed_s_ = 0.0;
  }

  core::ImuSample out;
  out.stamp_s = t_s;
  const Eigen::Vector3d force_without_noise_D =
      accel_sensitivity_ * plant.specific_force_D() + accel_bias_;
  out.specific_force_D =
      force_without_noise_D + noise_.Draw(params_.accel.noise_density * sqrt_rate);
  out.omega_D = gyro_sensitivity_ * truth.omega_D + gyro_bias_ +
                noise_.Draw(params_.gyro.noise_density * sqrt_rate);

  // The flight controller's complementary filter, started at the truth (aligned at boot).
  const Eigen::Quaterniond q_N_D_true(q_N_W_ * truth.q_W_D);
  if (!estimator_started_) {
    // Aligned at boot, at rest: the true heading, roll and pitch levelled to the accelerometer's
    // gravity, averaged (so its errors are in the estimate from the start, as after minutes of
    // running, and its noise is not).
    const Eigen::Vector3d down_true_D = q_N_D_true.conjugate() * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d down_measured_D = -force_without_noise_D.normalized();
    q_N_D_estimate_ =
        (q_N_D_true * Eigen::Quaterniond::FromTwoVectors(down_true_D, down_measured_D).conjugate())
            .normalized();
    gyro_bias_estimate_ = gyro_bias_;  // learnt at rest before take-off, as PX4's EKF does
    boot_altitude_m_ = -truth.p_W_D.z();
    estimator_started_ = true;
  }
  const Eigen::Matrix3d R_D_N = q_N_D_estimate_.conjugate().toRotationMatrix();
  Eigen::Vector3d correction = Eigen::Vector3d::Zero();  // rad/s, in D
  const double f = out.specific_force_D.norm();
  if (std::abs(f - core::kGravity_mps2) < 0.2 * core::kGravity_mps2) {
    // Roll and pitch: rotate the estimated "down" toward the accelerometer's (-f / |f|).
    const Eigen::Vector3d down_measured_D = -out.specific_force_D / f;
    const Eigen::Vector3d down_estimated_D = R_D_N.col(2);
    correction += down_measured_D.cross(down_estimated_D) / a.tilt_time_constant_s;
  }
  // Heading: toward the magnetometer's, about N's vertical. The true heading less the estimate's
  // is the angle from the estimate's level body x axis to the truth's (one atan2, not two).
  const Eigen::Vector3d x_true_N = q_N_D_true * Eigen::Vector3d::UnitX();
  const Eigen::Vector3d x_estimate_N = q_N_D_estimate_ * Eigen::Vector3d::UnitX();
  const double true_less_estimate =
      std::atan2(x_estimate_N.x() * x_true_N.y() - x_estimate_N.y() * x_true_N.x(),
                 x_estimate_N.x() * x_true_N.x() + x_estimate_N.y() * x_true_N.y());
  const double heading_error =
      core::WrapAngle(true_less_estimate + noise_.DrawScalar(a.magnetometer_noise_rad));
  correction += R_D_N.col(2) * (heading_error / a.heading_time_constant_s);
  gyro_bias_estimate_ -= correction * (dt / a.gyro_bias_time_constant_s);
  const Eigen::Vector3d rate_D = out.omega_D - gyro_bias_estimate_ + correction;
  q_N_D_estimate_ = (q_N_D_estimate_ * RotationFromVector(rate_D * dt)).normalized();
  out.q_N_D = q_N_D_estimate_;
  if (params_.barometer.enabled && baro_clock_.Due(t_s)) {
    const BarometerParams& b = params_.barometer;
    baro_bias_m_ += baro_noise_.DrawScalar(b.bias_random_walk * std::sqrt(baro_clock_.period_s()));
    out.baro_altitude_m =
        -truth.p_W_D.z() - boot_altitude_m_ + baro_bias_m_ + baro_noise_.DrawScalar(b.noise_m);
    out.baro_sigma_m = b.noise_m;
  }
  if (params_.model == ImuModel::kIdealVelocity) {
    out.v_N = R_N_W_ * truth.v_W + params_.velocity_bias_mps +
              noise_.Draw(params_.velocity_noise_mps);
    out.v_N_sigma_mps = params_.velocity_noise_mps.maxCoeff();
  }
  return out;
}

}  // namespace cbfnav::sim
