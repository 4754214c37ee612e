#include "cbfnav/sim/mission/mission_config.h"

#include <filesystem>
#include <numbers>
#include <stdexcept>

#include "cbfnav/estimation/camera_model.h"
#include "cbfnav/estimation/marker_layout.h"
#include "../faults/fault_config.h"
#include "cbfnav/config/yaml_fields.h"

namespace cbfnav::sim {
namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

std::string Resolve(const std::string& base_dir, const std::string& path) {
  const std::filesystem::path p(path);
  return p.is_absolute() ? path : (std::filesystem::path(base_dir) / p).lexically_normal().string();
}

void ReadMission(config::YamlFields f, core::MissionParams* p) {
  f.String("ascending_barrier", &p->ascending_barrier);
  f.Parameters("ascending_barrier_params", &p->ascending_barrier_params);
  f.String("descending_barrier", &p->descending_barrier);
  f.Parameters("descending_barrier_params", &p->descending_barrier_params);
  f.Number("takeoff_altitude_m", &p->takeoff_altitude_m);
  f.Number("max_altitude_m", &p->max_altitude_m);
  f.Number("blind_takeoff_ceiling_m", &p->blind_takeoff_ceiling_m);
  f.Number("ceiling_gain_per_s", &p->ceiling_gain_per_s);
  f.Vector("u_D_apriori_mps", p->u_D_apriori);
  std::string ascending_heading = "base";
  f.OneOf("ascending_heading", &ascending_heading, {"base", "wide_image_axis"});
  p->ascending_heading = ascending_heading == "wide_image_axis"
                             ? core::AscendingHeading::kWideImageAxis
                             : core::AscendingHeading::kBase;
  f.Vector("p_D_C_m", p->vcbf.p_D_C);
  f.Degrees("theta_f_deg", &p->vcbf.theta_f_rad, 1.0, 179.0);
  f.Number("alpha_v_per_s", &p->alpha_v);
  f.Integer("switch_min_frames", &p->switch_min_frames);
  f.Degrees("switch_max_off_axis_deg", &p->switch_max_off_axis_rad, 0.0, 89.9);
  std::string switch_axis = "body";
  f.OneOf("switch_off_axis_from", &switch_axis, {"body", "vertical", "hover"});
  p->switch_off_axis_from = switch_axis == "vertical" ? core::SwitchAxis::kVertical
                            : switch_axis == "hover"  ? core::SwitchAxis::kHover
                                                      : core::SwitchAxis::kBody;
  f.Degrees("switch_image_margin_deg", &p->switch_image_margin_rad, -1.0, 28.0);
  f.Number("switch_max_tracking_error_mps", &p->switch_max_tracking_error_mps);
  f.Number("switch_max_tracking_wait_s", &p->switch_max_tracking_wait_s);
  f.Number("switch_held_within_s", &p->switch_held_within_s);
  f.Number("ascent_stall_distance_m", &p->ascent_stall_distance_m);
  f.Number("ascent_stall_time_s", &p->ascent_stall_time_s);
  f.Number("focus_altitude_m", &p->focus_altitude_m);
  f.Number("landing_altitude_m", &p->landing_altitude_m);
  f.Number("focus_radius_m", &p->focus_radius_m);
  f.Degrees("heading_tolerance_deg", &p->heading_tolerance_rad, 0.01, 180.0);
  f.Number("alpha_d_per_s", &p->alpha_d);
  f.Bool("descending_fov_rows", &p->descending_fov_rows);
  f.Vector("K_nominal_per_s", p->K_nominal);
  f.Number("landing_region_tolerance_m", &p->landing_region_tolerance_m);
  f.Number("min_funnel_radius_m", &p->min_funnel_radius_m);
  f.Number("funnel_ring_ratio", &p->funnel_ring_ratio);
  f.Number("funnel_abort_ratio", &p->funnel_abort_ratio);
  f.Number("funnel_abort_delay_s", &p->funnel_abort_delay_s);
  f.Number("touchdown_speed_mps", &p->touchdown_speed_mps);
  f.Number("touchdown_position_gain_per_s", &p->touchdown_position_gain_per_s);
  f.Number("touchdown_alignment_m", &p->touchdown_alignment_m);
  f.Number("touchdown_align_timeout_s", &p->touchdown_align_timeout_s);
  f.Number("thrust_ramp_s", &p->thrust_ramp_s);
  f.Number("land_detect_speed_mps", &p->land_detect_speed_mps);
  f.Number("land_detect_time_s", &p->land_detect_time_s);
  f.Vector("v_max_mps", p->v_max_mps);
  f.Number("pose_timeout_s", &p->pose_timeout_s);
  f.Number("max_position_sigma_m", &p->max_position_sigma_m);
  f.Number("pose_trust_s", &p->pose_trust_s);
  f.Number("climb_after_s", &p->climb_after_s);
  f.Number("failsafe_after_s", &p->failsafe_after_s);
  f.Number("failsafe_descent_speed_mps", &p->failsafe_descent_speed_mps);
  f.Number("failsafe_slow_height_m", &p->failsafe_slow_height_m);
  f.Number("landing_loss_abort_s", &p->landing_loss_abort_s);
  config::YamlFields robust = f.Map("robust_margin");
  robust.Bool("enabled", &p->robust_margin.enabled);
  robust.Number("window_s", &p->robust_margin.window_s);
  robust.Degrees("tilt_floor_deg", &p->robust_margin.tilt_floor_rad, 0.0, 28.0);
  robust.Number("tracking_error_floor_mps", &p->robust_margin.tracking_error_floor_mps);
  robust.Bool("descending", &p->robust_margin.descending);
  robust.RejectUnknownKeys();
  config::YamlFields tilt = f.Map("tilt_prediction");
  tilt.Bool("enabled", &p->tilt_prediction.enabled);
  tilt.Degrees("margin_deg", &p->tilt_prediction.margin_rad, 0.0, 28.0);
  tilt.RejectUnknownKeys();
  f.RejectUnknownKeys();
  f.Check(p->Validate());
}

void ReadController(config::YamlFields f, core::FlightControllerParams* p) {
  std::string preset = "tuned";
  f.OneOf("preset", &preset, {"paper", "tuned"});
  *p = preset == "paper" ? core::FlightControllerParams::Paper()
                         : core::FlightControllerParams::Tuned();
  config::YamlFields velocity = f.Map("velocity");
  velocity.Vector("K_v_Ns_per_m", p->velocity.K_v_Ns_per_m);
  velocity.Number("eta_kappa_per_s", &p->velocity.eta_kappa_per_s);
  velocity.Number("eta_m_per_s", &p->velocity.eta_m_per_s);
  velocity.Number("kappa0_N", &p->velocity.kappa0_N);
  velocity.Number("m0_kg", &p->velocity.m0_kg);
  velocity.Number("gamma_d", &p->velocity.gamma_d);
  velocity.Number("gain_reference_mass_kg", &p->velocity.gain_reference_mass_kg);
  velocity.Number("gain_scale_min", &p->velocity.gain_scale_min);
  velocity.Number("gain_scale_max", &p->velocity.gain_scale_max);
  velocity.RejectUnknownKeys();
  velocity.Check(p->velocity.Validate());
  config::YamlFields attitude = f.Map("attitude");
  // The tuned gains follow the inertia and bandwidth the file gives (AttitudeParams::Tuned).
  core::AttitudeTuning tuning;
  attitude.Vector("inertia_kgm2", tuning.inertia_kgm2);
  attitude.Vector("bandwidth_radps", tuning.bandwidth_radps);
  attitude.Number("damping_ratio", &tuning.damping_ratio);
  if (preset == "tuned") {
    attitude.Check(tuning.Validate());
    p->attitude = core::AttitudeParams::Tuned(tuning);
  } else if (attitude.Has("inertia_kgm2") || attitude.Has("bandwidth_radps") ||
             attitude.Has("damping_ratio")) {
    attitude.Problem("", "inertia_kgm2, bandwidth_radps and damping_ratio tune preset tuned, "
                         "not preset paper");
  }
  attitude.Vector("K_p_Nm_per_rad", p->attitude.K_p_Nm_per_rad);
  attitude.Vector("K_d_Nms_per_rad", p->attitude.K_d_Nms_per_rad);
  attitude.Vector("K_i_Nm_per_rad_s", p->attitude.K_i_Nm_per_rad_s);
  attitude.RejectUnknownKeys();
  attitude.Check(p->attitude.Validate());
  f.RejectUnknownKeys();
}

void ReadAutopilot(config::YamlFields f, core::AutopilotParams* p) {
  f.Number("position_rate_hz", &p->position_rate_hz);
  double yaw_rate_deg_s = p->max_yaw_rate_radps / kRadPerDeg;
  f.Number("max_yaw_rate_deg_s", &yaw_rate_deg_s);
  p->max_yaw_rate_radps = yaw_rate_deg_s * kRadPerDeg;
  f.Number("ground_alignment_s", &p->ground_alignment_s);
  config::YamlFields start = f.Map("start_on_base");
  start.Bool("enabled", &p->start_on_base.enabled);
  start.Number("position_sigma_m", &p->start_on_base.position_sigma_m);
  start.Degrees("heading_sigma_deg", &p->start_on_base.heading_sigma_rad, 0.0, 60.0);
  start.RejectUnknownKeys();
  f.RejectUnknownKeys();
  f.Check(p->Validate());
}

void ReadNavigation(config::YamlFields f, core::RelativeNavigatorParams* p) {
  f.Number("innovation_gate_nis", &p->innovation_gate_nis);
  f.Degrees("attitude_sigma_deg", &p->attitude_sigma_rad, 0.0, 30.0);
  f.Number("min_position_sigma_m", &p->min_position_sigma_m);
  f.Degrees("min_heading_sigma_deg", &p->min_heading_sigma_rad, 0.0, 60.0);
  config::YamlFields filter = f.Map("filter");
  core::InertialFilterParams& k = p->filter;
  filter.Number("accel_noise_density_mps2_per_sqrt_hz", &k.accel_noise_density);
  filter.Number("accel_bias_random_walk_mps2_per_sqrt_s", &k.accel_bias_random_walk);
  filter.Number("accel_bias_turn_walk_mps2_per_sqrt_rad", &k.accel_bias_turn_walk);
  filter.Number("turn_spread_time_s", &k.turn_spread_time_s);
  filter.Number("covariance_period_s", &k.covariance_period_s);
  double heading_rw_deg = k.heading_random_walk / kRadPerDeg;
  filter.Number("heading_random_walk_deg_per_sqrt_s", &heading_rw_deg);
  k.heading_random_walk = heading_rw_deg * kRadPerDeg;
  filter.Number("baro_bias_random_walk_m_per_sqrt_s", &k.baro_bias_random_walk);
  filter.Number("initial_velocity_sigma_mps", &k.initial_velocity_sigma_mps);
  filter.Number("initial_accel_bias_sigma_mps2", &k.initial_accel_bias_sigma);
  filter.RejectUnknownKeys();
  f.RejectUnknownKeys();
  f.Check(p->Validate());
}

void ReadFilter(config::YamlFields f, MissionScenario* s) {
  f.String("name", &s->filter);
  f.String("backend", &s->filter_options.backend);
  f.String("fallback_backend", &s->filter_options.fallback_backend);
  f.StringMap("backend_options", &s->filter_options.backend_options);
  f.RejectUnknownKeys();
}

void ReadCamera(config::YamlFields f, const std::string& base_dir, CameraSensingParams* p) {
  std::string intrinsics, base_layout, target_layout;
  f.String("intrinsics", &intrinsics);
  f.String("base_layout", &base_layout);
  f.String("target_layout", &target_layout);
  // The files report their own errors with their own names; this adds which key named them.
  const auto load = [&](const char* key, const std::string& path, auto loader, auto* out) {
    if (path.empty()) return;
    try {
      *out = loader(Resolve(base_dir, path));
    } catch (const std::exception& e) {
      throw std::invalid_argument(std::string("camera.") + key + ": " + e.what());
    }
  };
  const auto camera = [](const std::string& file) { return estimation::LoadCameraYaml(file); };
  const auto layout = [](const std::string& file) { return estimation::LoadLayoutYaml(file); };
  load("intrinsics", intrinsics, camera, &p->camera);
  load("base_layout", base_layout, layout, &p->base_layout);
  load("target_layout", target_layout, layout, &p->target_layout);
  f.Number("rate_hz", &p->rate_hz);
  f.Number("latency_s", &p->latency_s);
  f.Number("exposure_s", &p->exposure_s);
  f.Number("noise_sigma_dn", &p->render.noise_sigma_dn);
  f.Bool("parallel_render", &p->render.parallel);
  f.Bool("render_searched_only", &p->render_searched_only);
  f.RejectUnknownKeys();
}

}  // namespace

MissionScenario ParseMissionScenario(const std::string& yaml_text, const std::string& source,
                                     const std::string& base_dir) {
  MissionScenario s;
  s.sim = ParseSimConfig(yaml_text, source, /*ignore_other_sections=*/true);
  const YAML::Node root = config::ParseYaml(yaml_text, source);
  config::YamlFields top(root, "", source);
  for (const char* section : {"plant", "world", "wind", "imu", "pose_sensor"}) top.Map(section);
  top.String("name", &s.name);
  ReadMission(top.Map("mission"), &s.autopilot.mission);
  ReadController(top.Map("controller"), &s.autopilot.flight);
  s.autopilot.start_on_base.enabled = true;  // a mission file's drone starts on its base
  ReadAutopilot(top.Map("autopilot"), &s.autopilot);
  ReadNavigation(top.Map("navigation"), &s.autopilot.navigation);
  ReadFilter(top.Map("filter"), &s);
  ReadFaults(top.Map("faults"), &s.faults);
  const YAML::Node& const_root = root;  // the const operator[] looks up without inserting
  // With faults injected, a failed backend falls back to `analytic` unless the file says
  // otherwise (fallback_backend: "" keeps hold-only; docs/faults.md).
  const YAML::Node filter = const_root["filter"];
  const bool fallback_given = filter.IsDefined() && filter.IsMap() &&
                              filter["fallback_backend"].IsDefined();
  if (s.faults.Any() && !fallback_given) s.filter_options.fallback_backend = "analytic";
  std::string sensing = "camera";
  top.OneOf("sensing", &sensing, {"camera", "ideal"});
  s.sensing = sensing == "camera" ? Sensing::kCamera : Sensing::kIdeal;
  ReadCamera(top.Map("camera"), base_dir, &s.camera);
  config::YamlFields start = top.Map("start");
  start.Vector("xy_W_m", s.start_xy_W_m);
  start.Degrees("yaw_deg", &s.start_yaw_rad, -360.0, 360.0);
  start.RejectUnknownKeys();
  // The drone's place on the base as its operator put it there; a campaign's drawn offset
  // from it (start_offset_m) is not known to the navigator.
  s.autopilot.start_on_base.p_W_D_m = {s.start_xy_W_m.x(), s.start_xy_W_m.y(),
                                       -QuadrotorPlant::FootDepth_m(s.sim.plant)};
  s.autopilot.start_on_base.yaw_rad = s.start_yaw_rad;
  config::YamlFields run = top.Map("run");
  run.Number("max_time_s", &s.max_time_s);
  run.Number("settle_after_landing_s", &s.settle_after_landing_s);
  run.Seed("seed", &s.seed);
  run.RejectUnknownKeys();
  top.RejectUnknownKeys();
  top.Check(s.Validate());
  return s;
}

MissionScenario LoadMissionScenario(const std::string& path) {
  return ParseMissionScenario(config::ReadTextFile(path, "the mission config file"), path,
                              std::filesystem::path(path).parent_path().string());
}

}  // namespace cbfnav::sim
