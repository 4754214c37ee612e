#include "px4_link_config.h"

#include <cmath>
#include <numbers>
#include <set>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace cbfnav::app {
namespace {

// One section's reader: each key read once by name, a key not read is an error.
class Section {
 public:
  Section(const YAML::Node& root, const std::string& name, const std::string& file)
      : node_(root[name]), name_(name), file_(file) {
    if (node_ && !node_.IsMap()) Fail(name_, "expected a map");
  }

  double Number(const std::string& key, double fallback, double lo, double hi) {
    seen_.insert(key);
    if (!node_ || !node_[key]) return fallback;
    double value = 0.0;
    try {
      value = node_[key].as<double>();
    } catch (const YAML::Exception&) {
      Fail(name_ + "." + key, "= " + YAML::Dump(node_[key]) + ": expected a number");
    }
    if (!(std::isfinite(value) && value >= lo && value <= hi)) {
      std::ostringstream why;
      why << "= " << value << ": expected a number in [" << lo << ", " << hi << "]";
      Fail(name_ + "." + key, why.str());
    }
    return value;
  }

  bool Bool(const std::string& key, bool fallback) {
    seen_.insert(key);
    if (!node_ || !node_[key]) return fallback;
    try {
      return node_[key].as<bool>();
    } catch (const YAML::Exception&) {
      Fail(name_ + "." + key, "= " + YAML::Dump(node_[key]) + ": expected true or false");
    }
  }

  bool Has(const std::string& key) const { return node_ && node_[key]; }

  void CheckNoOtherKeys() const {
    if (!node_) return;
    for (const auto& item : node_) {
      const std::string key = item.first.as<std::string>();
      if (!seen_.count(key)) Fail(name_ + "." + key, "is not a known key");
    }
  }

  [[noreturn]] void Fail(const std::string& path, const std::string& why) const {
    throw std::invalid_argument(file_ + ": " + path + " " + why);
  }

 private:
  YAML::Node node_;
  std::string name_;
  std::string file_;
  std::set<std::string> seen_;
};

}  // namespace

Px4LinkConfig LoadPx4LinkConfig(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(path + ": cannot read: " + e.what());
  }
  if (!root.IsMap()) throw std::invalid_argument(path + ": expected a map of sections");
  for (const auto& item : root) {
    const std::string key = item.first.as<std::string>();
    if (key != "thrust_model" && key != "offboard" && key != "vehicle") {
      throw std::invalid_argument(path + ": " + key +
                                  " is not a known section (thrust_model, offboard, vehicle)");
    }
  }
  Px4LinkConfig c;
  Section thrust(root, "thrust_model", path);
  c.thrust.curve_factor = thrust.Number("curve_factor", c.thrust.curve_factor, 0.0, 1.0);
  if (thrust.Has("hover_thrust")) {
    if (thrust.Has("max_thrust_N")) {
      thrust.Fail("thrust_model", "gives both max_thrust_N and hover_thrust: give one");
    }
    const double hover = thrust.Number("hover_thrust", 0.5, 0.05, 0.95);
    const double mass = thrust.Number("mass_kg", 2.0, 0.05, 100.0);
    c.thrust = mavlink::px4::ThrustModel::FromHoverThrust(hover, mass, c.thrust.curve_factor);
  } else {
    c.thrust.max_thrust_N = thrust.Number("max_thrust_N", c.thrust.max_thrust_N, 0.1, 1e4);
    thrust.Number("mass_kg", 0.0, 0.0, 100.0);  // meaningful only with hover_thrust
  }
  thrust.CheckNoOtherKeys();

  Section off(root, "offboard", path);
  OffboardTiming& o = c.offboard;
  o.telemetry_timeout_s = off.Number("telemetry_timeout_s", o.telemetry_timeout_s, 0.05, 60.0);
  o.heartbeat_timeout_s = off.Number("heartbeat_timeout_s", o.heartbeat_timeout_s, 0.1, 60.0);
  o.connect_timeout_s = off.Number("connect_timeout_s", o.connect_timeout_s, 0.1, 3600.0);
  o.stream_before_mode_s = off.Number("stream_before_mode_s", o.stream_before_mode_s, 1.0, 60.0);
  o.command_timeout_s = off.Number("command_timeout_s", o.command_timeout_s, 0.05, 60.0);
  o.command_attempts =
      static_cast<int>(off.Number("command_attempts", o.command_attempts, 1, 100));
  o.camera_timeout_s = off.Number("camera_timeout_s", o.camera_timeout_s, 0.01, 60.0);
  o.video_latency_s = off.Number("video_latency_s", o.video_latency_s, 0.0, 2.0);
  o.fuse_vehicle_velocity = off.Bool("fuse_vehicle_velocity", o.fuse_vehicle_velocity);
  o.vehicle_velocity_sigma_mps =
      off.Number("vehicle_velocity_sigma_mps", o.vehicle_velocity_sigma_mps, 1e-4, 10.0);
  off.CheckNoOtherKeys();

  Section veh(root, "vehicle", path);
  VehicleParams& v = c.vehicle;
  v.offboard_loss_timeout_s =
      veh.Number("offboard_loss_timeout_s", v.offboard_loss_timeout_s, 0.05, 60.0);
  v.hold_before_land_s = veh.Number("hold_before_land_s", v.hold_before_land_s, 0.0, 600.0);
  v.land_speed_mps = veh.Number("land_speed_mps", v.land_speed_mps, 0.05, 5.0);
  v.attitude_rate_hz = veh.Number("attitude_rate_hz", v.attitude_rate_hz, 1.0, 1000.0);
  v.imu_rate_hz = veh.Number("imu_rate_hz", v.imu_rate_hz, 1.0, 1000.0);
  v.position_rate_hz = veh.Number("position_rate_hz", v.position_rate_hz, 1.0, 1000.0);
  v.heading_rad = veh.Number("heading_deg", 0.0, -360.0, 360.0) * std::numbers::pi / 180.0;
  veh.CheckNoOtherKeys();
  return c;
}

}  // namespace cbfnav::app
