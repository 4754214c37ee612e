#include "cbfnav/core/mission/mission_params.h"

#include <cmath>

#include "cbfnav/core/common/text.h"

namespace cbfnav::core {
namespace {

std::string CheckRange(const char* name, double value, double min, double max) {
  if (std::isfinite(value) && value >= min && value <= max) return {};
  return std::string(name) + " = " + FormatNumber(value) + " is outside [" + FormatNumber(min) +
         ", " + FormatNumber(max) + "]";
}

}  // namespace

std::string MissionParams::Validate() const {
  if (std::string why = vcbf.Validate(); !why.empty()) return "vcbf." + why;
  if (!u_D_apriori.allFinite() || u_D_apriori.head<2>().norm() == 0.0) {
    return "u_D_apriori = " + FormatVector(u_D_apriori) +
           " must be finite with a horizontal component";
  }
  if (!K_nominal.allFinite() || (K_nominal.array() <= 0.0).any()) {
    return "K_nominal = " + FormatVector(K_nominal) + " must be finite and > 0";
  }
  if (!v_max_mps.allFinite() || (v_max_mps.array() <= 0.0).any()) {
    return "v_max_mps = " + FormatVector(v_max_mps) + " must be finite and > 0";
  }
  const std::string checks[] = {
      CheckRange("takeoff_altitude_m", takeoff_altitude_m, 0.05, 100.0),
      CheckRange("max_altitude_m", max_altitude_m, takeoff_altitude_m, 1000.0),
      CheckRange("alpha_v", alpha_v, 0.0, 1e3),
      CheckRange("focus_altitude_m", focus_altitude_m, landing_altitude_m, 100.0),
      CheckRange("landing_altitude_m", landing_altitude_m, 0.0, focus_altitude_m),
      CheckRange("focus_radius_m", focus_radius_m, 1e-3, 10.0),
      CheckRange("heading_tolerance_rad", heading_tolerance_rad, 1e-4, 3.14159),
      CheckRange("alpha_d", alpha_d, 0.0, 1e3),
      CheckRange("landing_region_tolerance_m", landing_region_tolerance_m, 0.0, 1.0),
      CheckRange("touchdown_speed_mps", touchdown_speed_mps, 0.01, 2.0),
      CheckRange("min_funnel_radius_m", min_funnel_radius_m, 0.0, 10.0),
      CheckRange("funnel_abort_ratio", funnel_abort_ratio, 1.0, 100.0),
      CheckRange("touchdown_alignment_m", touchdown_alignment_m, 1e-4, 1.0),
      CheckRange("touchdown_align_timeout_s", touchdown_align_timeout_s, 0.0, 600.0),
      CheckRange("thrust_ramp_s", thrust_ramp_s, 0.0, 30.0),
      CheckRange("land_detect_speed_mps", land_detect_speed_mps, 1e-4, touchdown_speed_mps),
      CheckRange("land_detect_time_s", land_detect_time_s, 0.0, 10.0),
      CheckRange("pose_timeout_s", pose_timeout_s, 1e-3, 10.0),
      CheckRange("climb_after_s", climb_after_s, pose_timeout_s, 600.0),
  };
  for (const std::string& why : checks) {
    if (!why.empty()) return why;
  }
  return {};
}

}  // namespace cbfnav::core
