#pragma once

#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace cbfnav::core {

/// What the flight controller hands the companion computer at the IMU's rate (PX4:
/// HIGHRES_IMU and ATTITUDE_QUATERNION), in the flight controller's local frame N: level, z-down,
/// its heading the flight controller's own (a magnetometer's, drifting slowly against the robots'
/// frames).
struct ImuSample {
  double stamp_s = 0.0;
  /// The accelerometer's specific force in D, m/s^2: what it measures is the acceleration minus
  /// gravity, so at rest and level it reads [0, 0, -9.81] (z-down: the support pushes up).
  Eigen::Vector3d specific_force_D{0.0, 0.0, -9.81};
  Eigen::Vector3d omega_D = Eigen::Vector3d::Zero();  ///< the gyroscope's body rate, rad/s
  /// The flight controller's attitude estimate R_N^D (roll and pitch from its attitude filter,
  /// heading in N).
  Eigen::Quaterniond q_N_D = Eigen::Quaterniond::Identity();
  /// A velocity measurement in N, when the source has one (the simulator's ideal_velocity model;
  /// a flight controller's velocity estimate), m/s, with its per-axis standard deviation.
  std::optional<Eigen::Vector3d> v_N;
  double v_N_sigma_mps = 0.01;
  /// The barometer's altitude above the boot point, up positive, m, when a sample is due (PX4:
  /// HIGHRES_IMU.pressure_alt less its boot reading), with its standard deviation.
  std::optional<double> baro_altitude_m;
  double baro_sigma_m = 0.1;
};

}  // namespace cbfnav::core
