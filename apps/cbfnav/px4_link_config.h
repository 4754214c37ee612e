#pragma once

#include <string>

#include "cbfnav/mavlink/px4.h"

namespace cbfnav::app {

/// The companion computer's side of the offboard protocol (`cbfnav offboard`).
struct OffboardTiming {
  double telemetry_timeout_s = 1.0;
  double heartbeat_timeout_s = 3.0;
  double connect_timeout_s = 30.0;
  double stream_before_mode_s = 1.5;
  double command_timeout_s = 1.0;
  int command_attempts = 3;
  double camera_timeout_s = 0.5;
  double video_latency_s = 0.06;
  /// Fuse LOCAL_POSITION_NED's velocity in the navigator (a vehicle with GPS or optical flow), with
  /// this standard deviation; off by default: the markers alone aid the inertial filter.
  bool fuse_vehicle_velocity = false;
  double vehicle_velocity_sigma_mps = 0.05;
  /// Fuse HIGHRES_IMU's pressure altitude (the vehicle's barometer, which holds the vertical when
  /// no marker is seen), with this standard deviation, zeroed on the mean of the first
  /// barometer_zero_samples readings.
  bool fuse_barometer = true;
  double barometer_sigma_m = 0.1;
  int barometer_zero_samples = 25;
};

/// The vehicle's parameters (`cbfnav sitl` flies them; on PX4 they are its parameters).
struct VehicleParams {
  double offboard_loss_timeout_s = 1.0;  ///< COM_OF_LOSS_T
  double hold_before_land_s = 2.0;
  double land_speed_mps = 0.5;           ///< MPC_LAND_SPEED
  double attitude_rate_hz = 100.0;
  double imu_rate_hz = 100.0;
  double position_rate_hz = 50.0;
  double heading_rad = 0.0;              ///< W's x axis from north, toward east
  /// The field's pressure altitude above sea level, m: what the barometer reads at the boot
  /// point (HIGHRES_IMU.pressure_alt is above sea level).
  double field_elevation_m = 488.0;
};

/// configs/px4/x500.yaml.
struct Px4LinkConfig {
  mavlink::px4::ThrustModel thrust;
  OffboardTiming offboard;
  VehicleParams vehicle;
};

/// Reads a vehicle file. Throws std::invalid_argument naming the file, the key path, the value and
/// what was expected; unknown keys are errors.
Px4LinkConfig LoadPx4LinkConfig(const std::string& path);

}  // namespace cbfnav::app
