#include "cbfnav/core/mission/mission_params.h"

#include "cbfnav/core/common/param_check.h"

namespace cbfnav::core {

std::string MissionParams::Validate() const {
  if (std::string why = vcbf.Validate(); !why.empty()) return "vcbf." + why;
  if (std::string why = robust_margin.Validate(); !why.empty()) return "robust_margin." + why;
  return ParamCheck()
      .Finite("u_D_apriori", u_D_apriori)
      .Require(u_D_apriori.head<2>().norm() > 0.0, "u_D_apriori with a horizontal component")
      .Positive("K_nominal", K_nominal)
      .Positive("v_max_mps", v_max_mps)
      .InRange("takeoff_altitude_m", takeoff_altitude_m, 0.05, 100.0)
      .InRange("max_altitude_m", max_altitude_m, takeoff_altitude_m, 1000.0)
      .InRange("ceiling_gain_per_s", ceiling_gain_per_s, 0.01, 100.0)
      .InRange("alpha_v", alpha_v, 0.0, 1e3)
      .InRange("switch_min_frames", switch_min_frames, 1, 1000)
      .InRange("switch_max_off_axis_rad", switch_max_off_axis_rad, 0.0, 1.5707)
      .InRange("ascent_stall_distance_m", ascent_stall_distance_m, 0.0, 100.0)
      .InRange("ascent_stall_time_s", ascent_stall_time_s, 0.0, 600.0)
      .InRange("focus_altitude_m", focus_altitude_m, landing_altitude_m, 100.0)
      .InRange("landing_altitude_m", landing_altitude_m, 0.0, focus_altitude_m)
      .InRange("focus_radius_m", focus_radius_m, 1e-3, 10.0)
      .InRange("heading_tolerance_rad", heading_tolerance_rad, 1e-4, 3.14159)
      .InRange("alpha_d", alpha_d, 0.0, 1e3)
      .InRange("landing_region_tolerance_m", landing_region_tolerance_m, 0.0, 1.0)
      .InRange("min_funnel_radius_m", min_funnel_radius_m, 0.0, 10.0)
      .InRange("funnel_abort_ratio", funnel_abort_ratio, 1.0, 100.0)
      .InRange("funnel_abort_delay_s", funnel_abort_delay_s, 0.0, 10.0)
      .InRange("touchdown_speed_mps", touchdown_speed_mps, 0.01, 2.0)
      .InRange("touchdown_position_gain_per_s", touchdown_position_gain_per_s, 0.1, 10.0)
      .InRange("touchdown_alignment_m", touchdown_alignment_m, 1e-4, 1.0)
      .InRange("touchdown_align_timeout_s", touchdown_align_timeout_s, 0.0, 600.0)
      .InRange("thrust_ramp_s", thrust_ramp_s, 0.0, 30.0)
      .InRange("land_detect_speed_mps", land_detect_speed_mps, 1e-4, touchdown_speed_mps)
      .InRange("land_detect_time_s", land_detect_time_s, 0.0, 10.0)
      .InRange("pose_timeout_s", pose_timeout_s, 1e-3, 10.0)
      .InRange("max_position_sigma_m", max_position_sigma_m, 0.0, 100.0)
      .InRange("pose_trust_s", pose_trust_s, pose_timeout_s, 600.0)
      .InRange("climb_after_s", climb_after_s, pose_timeout_s, 600.0)
      .InRange("failsafe_after_s", failsafe_after_s, 0.0, 3600.0)
      .InRange("landing_loss_abort_s", landing_loss_abort_s, pose_timeout_s, 600.0)
      .message();
}

}  // namespace cbfnav::core
