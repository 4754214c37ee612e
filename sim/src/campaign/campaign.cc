#include "cbfnav/sim/campaign/campaign.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <istream>
#include <limits>
#include <mutex>
#include <numbers>
#include <ostream>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "cbfnav/sim/mission/mission_config.h"
#include "cbfnav/sim/sensors/ideal_pose_sensor.h"
#include "cbfnav/sim/sensors/sensor_noise.h"
#include "../plant/yaml_fields.h"

namespace cbfnav::sim {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;
// Seeds for the sampler, apart from the scenario's own DeriveSeed indices.
constexpr std::uint64_t kSamplerStream = 0x6d6f6e7465636172ULL;  // "montecar"

std::string CheckRange(const char* name, const Range& r, double lo, double hi) {
  if (!(r.min <= r.max) || r.min < lo || r.max > hi) {
    std::ostringstream s;
    s << name << " = [" << r.min << ", " << r.max << "]: expected min <= max within [" << lo
      << ", " << hi << "]";
    return s.str();
  }
  return "";
}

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

void ReadRange(YamlFields& f, const char* key, Range* r) {
  Eigen::Vector2d v(r->min, r->max);
  f.Vector(key, v);
  *r = {v.x(), v.y()};
}

void ReadRangeDegrees(YamlFields& f, const char* key, Range* r) {
  Eigen::Vector2d v(r->min, r->max);
  f.VectorDegrees(key, v);
  *r = {v.x(), v.y()};
}

// An absent key leaves the range unset (the mission's value).
void ReadOptionalRange(YamlFields& f, const YAML::Node& section, const char* key,
                       std::optional<Range>* r) {
  // An absent section is an invalid node, whose IsMap() throws: test it first.
  if (!section || !section.IsMap() || !section[key]) return;
  Range range;
  ReadRange(f, key, &range);
  *r = range;
}

bool Same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

bool SameMap(const std::map<std::string, double>& a, const std::map<std::string, double>& b) {
  return a.size() == b.size() &&
         std::equal(a.begin(), a.end(), b.begin(), [](const auto& x, const auto& y) {
           return x.first == y.first && Same(x.second, y.second);
         });
}

// The CSV columns: name, writer and reader of one RunOutcome field.
struct Column {
  std::string name;
  std::function<double(const RunOutcome&)> get;
  std::function<void(RunOutcome&, double)> set;
  bool optional = false;  ///< older runs.csv files lack it: reading leaves the default
  std::string degrees_name;  ///< its name in older files, which wrote it in degrees
};

std::vector<Column> NumericColumns() {
  std::vector<Column> c;
  // `member` is a generic lambda giving the field of a const or a mutable RunOutcome.
  const auto field = [&c](std::string name, auto member) {
    Column column;
    column.name = std::move(name);
    column.get = [member](const RunOutcome& r) { return member(r); };
    column.set = [member](RunOutcome& r, double v) { member(r) = v; };
    c.push_back(std::move(column));
  };
  field("wind_speed_mps", [](auto& r) -> auto& { return r.inputs.wind_speed_mps; });
  // Angles in radians: a degree column reads back only within an ulp.
  field("wind_direction_rad", [](auto& r) -> auto& { return r.inputs.wind_direction_rad; });
  c.back().degrees_name = "wind_direction_deg";
  field("mass_scale", [](auto& r) -> auto& { return r.inputs.mass_scale; });
  field("inertia_scale", [](auto& r) -> auto& { return r.inputs.inertia_scale; });
  field("drag_scale", [](auto& r) -> auto& { return r.inputs.drag_scale; });
  field("noise_sigma_dn", [](auto& r) -> auto& { return r.inputs.noise_sigma_dn; });
  field("latency_s", [](auto& r) -> auto& { return r.inputs.latency_s; });
  const std::size_t first_camera_column = c.size();
  field("exposure_s", [](auto& r) -> auto& { return r.inputs.exposure_s; });
  field("optics_blur_px", [](auto& r) -> auto& { return r.inputs.optics_blur_px; });
  field("focal_length_error", [](auto& r) -> auto& { return r.inputs.focal_length_error; });
  field("principal_dx_px", [](auto& r) -> auto& { return r.inputs.principal_point_offset_px.x(); });
  field("principal_dy_px", [](auto& r) -> auto& { return r.inputs.principal_point_offset_px.y(); });
  for (int axis = 0; axis < 3; ++axis) {
    field(std::string("camera_d") + "xyz"[axis] + "_D_m",
          [axis](auto& r) -> auto& { return r.inputs.camera_position_error_D_m[axis]; });
  }
  for (int axis = 0; axis < 3; ++axis) {
    field(std::string("camera_rot") + "xyz"[axis] + "_D_rad",
          [axis](auto& r) -> auto& { return r.inputs.camera_rotation_error_D_rad[axis]; });
  }
  field("frame_drop_probability", [](auto& r) -> auto& { return r.inputs.frame_drop_probability; });
  for (std::size_t k = first_camera_column; k < c.size(); ++k) c[k].optional = true;
  field("target_dx_W_m", [](auto& r) -> auto& { return r.inputs.target_offset_W_m.x(); });
  field("target_dy_W_m", [](auto& r) -> auto& { return r.inputs.target_offset_W_m.y(); });
  field("target_dyaw_rad", [](auto& r) -> auto& { return r.inputs.target_yaw_offset_rad; });
  c.back().degrees_name = "target_dyaw_deg";
  field("start_x_W_m", [](auto& r) -> auto& { return r.inputs.start_xy_W_m.x(); });
  field("start_y_W_m", [](auto& r) -> auto& { return r.inputs.start_xy_W_m.y(); });
  field("landing_error_m", [](auto& r) -> auto& { return r.landing_error_m; });
  field("touchdown_speed_mps", [](auto& r) -> auto& { return r.touchdown_speed_mps; });
  field("mission_time_s", [](auto& r) -> auto& { return r.mission_time_s; });
  const auto map_column = [&c](std::string name, std::map<std::string, double> RunOutcome::*map,
                               std::string key) {
    c.push_back({std::move(name),
                 [map, key](const RunOutcome& r) {
                   const auto it = (r.*map).find(key);
                   return it == (r.*map).end() ? std::numeric_limits<double>::quiet_NaN()
                                               : it->second;
                 },
                 [map, key](RunOutcome& r, double v) {
                   if (!std::isnan(v)) (r.*map)[key] = v;
                 },
                 false, {}});
  };
  for (const char* p : kBarrierVPhases) {
    map_column(std::string("min_h_v_") + p, &RunOutcome::min_h, std::string("h_v_") + p);
  }
  for (const char* p : kBarrierDPhases) {
    map_column(std::string("min_h_d_") + p, &RunOutcome::min_h, std::string("h_d_") + p);
  }
  for (const char* p : kTimedPhases) {
    map_column(std::string("time_") + p + "_s", &RunOutcome::phase_time_s, p);
  }
  return c;
}

}  // namespace

std::string CampaignSpec::Validate() const {
  const double inf = std::numeric_limits<double>::infinity();
  if (runs < 1) return "runs = " + std::to_string(runs) + ": expected at least 1";
  for (const std::string& e :
       {CheckRange("wind_speed_mps", wind_speed_mps, 0.0, 40.0),
        CheckRange("wind_direction_deg", wind_direction_rad, -2 * std::numbers::pi,
                   2 * std::numbers::pi),
        CheckRange("mass_scale", mass_scale, 0.1, 10.0),
        CheckRange("inertia_scale", inertia_scale, 0.1, 10.0),
        CheckRange("drag_scale", drag_scale, 0.0, 10.0),
        CheckRange("noise_sigma_dn", noise_sigma_dn, 0.0, 100.0),
        CheckRange("latency_s", latency_s, 0.0, 1.0),
        CheckRange("exposure_s", exposure_s.value_or(Range{}), 0.0, 0.1),
        CheckRange("optics_blur_px", optics_blur_px.value_or(Range{}), 0.0, 10.0),
        CheckRange("focal_length_error", focal_length_error, -0.5, 0.5),
        CheckRange("principal_point_offset_px", principal_point_offset_px, 0.0, 100.0),
        CheckRange("camera_position_error_m", camera_position_error_m, 0.0, 0.5),
        CheckRange("camera_rotation_error_deg",
                   {camera_rotation_error_rad.min * kDegPerRad,
                    camera_rotation_error_rad.max * kDegPerRad},
                   0.0, 45.0),
        CheckRange("frame_drop_probability", frame_drop_probability.value_or(Range{}), 0.0,
                   1.0)}) {
    if (!e.empty()) return e;
  }
  const auto positive = [](const char* name, double v, double hi) -> std::string {
    if (!(v >= 0.0 && v <= hi)) {
      return std::string(name) + " = " + std::to_string(v) + ": expected a number in [0, " +
             std::to_string(hi) + "]";
    }
    return "";
  };
  for (const std::string& e :
       {positive("target_offset_m", target_offset_m, 1.0),
        positive("target_yaw_offset_deg", target_yaw_offset_rad * kDegPerRad, 180.0),
        positive("start_offset_m", start_offset_m, 1.0),
        positive("max_time_s", max_time_s, inf), positive("landing_tolerance_m",
                                                          landing_tolerance_m, 1.0),
        positive("barrier_margin", barrier_margin, inf)}) {
    if (!e.empty()) return e;
  }
  if (max_time_s <= 0.0) return "max_time_s: expected a positive number";
  return "";
}

std::string CampaignSpec::ValidateFor(const MissionScenario& base) const {
  std::ostringstream s;
  const double frame_s = 1.0 / base.camera.rate_hz;
  if (exposure_s && exposure_s->max >= frame_s) {
    s << "exposure_s = [" << exposure_s->min << ", " << exposure_s->max
      << "]: expected below one camera frame, " << frame_s << " s";
    return s.str();
  }
  // Both sensors hold at most 15 samples in flight (latency_s * rate_hz < 15).
  const double max_latency_s =
      (IdealPoseSensor::kCapacity - 1) /
      std::max(base.camera.rate_hz, base.sim.pose_sensor.rate_hz);
  if (latency_s.max >= max_latency_s) {
    s << "latency_s = [" << latency_s.min << ", " << latency_s.max << "]: expected below "
      << max_latency_s << " s at this mission's sensor rates";
    return s.str();
  }
  return "";
}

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

  MissionScenario s = base;
  s.name = base.name + "_run" + std::to_string(run_index);
  s.seed = in.seed;
  s.max_time_s = spec.max_time_s;
  s.sim.wind.mean_speed_mps = in.wind_speed_mps;
  s.sim.wind.direction_rad = in.wind_direction_rad;
  s.sim.wind.turbulence = spec.turbulence;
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
  s.sim.world.p_W_T_m.head<2>() += in.target_offset_W_m;
  s.sim.world.target_yaw_rad += in.target_yaw_offset_rad;
  s.start_xy_W_m = in.start_xy_W_m;
  if (inputs_out) *inputs_out = in;
  return s;
}

RunOutcome JudgeRun(int run_index, const SampledInputs& inputs, const MissionResult& result,
                    const CampaignSpec& spec) {
  RunOutcome r;
  r.index = run_index;
  r.inputs = inputs;
  r.outcome = result.outcome;
  r.landing_error_m = result.landing_error_m;
  r.touchdown_speed_mps = result.touchdown_speed_mps;
  r.mission_time_s = result.mission_time_s;
  r.wall_time_s = result.wall_time_s;
  for (const auto& [phase, h] : result.min_h_v) r.min_h["h_v_" + phase] = h;
  for (const auto& [phase, h] : result.min_h_d) r.min_h["h_d_" + phase] = h;
  // Take-off, ascending and approaching may begin outside their safe sets (the DCBF's K3 is the
  // focus altitude, above the take-off altitude), where the CBF only drives h back up; landing
  // begins inside, so only there is a negative h a violation.
  const auto landing = r.min_h.find("h_d_landing");
  const double worst_h =
      landing == r.min_h.end() ? std::numeric_limits<double>::infinity() : landing->second;
  for (const char* phase : kTimedPhases) {
    if (const auto it = result.phase_time_s.find(phase); it != result.phase_time_s.end()) {
      r.phase_time_s[phase] = it->second;
    }
  }
  if (result.outcome == "timeout") {
    r.cause = "timeout";
  } else if (!result.landed) {
    r.cause = result.outcome.empty() ? "not_landed" : result.outcome;
  } else if (worst_h < -spec.barrier_margin) {
    r.cause = "barrier_violation";
  } else if (result.landing_error_m > spec.landing_tolerance_m) {
    r.cause = "landing_error";
  }
  r.success = r.cause.empty();
  return r;
}

RunOutcome FlyRun(const MissionScenario& base, const CampaignSpec& spec, int run_index,
                  MissionResult* result_out) {
  SampledInputs inputs;
  try {
    const MissionScenario scenario = SampleScenario(base, spec, run_index, &inputs);
    MissionSimulation simulation(scenario);
    MissionResult result = simulation.Run();
    RunOutcome outcome = JudgeRun(run_index, inputs, result, spec);
    if (result_out) *result_out = std::move(result);
    return outcome;
  } catch (const std::exception& e) {
    RunOutcome r;
    r.index = run_index;
    r.inputs = inputs;
    r.outcome = "error";
    r.cause = "error";
    return r;
  }
}

std::vector<int> WorstRuns(const std::vector<RunOutcome>& runs, int count) {
  std::vector<const RunOutcome*> order;
  for (const RunOutcome& r : runs) order.push_back(&r);
  const auto worse = [](const RunOutcome* a, const RunOutcome* b) {
    if (a->success != b->success) return !a->success;
    if (a->landing_error_m != b->landing_error_m) return a->landing_error_m > b->landing_error_m;
    return a->index < b->index;
  };
  std::sort(order.begin(), order.end(), worse);
  std::vector<int> worst;
  for (std::size_t k = 0; k < order.size() && static_cast<int>(k) < count; ++k) {
    worst.push_back(order[k]->index);
  }
  return worst;
}

std::vector<int> ShardIndices(int runs, int shard, int shards) {
  std::vector<int> indices;
  for (int i = shard; i < runs; i += shards) indices.push_back(i);
  return indices;
}

std::vector<RunOutcome> RunCampaign(const MissionScenario& base, const CampaignSpec& spec,
                                    const std::vector<int>& indices, int jobs,
                                    const std::function<void(int, int)>& progress,
                                    std::vector<MissionResult>* results) {
  std::vector<RunOutcome> runs(indices.size());
  if (results) results->assign(indices.size(), MissionResult{});
  std::atomic<std::size_t> next{0};
  std::mutex progress_mutex;
  int done = 0;
  const auto worker = [&] {
    for (std::size_t k = next++; k < indices.size(); k = next++) {
      runs[k] = FlyRun(base, spec, indices[k], results ? &(*results)[k] : nullptr);
      std::lock_guard lock(progress_mutex);
      ++done;
      if (progress) progress(done, static_cast<int>(indices.size()));
    }
  };
  std::vector<std::jthread> threads;
  for (int j = 0; j < std::max(1, jobs); ++j) threads.emplace_back(worker);
  threads.clear();  // joins
  // By index, the results permuted alike.
  std::vector<std::size_t> order(indices.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return indices[a] < indices[b]; });
  std::vector<RunOutcome> sorted;
  std::vector<MissionResult> sorted_results;
  for (const std::size_t k : order) {
    sorted.push_back(std::move(runs[k]));
    if (results) sorted_results.push_back(std::move((*results)[k]));
  }
  if (results) *results = std::move(sorted_results);
  return sorted;
}

bool RunOutcome::operator==(const RunOutcome& o) const {
  return index == o.index && inputs == o.inputs && outcome == o.outcome && success == o.success &&
         cause == o.cause && Same(landing_error_m, o.landing_error_m) &&
         Same(touchdown_speed_mps, o.touchdown_speed_mps) &&
         Same(mission_time_s, o.mission_time_s) && SameMap(min_h, o.min_h) &&
         SameMap(phase_time_s, o.phase_time_s);
}

Interval WilsonInterval(int successes, int trials, double z) {
  if (trials <= 0) return {0.0, 1.0};
  const double n = trials, p = successes / n, z2 = z * z;
  const double center = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z / (1 + z2 / n) * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n));
  return {std::max(0.0, center - half), std::min(1.0, center + half)};
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

CampaignSummary Summarize(const std::vector<RunOutcome>& runs) {
  CampaignSummary s;
  s.runs = static_cast<int>(runs.size());
  std::vector<double> errors;
  std::map<std::string, std::pair<double, int>> phase_sum;
  for (const RunOutcome& r : runs) {
    if (r.success) ++s.successes;
    if (!r.cause.empty()) ++s.failure_causes[r.cause];
    if (r.outcome == "landed" || r.outcome == "landed_off_target") {
      errors.push_back(r.landing_error_m);
    }
    for (const auto& [key, h] : r.min_h) {
      auto [it, inserted] = s.worst_min_h.try_emplace(key, CampaignSummary::Worst{h, r.index});
      if (!inserted && h < it->second.value) it->second = {h, r.index};
    }
    for (const auto& [phase, t] : r.phase_time_s) {
      phase_sum[phase].first += t;
      ++phase_sum[phase].second;
    }
  }
  s.landed = static_cast<int>(errors.size());
  s.success_rate = s.runs > 0 ? static_cast<double>(s.successes) / s.runs : 0.0;
  s.success_ci95 = WilsonInterval(s.successes, s.runs);
  s.landing_error_p50_m = Quantile(errors, 0.5);
  s.landing_error_p90_m = Quantile(errors, 0.9);
  s.landing_error_p99_m = Quantile(errors, 0.99);
  s.landing_error_max_m = Quantile(errors, 1.0);
  for (const auto& [phase, sum] : phase_sum) s.mean_phase_time_s[phase] = sum.first / sum.second;
  return s;
}

void WriteRunsCsv(const std::vector<RunOutcome>& runs, std::ostream& out) {
  const std::vector<Column> columns = NumericColumns();
  out << "index,seed";
  for (const Column& c : columns) out << "," << c.name;
  out << ",outcome,success,cause\n";
  out.precision(std::numeric_limits<double>::max_digits10);
  for (const RunOutcome& r : runs) {
    out << r.index << "," << r.inputs.seed;
    for (const Column& c : columns) out << "," << c.get(r);
    out << "," << r.outcome << "," << (r.success ? 1 : 0) << "," << r.cause << "\n";
  }
}

std::vector<RunOutcome> ReadRunsCsv(std::istream& in, const std::string& source) {
  const std::vector<Column> columns = NumericColumns();
  const auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    return cells;
  };
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = split(line);
  const auto fail = [&source](int number, const std::string& what) {
    throw std::invalid_argument(source + ": line " + std::to_string(number) + ": " + what);
  };
  const std::size_t want = header.size();
  if (want < 5 || header[0] != "index" || header[1] != "seed" || header[want - 3] != "outcome" ||
      header[want - 2] != "success" || header[want - 1] != "cause") {
    fail(1, "not a runs.csv header (index,seed,...,outcome,success,cause)");
  }
  // Cell k + 2 of a row goes to column_of[k] (times scale_of[k]: older files' degrees); every
  // column the file lacks must be optional.
  std::vector<const Column*> column_of;
  std::vector<double> scale_of;
  std::set<std::string> seen;
  for (std::size_t k = 2; k + 3 < want; ++k) {
    const auto it = std::find_if(columns.begin(), columns.end(), [&](const Column& c) {
      return c.name == header[k] || c.degrees_name == header[k];
    });
    if (it == columns.end()) fail(1, "unknown column '" + header[k] + "'");
    if (!seen.insert(it->name).second) fail(1, "column '" + header[k] + "' twice");
    column_of.push_back(&*it);
    scale_of.push_back(it->name == header[k] ? 1.0 : 1.0 / kDegPerRad);
  }
  for (const Column& c : columns) {
    if (!c.optional && !seen.count(c.name)) fail(1, "no column '" + c.name + "'");
  }
  std::vector<RunOutcome> runs;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const std::vector<std::string> cells = split(line);
    if (cells.size() != want) {
      fail(number, std::to_string(cells.size()) + " cells: expected " + std::to_string(want));
    }
    RunOutcome r;
    std::string at = "index or seed";  // what is being read, for the message
    try {
      r.index = std::stoi(cells[0]);
      r.inputs.seed = std::stoull(cells[1]);
      for (std::size_t k = 0; k < column_of.size(); ++k) {
        at = column_of[k]->name;
        const std::string& cell = cells[k + 2];
        column_of[k]->set(r, cell == "nan" || cell == "-nan"
                                 ? std::numeric_limits<double>::quiet_NaN()
                                 : std::stod(cell) * scale_of[k]);
      }
    } catch (const std::logic_error&) {
      fail(number, at + ": not a number");
    }
    r.outcome = cells[want - 3];
    r.success = cells[want - 2] == "1";
    r.cause = cells[want - 1];
    runs.push_back(std::move(r));
  }
  return runs;
}

CampaignConfig LoadCampaignConfig(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw std::invalid_argument(path + ": cannot open the campaign file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(path + ": not valid YAML: " + e.what());
  }
  if (root.IsMap() && root["mission"] && !root["mission"].IsScalar()) {
    throw std::invalid_argument(path + ": mission: expected the path of a mission file (a "
                                "campaign file names its mission; docs/montecarlo.md)");
  }
  CampaignConfig config;
  YamlFields top(root, "", path);
  std::string mission;
  top.String("mission", &mission);
  if (mission.empty()) throw std::invalid_argument(path + ": mission: expected a mission file");
  const std::filesystem::path mission_path =
      std::filesystem::path(mission).is_absolute()
          ? std::filesystem::path(mission)
          : std::filesystem::path(path).parent_path() / mission;
  config.base = LoadMissionScenario(mission_path.lexically_normal().string());
  std::string sensing = config.base.sensing == Sensing::kCamera ? "camera" : "ideal";
  top.OneOf("sensing", &sensing, {"camera", "ideal"});
  config.base.sensing = sensing == "camera" ? Sensing::kCamera : Sensing::kIdeal;

  CampaignSpec& spec = config.spec;
  YamlFields f = top.Map("campaign");
  double runs = spec.runs;
  f.Number("runs", &runs);
  if (runs != std::floor(runs) || runs < 1 || runs > 1e7) {
    throw std::invalid_argument(path + ": campaign.runs = " + std::to_string(runs) +
                                ": expected a whole number in [1, 1e7]");
  }
  spec.runs = static_cast<int>(runs);
  f.Seed("seed", &spec.seed);
  ReadRange(f, "wind_speed_mps", &spec.wind_speed_mps);
  ReadRangeDegrees(f, "wind_direction_deg", &spec.wind_direction_rad);
  f.Bool("turbulence", &spec.turbulence);
  ReadRange(f, "mass_scale", &spec.mass_scale);
  ReadRange(f, "inertia_scale", &spec.inertia_scale);
  ReadRange(f, "drag_scale", &spec.drag_scale);
  ReadRange(f, "noise_sigma_dn", &spec.noise_sigma_dn);
  ReadRange(f, "latency_s", &spec.latency_s);
  const YAML::Node section = static_cast<const YAML::Node&>(root)["campaign"];  // no insertion
  ReadOptionalRange(f, section, "exposure_s", &spec.exposure_s);
  ReadOptionalRange(f, section, "optics_blur_px", &spec.optics_blur_px);
  ReadRange(f, "focal_length_error", &spec.focal_length_error);
  ReadRange(f, "principal_point_offset_px", &spec.principal_point_offset_px);
  ReadRange(f, "camera_position_error_m", &spec.camera_position_error_m);
  ReadRangeDegrees(f, "camera_rotation_error_deg", &spec.camera_rotation_error_rad);
  ReadOptionalRange(f, section, "frame_drop_probability", &spec.frame_drop_probability);
  f.Number("target_offset_m", &spec.target_offset_m);
  f.Degrees("target_yaw_offset_deg", &spec.target_yaw_offset_rad, 0.0, 180.0);
  f.Number("start_offset_m", &spec.start_offset_m);
  f.Number("max_time_s", &spec.max_time_s);
  f.Number("landing_tolerance_m", &spec.landing_tolerance_m);
  f.Number("barrier_margin", &spec.barrier_margin);
  f.RejectUnknownKeys();
  f.Check(spec.Validate());
  f.Check(spec.ValidateFor(config.base));
  top.RejectUnknownKeys();
  return config;
}

}  // namespace cbfnav::sim
