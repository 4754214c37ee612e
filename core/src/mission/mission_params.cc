#include "cbfnav/core/mission/mission_params.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "cbfnav/config/param_check.h"
#include "cbfnav/core/mission/mission_barriers.h"
#include "cbfnav/core/navigation/relative_navigator.h"

namespace cbfnav::core {
namespace {

// Empty when the named barrier can be made from its parameters, otherwise why not.
std::string BarrierError(const char* key, const std::string& name,
                         std::unique_ptr<BarrierFunction> (*make)(const MissionParams&),
                         const MissionParams& params) {
  try {
    make(params);
  } catch (const std::invalid_argument& e) {
    return std::string(key) + " = '" + name + "': " + e.what();
  }
  return {};
}

std::string ValidateNumbers(const MissionParams& p) {
  return config::ParamCheck()
      .Finite("u_D_apriori", p.u_D_apriori)
      .Require(p.u_D_apriori.head<2>().norm() > 0.0, "u_D_apriori with a horizontal component")
      .Positive("K_nominal", p.K_nominal)
      .Positive("v_max_mps", p.v_max_mps)
      .InRange("takeoff_altitude_m", p.takeoff_altitude_m, 0.05, 100.0)
      .InRange("max_altitude_m", p.max_altitude_m, p.takeoff_altitude_m, 1000.0)
      .InRange("blind_takeoff_ceiling_m", p.blind_takeoff_ceiling_m, -1.0, 1000.0)
      .InRange("ceiling_gain_per_s", p.ceiling_gain_per_s, 0.01, 100.0)
      .InRange("alpha_v", p.alpha_v, 0.0, 1e3)
      .InRange("switch_min_frames", p.switch_min_frames, 1, 1000)
      .InRange("switch_max_off_axis_rad", p.switch_max_off_axis_rad, 0.0, 1.5707)
      .InRange("switch_image_margin_rad", p.switch_image_margin_rad, -1.0, 0.5)
      .InRange("switch_max_tracking_error_mps", p.switch_max_tracking_error_mps, -1.0, 10.0)
      .InRange("switch_max_tracking_wait_s", p.switch_max_tracking_wait_s, 0.0, 60.0)
      .InRange("switch_held_within_s", p.switch_held_within_s, -1.0, p.pose_trust_s)
      .InRange("ascent_stall_distance_m", p.ascent_stall_distance_m, 0.0, 100.0)
      .InRange("ascent_stall_time_s", p.ascent_stall_time_s, 0.0, 600.0)
      .InRange("focus_altitude_m", p.focus_altitude_m, p.landing_altitude_m, 100.0)
      .InRange("landing_altitude_m", p.landing_altitude_m, 0.0, p.focus_altitude_m)
      .InRange("focus_radius_m", p.focus_radius_m, 1e-3, 10.0)
      .InRange("heading_tolerance_rad", p.heading_tolerance_rad, 1e-4, 3.14159)
      .InRange("alpha_d", p.alpha_d, 0.0, 1e3)
      .InRange("landing_region_tolerance_m", p.landing_region_tolerance_m, 0.0, 1.0)
      .InRange("min_funnel_radius_m", p.min_funnel_radius_m, 0.0, 10.0)
      .InRange("funnel_ring_ratio", p.funnel_ring_ratio, 1.0, 10.0)
      .InRange("funnel_abort_ratio", p.funnel_abort_ratio, 1.0, 100.0)
      .InRange("funnel_abort_delay_s", p.funnel_abort_delay_s, 0.0, 10.0)
      .InRange("touchdown_speed_mps", p.touchdown_speed_mps, 0.01, 2.0)
      .InRange("touchdown_position_gain_per_s", p.touchdown_position_gain_per_s, 0.1, 10.0)
      .InRange("touchdown_alignment_m", p.touchdown_alignment_m, 1e-4, 1.0)
      .InRange("touchdown_align_timeout_s", p.touchdown_align_timeout_s, 0.0, 600.0)
      .InRange("thrust_ramp_s", p.thrust_ramp_s, 0.0, 30.0)
      .InRange("land_detect_speed_mps", p.land_detect_speed_mps, 1e-4, p.touchdown_speed_mps)
      .InRange("land_detect_time_s", p.land_detect_time_s, 0.0, 10.0)
      .InRange("pose_timeout_s", p.pose_timeout_s, 1e-3, 10.0)
      .InRange("max_position_sigma_m", p.max_position_sigma_m, 0.0, 100.0)
      .InRange("pose_trust_s", p.pose_trust_s, p.pose_timeout_s, 600.0)
      .InRange("climb_after_s", p.climb_after_s, p.pose_timeout_s, 600.0)
      .InRange("failsafe_after_s", p.failsafe_after_s, 0.0, 3600.0)
      .InRange("failsafe_descent_speed_mps", p.failsafe_descent_speed_mps,
               p.touchdown_speed_mps, 2.0)
      .InRange("failsafe_slow_height_m", p.failsafe_slow_height_m, -10.0, 100.0)
      .InRange("landing_loss_abort_s", p.landing_loss_abort_s, p.pose_timeout_s, 600.0)
      .message();
}

}  // namespace

double MissionParams::AscendingYaw() const {
  if (ascending_heading == AscendingHeading::kBase) return 0.0;
  // The base's axis nearest u_D goes on the line of the body's y axis, either way along it (the
  // image's width is as wide both ways): the base's square array stays square in the image (at
  // 45 degrees it would span sqrt(2) times as much of the image's height), and the turn is at
  // most a quarter, which take-off finishes before the ascent (a half turn at the yaw rate
  // limit did not, and the smoothed frame's lag in yaw then moved the array's corners).
  const double quarter = std::numbers::pi / 2.0;
  const long nearest_axis = std::lround(std::atan2(u_D_apriori.y(), u_D_apriori.x()) / quarter);
  return nearest_axis % 2 == 0 ? -quarter : 0.0;
}

Eigen::Vector3d MissionParams::AscendingVelocity_D(double body_yaw_rad) const {
  if (ascending_heading == AscendingHeading::kBase) return u_D_apriori;  // bit for bit
  return YawRotation(body_yaw_rad).transpose() * u_D_apriori;  // R_D^W u
}

std::string MissionParams::Validate() const {
  if (std::string why = vcbf.Validate(); !why.empty()) return "vcbf." + why;
  if (std::string why = robust_margin.Validate(); !why.empty()) return "robust_margin." + why;
  if (std::string why = tilt_prediction.Validate(); !why.empty()) {
    return "tilt_prediction." + why;
  }
  if (std::string why = ValidateNumbers(*this); !why.empty()) return why;
  if (std::string why = BarrierError("ascending_barrier", ascending_barrier,
                                     &MakeAscendingBarrier, *this);
      !why.empty()) {
    return why;
  }
  return BarrierError("descending_barrier", descending_barrier, &MakeDescendingBarrier, *this);
}

}  // namespace cbfnav::core
