#include "cbfnav/sim/sim_config.h"

#include <numbers>
#include <stdexcept>

#include "cbfnav/config/yaml_fields.h"

namespace cbfnav::sim {
namespace {

void ReadPlant(config::YamlFields f, QuadrotorParams* p) {
  f.Number("mass_kg", &p->mass_kg);
  f.Vector("inertia_kgm2", p->inertia_kgm2);
  f.Number("arm_m", &p->arm_m);
  f.Number("rate_hz", &p->rate_hz);
  f.Bool("flush_denormals", &p->flush_denormals);
  config::YamlFields rotor = f.Map("rotor");
  rotor.Number("thrust_coefficient_N_per_radps2", &p->rotor.thrust_coefficient_N_per_radps2);
  rotor.Number("torque_coefficient_Nm_per_radps2", &p->rotor.torque_coefficient_Nm_per_radps2);
  rotor.Number("min_speed_radps", &p->rotor.min_speed_radps);
  rotor.Number("max_speed_radps", &p->rotor.max_speed_radps);
  rotor.Number("time_constant_up_s", &p->rotor.time_constant_up_s);
  rotor.Number("time_constant_down_s", &p->rotor.time_constant_down_s);
  rotor.RejectUnknownKeys();
  config::YamlFields drag = f.Map("drag");
  drag.Vector("linear_Ns_per_m", p->drag.linear_Ns_per_m);
  drag.Vector("quadratic_Ns2_per_m2", p->drag.quadratic_Ns2_per_m2);
  drag.Vector("rotational_Nms_per_rad", p->drag.rotational_Nms_per_rad);
  drag.RejectUnknownKeys();
  config::YamlFields gear = f.Map("gear");
  gear.VectorList("feet_D_m", p->gear.feet_D.data(), static_cast<int>(p->gear.feet_D.size()));
  gear.Number("stiffness_N_per_m", &p->gear.stiffness_N_per_m);
  gear.Number("damping_Ns_per_m", &p->gear.damping_Ns_per_m);
  gear.Number("tangential_stiffness_N_per_m", &p->gear.tangential_stiffness_N_per_m);
  gear.Number("tangential_damping_Ns_per_m", &p->gear.tangential_damping_Ns_per_m);
  gear.Number("friction_coefficient", &p->gear.friction_coefficient);
  gear.RejectUnknownKeys();
  f.RejectUnknownKeys();
  f.Check(p->Validate());
}

void ReadPlatform(config::YamlFields f, PlatformParams* p) {
  f.Vector("center_xy_m", p->center_xy_m);
  f.Vector("size_xy_m", p->size_xy_m);
  f.RejectUnknownKeys();
}

void ReadWorld(config::YamlFields f, WorldParams* p) {
  f.Number("ground_depth_m", &p->ground_depth_m);
  ReadPlatform(f.Map("base_platform"), &p->base_platform);
  config::YamlFields target = f.Map("target");
  target.Vector("p_W_T_m", p->p_W_T_m);
  target.Degrees("yaw_deg", &p->target_yaw_rad, -360.0, 360.0);
  target.RejectUnknownKeys();
  ReadPlatform(f.Map("target_platform"), &p->target_platform);
  f.RejectUnknownKeys();
  f.Check(p->Validate());
}

void ReadLandingGust(config::YamlFields f, LandingGustParams* p) {
  f.Number("peak_speed_mps", &p->peak_speed_mps);
  f.Number("duration_s", &p->duration_s);
  f.Number("delay_s", &p->delay_s);
  f.Degrees("direction_deg", &p->direction_rad, -360.0, 360.0);
  f.RejectUnknownKeys();
  f.Check(p->Validate());
}

void ReadWind(config::YamlFields f, WindParams* p) {
  f.Number("mean_speed_mps", &p->mean_speed_mps);
  f.Degrees("direction_deg", &p->direction_rad, -360.0, 360.0);
  f.Bool("turbulence", &p->turbulence);
  f.Number("w20_mps", &p->w20_mps);
  f.Number("altitude_m", &p->altitude_m);
  f.Number("min_airspeed_mps", &p->min_airspeed_mps);
  f.Number("sample_rate_hz", &p->sample_rate_hz);
  f.Seed("seed", &p->seed);
  ReadLandingGust(f.Map("landing_gust"), &p->landing_gust);
  f.RejectUnknownKeys();
  f.Check(p->Validate());
}

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

void ReadAxes(config::YamlFields f, const char* unit, InertialAxesErrors* e, bool degrees) {
  // The gyroscope's keys are in degrees (per second): its data sheet's units.
  const double scale = degrees ? kRadPerDeg : 1.0;
  const auto number = [&](const std::string& key, double* value) {
    double shown = *value / scale;
    f.Number(key.c_str(), &shown);
    *value = shown * scale;
  };
  number(std::string("noise_density_") + unit + "_per_sqrt_hz", &e->noise_density);
  number(std::string("turn_on_bias_sigma_") + unit, &e->turn_on_bias_sigma);
  number(std::string("bias_random_walk_") + unit + "_per_sqrt_s", &e->bias_random_walk);
  f.Number("scale_error_sigma", &e->scale_error_sigma);
  f.Degrees("misalignment_sigma_deg", &e->misalignment_sigma_rad, 0.0, 10.0);
  f.RejectUnknownKeys();
}

void ReadImu(config::YamlFields f, ImuParams* p) {
  std::string model(ToString(p->model));
  f.OneOf("model", &model, {"mems", "ideal_velocity"});
  p->model = model == "mems" ? ImuModel::kMems : ImuModel::kIdealVelocity;
  f.Number("rate_hz", &p->rate_hz);
  ReadAxes(f.Map("accel"), "mps2", &p->accel, false);
  ReadAxes(f.Map("gyro"), "dps", &p->gyro, true);
  config::YamlFields a = f.Map("attitude");
  a.Number("tilt_time_constant_s", &p->attitude.tilt_time_constant_s);
  a.Number("gyro_bias_time_constant_s", &p->attitude.gyro_bias_time_constant_s);
  a.Number("heading_time_constant_s", &p->attitude.heading_time_constant_s);
  a.Degrees("magnetometer_noise_deg", &p->attitude.magnetometer_noise_rad, 0.0, 60.0);
  a.Degrees("heading_offset_deg", &p->attitude.heading_offset_rad, -360.0, 360.0);
  a.Degrees("heading_random_walk_deg_per_sqrt_s", &p->attitude.heading_random_walk, 0.0, 5.0);
  a.RejectUnknownKeys();
  config::YamlFields baro = f.Map("barometer");
  baro.Bool("enabled", &p->barometer.enabled);
  baro.Number("rate_hz", &p->barometer.rate_hz);
  baro.Number("noise_m", &p->barometer.noise_m);
  baro.Number("bias_random_walk_m_per_sqrt_s", &p->barometer.bias_random_walk);
  baro.RejectUnknownKeys();
  f.Vector("velocity_noise_mps", p->velocity_noise_mps);
  f.Vector("velocity_bias_mps", p->velocity_bias_mps);
  f.Seed("seed", &p->seed);
  f.RejectUnknownKeys();
  f.Check(p->Validate());
}

void ReadPoseSensor(config::YamlFields f, IdealPoseSensorParams* p) {
  f.Number("rate_hz", &p->rate_hz);
  f.Number("latency_s", &p->latency_s);
  f.Number("position_noise_m", &p->position_noise_m);
  f.Degrees("rotation_noise_deg", &p->rotation_noise_rad, 0.0, 90.0);
  f.Degrees("visibility_half_angle_deg", &p->visibility_half_angle_rad, 0.0, 180.0);
  f.Degrees("visibility_half_width_deg", &p->visibility_half_width_rad, -1.0, 89.9);
  f.Number("max_range_m", &p->max_range_m);
  f.Seed("seed", &p->seed);
  f.RejectUnknownKeys();
  f.Check(p->Validate());
}

}  // namespace

SimConfig ParseSimConfig(const std::string& yaml_text, const std::string& source_name,
                         bool ignore_other_sections) {
  const YAML::Node root = config::ParseYaml(yaml_text, source_name);
  SimConfig config;
  config::YamlFields top(root, "", source_name);
  ReadPlant(top.Map("plant"), &config.plant);
  ReadWorld(top.Map("world"), &config.world);
  ReadWind(top.Map("wind"), &config.wind);
  ReadImu(top.Map("imu"), &config.imu);
  ReadPoseSensor(top.Map("pose_sensor"), &config.pose_sensor);
  if (!ignore_other_sections) top.RejectUnknownKeys();
  return config;
}

SimConfig LoadSimConfig(const std::string& path, bool ignore_other_sections) {
  return ParseSimConfig(config::ReadTextFile(path, "the sim config file"), path,
                        ignore_other_sections);
}

}  // namespace cbfnav::sim
