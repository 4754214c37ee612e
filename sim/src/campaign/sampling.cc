#include "cbfnav/sim/campaign/sampling.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "cbfnav/sim/sensors/sensor_noise.h"

namespace cbfnav::sim {
namespace {

// Seeds for the sampler, apart from the scenario's own DeriveSeed indices.
constexpr std::uint64_t kSamplerStream = 0x6d6f6e7465636172ULL;  // "montecar"

double Draw(std::mt19937_64& rng, const Range& r) {
  return std::uniform_real_distribution<double>(0.0, 1.0)(rng) * (r.max - r.min) + r.min;
}

// Uniform over a disc of radius r (area-uniform: sqrt on the radius).
Eigen::Vector2d DrawDisc(std::mt19937_64& rng, double radius) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double rho = radius * std::sqrt(unit(rng));
  const double phi = 2.0 * std::numbers::pi * unit(rng);
  return {rho * std::cos(phi), rho * std::sin(phi)};
}

// Uniform on the unit circle.
Eigen::Vector2d DrawUnitCircle(std::mt19937_64& rng) {
  const double phi = 2.0 * std::numbers::pi * std::uniform_real_distribution<double>(0.0, 1.0)(rng);
  return {std::cos(phi), std::sin(phi)};
}

// Uniform over the unit sphere (z uniform in [-1, 1], azimuth uniform).
Eigen::Vector3d DrawDirection(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double z = 2.0 * unit(rng) - 1.0;
  const double phi = 2.0 * std::numbers::pi * unit(rng);
  const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
  return {rho * std::cos(phi), rho * std::sin(phi), z};
}

// An unset range draws anyway, so that setting it never reshuffles the draws after it.
double DrawOr(std::mt19937_64& rng, const std::optional<Range>& r, double unset) {
  const double v = Draw(rng, r.value_or(Range{}));
  return r ? v : unset;
}

// The camera the renderer sees: the believed one with the sampled calibration errors.
estimation::CameraModel TrueCamera(const estimation::CameraModel& believed,
                                   const SampledInputs& in) {
  estimation::CameraIntrinsics k = believed.intrinsics();
  k.fx_px *= 1.0 + in.focal_length_error;
  k.fy_px *= 1.0 + in.focal_length_error;
  k.cx_px += in.principal_point_offset_px.x();
  k.cy_px += in.principal_point_offset_px.y();
  estimation::CameraMount mount = believed.mount();
  mount.p_D_C += in.camera_position_error_D_m;
  mount.R_D_Copt = RotationFromVector(in.camera_rotation_error_D_rad).toRotationMatrix() *
                   mount.R_D_Copt;
  return {k, mount};
}

// u_D's horizontal part turned to `direction_rad` and, when the velocity box (+-v_max per axis)
// would clip it, shortened to fit inside: a clipped diagonal would bend the flown direction
// toward the box's corner (at most 45 degrees). The vertical part is kept. Ascending holds the
// heading on W's x axis, so a direction in D is the same direction in W.
Eigen::Vector3d AprioriToward(const core::MissionParams& mission, double direction_rad) {
  const Eigen::Vector2d unit(std::cos(direction_rad), std::sin(direction_rad));
  double speed = mission.u_D_apriori.head<2>().norm();
  for (int axis = 0; axis < 2; ++axis) {
    if (std::abs(unit[axis]) > 0.0) {
      speed = std::min(speed, mission.v_max_mps[axis] / std::abs(unit[axis]));
    }
  }
  return {speed * unit.x(), speed * unit.y(), mission.u_D_apriori.z()};
}

// The far-target family (spec.target_distance_m set): the target at the sampled distance and
// bearing from the base's origin (the mission's height kept) and u_D toward it, off by the
// sampled error; otherwise the mission's target moved by the sampled offset. Records what flew.
void PlaceTarget(const CampaignSpec& spec, double distance_m, double bearing_rad,
                 double apriori_error_rad, SampledInputs* in, MissionScenario* s) {
  Eigen::Vector3d& p_W_T = s->sim.world.p_W_T_m;
  if (spec.target_distance_m) {
    const Eigen::Vector2d p_xy = distance_m * Eigen::Vector2d(std::cos(bearing_rad),
                                                              std::sin(bearing_rad));
    in->target_offset_W_m = p_xy - p_W_T.head<2>();
    p_W_T.head<2>() = p_xy;
    s->autopilot.mission.u_D_apriori =
        AprioriToward(s->autopilot.mission, bearing_rad + apriori_error_rad);
  } else {
    p_W_T.head<2>() += in->target_offset_W_m;
  }
  in->target_distance_m = p_W_T.head<2>().norm();
  in->target_bearing_rad = std::atan2(p_W_T.y(), p_W_T.x());
  const Eigen::Vector3d& u_D = s->autopilot.mission.u_D_apriori;
  in->apriori_direction_rad = std::atan2(u_D.y(), u_D.x());
}

}  // namespace

MissionScenario SampleScenario(const MissionScenario& base, const CampaignSpec& spec,
                               int run_index, SampledInputs* inputs_out) {
  std::mt19937_64 rng(DeriveSeed(spec.seed ^ kSamplerStream, static_cast<std::uint64_t>(run_index)));
  SampledInputs in;
  in.seed = rng();
  in.wind_speed_mps = Draw(rng, spec.wind_speed_mps);
  in.wind_direction_rad = Draw(rng, spec.wind_direction_rad);
  in.mass_scale = Draw(rng, spec.mass_scale);
  in.inertia_scale = Draw(rng, spec.inertia_scale);
  in.drag_scale = Draw(rng, spec.drag_scale);
  in.noise_sigma_dn = Draw(rng, spec.noise_sigma_dn);
  in.latency_s = Draw(rng, spec.latency_s);
  in.target_offset_W_m = DrawDisc(rng, spec.target_offset_m);
  in.target_yaw_offset_rad = Draw(rng, {-spec.target_yaw_offset_rad, spec.target_yaw_offset_rad});
  in.start_xy_W_m = base.start_xy_W_m + DrawDisc(rng, spec.start_offset_m);
  in.exposure_s = DrawOr(rng, spec.exposure_s, base.camera.exposure_s);
  in.optics_blur_px = DrawOr(rng, spec.optics_blur_px, base.camera.render.optics_blur_px);
  in.focal_length_error = Draw(rng, spec.focal_length_error);
  in.principal_point_offset_px =
      DrawUnitCircle(rng) * Draw(rng, spec.principal_point_offset_px);
  in.camera_position_error_D_m = DrawDirection(rng) * Draw(rng, spec.camera_position_error_m);
  in.camera_rotation_error_D_rad = DrawDirection(rng) * Draw(rng, spec.camera_rotation_error_rad);
  in.frame_drop_probability =
      DrawOr(rng, spec.frame_drop_probability, base.faults.frame_drop_probability);
  // The far-target family's draws come last, made whether set or not (see DrawOr).
  const double distance_m = Draw(rng, spec.target_distance_m.value_or(Range{}));
  const double bearing_rad = Draw(rng, spec.target_bearing_rad.value_or(Range{}));
  const double apriori_error_rad =
      Draw(rng, {-spec.apriori_direction_error_rad, spec.apriori_direction_error_rad});
  // The funnel family's gust, last: campaigns without it draw what they drew before. Without a
  // gust nothing is drawn.
  const LandingGustParams& mission_gust = base.sim.wind.landing_gust;
  if (spec.landing_gust_peak_mps) {
    in.gust_peak_mps = Draw(rng, *spec.landing_gust_peak_mps);
    in.gust_duration_s = Draw(rng, spec.landing_gust_duration_s);
    in.gust_delay_s = Draw(rng, spec.landing_gust_delay_s);
    in.gust_direction_rad = Draw(rng, {-std::numbers::pi, std::numbers::pi});
  } else {
    in.gust_peak_mps = mission_gust.peak_speed_mps;
    in.gust_duration_s = mission_gust.duration_s;
    in.gust_delay_s = mission_gust.delay_s;
    in.gust_direction_rad = mission_gust.direction_rad;
  }

  MissionScenario s = base;
  s.name = base.name + "_run" + std::to_string(run_index);
  s.seed = in.seed;
  s.max_time_s = spec.max_time_s;
  s.sim.wind.mean_speed_mps = in.wind_speed_mps;
  s.sim.wind.direction_rad = in.wind_direction_rad;
  s.sim.wind.turbulence = spec.turbulence;
  s.sim.wind.landing_gust = {in.gust_peak_mps, in.gust_duration_s, in.gust_delay_s,
                             in.gust_direction_rad};
  // Only the truth changes: the controller keeps its a-priori mass and adapts (the paper's point).
  s.sim.plant.mass_kg *= in.mass_scale;
  s.sim.plant.inertia_kgm2 *= in.inertia_scale;
  s.sim.plant.drag.linear_Ns_per_m *= in.drag_scale;
  s.sim.plant.drag.quadratic_Ns2_per_m2 *= in.drag_scale;
  s.sim.plant.drag.rotational_Nms_per_rad *= in.drag_scale;
  s.camera.render.noise_sigma_dn = in.noise_sigma_dn;
  s.camera.exposure_s = in.exposure_s;
  s.camera.render.optics_blur_px = in.optics_blur_px;
  // The truth moves; the estimator's camera and the controller's p_D^C (mission.vcbf) stay.
  s.camera.true_camera = TrueCamera(base.camera.true_camera.value_or(base.camera.camera), in);
  s.faults.frame_drop_probability = in.frame_drop_probability;
  if (s.sensing == Sensing::kCamera) {
    s.camera.latency_s = in.latency_s;
  } else {
    s.sim.pose_sensor.latency_s = in.latency_s;
  }
  PlaceTarget(spec, distance_m, bearing_rad, apriori_error_rad, &in, &s);
  s.sim.world.target_yaw_rad += in.target_yaw_offset_rad;
  s.start_xy_W_m = in.start_xy_W_m;
  if (inputs_out) *inputs_out = in;
  return s;
}

}  // namespace cbfnav::sim
