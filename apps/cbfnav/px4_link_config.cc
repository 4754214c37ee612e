#include "px4_link_config.h"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "cbfnav/config/config_error.h"
#include "cbfnav/config/yaml_fields.h"

namespace cbfnav::app {
namespace {

// A number of one section, its default when absent, within [lo, hi]: the shared reader's
// messages ("<file>: offboard.command_attempts = 0: expected a number in [1, 100]").
double Bounded(config::YamlFields& f, const char* key, double fallback, double lo, double hi) {
  double value = fallback;
  f.FiniteNumber(key, &value);
  std::ostringstream expected;
  expected << "a number in [" << lo << ", " << hi << "]";
  f.CheckRange(key, value, lo, hi, expected.str());
  return value;
}

}  // namespace

Px4LinkConfig LoadPx4LinkConfig(const std::string& path) {
  const YAML::Node root =
      config::ParseYaml(config::ReadTextFile(path, "the PX4 link config file"), path);
  if (!root.IsMap()) {
    throw config::ConfigError(path + ": expected a map of sections (thrust_model, offboard, vehicle)");
  }
  config::YamlFields top(root, "", path);
  Px4LinkConfig c;
  config::YamlFields thrust = top.Map("thrust_model");
  c.thrust.curve_factor = Bounded(thrust, "curve_factor", c.thrust.curve_factor, 0.0, 1.0);
  if (thrust.Has("hover_thrust")) {
    if (thrust.Has("max_thrust_N")) {
      thrust.Problem("max_thrust_N", "given with hover_thrust: give one");
    }
    const double hover = Bounded(thrust, "hover_thrust", 0.5, 0.05, 0.95);
    const double mass = Bounded(thrust, "mass_kg", 2.0, 0.05, 100.0);
    c.thrust = mavlink::px4::ThrustModel::FromHoverThrust(hover, mass, c.thrust.curve_factor);
  } else {
    c.thrust.max_thrust_N = Bounded(thrust, "max_thrust_N", c.thrust.max_thrust_N, 0.1, 1e4);
    Bounded(thrust, "mass_kg", 0.0, 0.0, 100.0);  // meaningful only with hover_thrust
  }
  thrust.RejectUnknownKeys();

  config::YamlFields off = top.Map("offboard");
  OffboardTiming& o = c.offboard;
  o.telemetry_timeout_s = Bounded(off, "telemetry_timeout_s", o.telemetry_timeout_s, 0.05, 60.0);
  o.heartbeat_timeout_s = Bounded(off, "heartbeat_timeout_s", o.heartbeat_timeout_s, 0.1, 60.0);
  o.connect_timeout_s = Bounded(off, "connect_timeout_s", o.connect_timeout_s, 0.1, 3600.0);
  o.stream_before_mode_s = Bounded(off, "stream_before_mode_s", o.stream_before_mode_s, 1.0, 60.0);
  o.command_timeout_s = Bounded(off, "command_timeout_s", o.command_timeout_s, 0.05, 60.0);
  o.command_attempts =
      static_cast<int>(Bounded(off, "command_attempts", o.command_attempts, 1, 100));
  o.camera_timeout_s = Bounded(off, "camera_timeout_s", o.camera_timeout_s, 0.01, 60.0);
  o.video_latency_s = Bounded(off, "video_latency_s", o.video_latency_s, 0.0, 2.0);
  off.Bool("fuse_vehicle_velocity", &o.fuse_vehicle_velocity);
  o.vehicle_velocity_sigma_mps =
      Bounded(off, "vehicle_velocity_sigma_mps", o.vehicle_velocity_sigma_mps, 1e-4, 10.0);
  off.Bool("fuse_barometer", &o.fuse_barometer);
  o.barometer_sigma_m = Bounded(off, "barometer_sigma_m", o.barometer_sigma_m, 1e-3, 100.0);
  o.barometer_zero_samples = static_cast<int>(
      Bounded(off, "barometer_zero_samples", o.barometer_zero_samples, 1, 1000));
  off.RejectUnknownKeys();

  config::YamlFields veh = top.Map("vehicle");
  VehicleParams& v = c.vehicle;
  v.offboard_loss_timeout_s =
      Bounded(veh, "offboard_loss_timeout_s", v.offboard_loss_timeout_s, 0.05, 60.0);
  v.hold_before_land_s = Bounded(veh, "hold_before_land_s", v.hold_before_land_s, 0.0, 600.0);
  v.land_speed_mps = Bounded(veh, "land_speed_mps", v.land_speed_mps, 0.05, 5.0);
  v.attitude_rate_hz = Bounded(veh, "attitude_rate_hz", v.attitude_rate_hz, 1.0, 1000.0);
  v.imu_rate_hz = Bounded(veh, "imu_rate_hz", v.imu_rate_hz, 1.0, 1000.0);
  v.position_rate_hz = Bounded(veh, "position_rate_hz", v.position_rate_hz, 1.0, 1000.0);
  v.heading_rad = Bounded(veh, "heading_deg", 0.0, -360.0, 360.0) * std::numbers::pi / 180.0;
  v.field_elevation_m = Bounded(veh, "field_elevation_m", v.field_elevation_m, -500.0, 9000.0);
  veh.RejectUnknownKeys();
  top.RejectUnknownKeys();
  return c;
}

}  // namespace cbfnav::app
