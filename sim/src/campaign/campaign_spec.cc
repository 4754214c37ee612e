#include "cbfnav/sim/campaign/campaign_spec.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "cbfnav/sim/sensors/ideal_pose_sensor.h"

namespace cbfnav::sim {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

std::string CheckRange(const char* name, const Range& r, double lo, double hi) {
  if (!(r.min <= r.max) || r.min < lo || r.max > hi) {
    std::ostringstream s;
    s << name << " = [" << r.min << ", " << r.max << "]: expected min <= max within [" << lo
      << ", " << hi << "]";
    return s.str();
  }
  return "";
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
                   1.0),
        CheckRange("target_distance_m", target_distance_m.value_or(Range{}), 0.0, 20.0),
        CheckRange("landing_gust_peak_mps", landing_gust_peak_mps.value_or(Range{}), 0.0, 30.0),
        CheckRange("landing_gust_duration_s", landing_gust_duration_s, 0.1, 20.0),
        CheckRange("landing_gust_delay_s", landing_gust_delay_s, 0.0, 60.0),
        CheckRange("target_bearing_deg",
                   {target_bearing_rad.value_or(Range{}).min * kDegPerRad,
                    target_bearing_rad.value_or(Range{}).max * kDegPerRad},
                   -360.0, 360.0)}) {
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
        positive("barrier_margin", barrier_margin, inf),
        positive("apriori_direction_error_deg", apriori_direction_error_rad * kDegPerRad, 45.0),
        positive("altitude_tolerance_m", altitude_tolerance_m, 10.0)}) {
    if (!e.empty()) return e;
  }
  if (target_distance_m.has_value() != target_bearing_rad.has_value()) {
    return "target_distance_m and target_bearing_deg: give both or neither";
  }
  if (target_distance_m && target_offset_m > 0.0) {
    return "target_offset_m = " + std::to_string(target_offset_m) +
           ": expected 0 with target_distance_m (the target's position is sampled from the base)";
  }
  if (!target_bearing_rad && apriori_direction_error_rad > 0.0) {
    return "apriori_direction_error_deg: needs target_bearing_deg (it perturbs the a-priori "
           "direction toward the sampled bearing)";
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

}  // namespace cbfnav::sim
