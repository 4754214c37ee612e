#include "cbfnav/sim/mission/mission_reach.h"

#include <algorithm>
#include <cmath>

namespace cbfnav::sim {

core::ReachParams ReachParamsOf(const MissionScenario& s) {
  core::ReachParams p;
  const core::MissionParams& mission = s.autopilot.mission;
  p.vcbf = mission.vcbf;
  if (mission.robust_margin.enabled) {
    // The robust lock keeps the base at least the tilt floor inside the cone while ascending.
    p.vcbf.theta_f_rad =
        std::max(1e-3, p.vcbf.theta_f_rad - 2.0 * mission.robust_margin.tilt_floor_rad);
  }
  p.takeoff_altitude_m = mission.takeoff_altitude_m;
  p.max_altitude_m = mission.max_altitude_m;
  p.detection_range_m = s.sim.pose_sensor.max_range_m;
  if (s.sensing == Sensing::kIdeal) {
    p.detection_half_angle_rad = s.sim.pose_sensor.visibility_half_angle_rad;
  } else {
    const estimation::CameraModel& camera = s.camera.camera;
    p.detection_half_angle_rad =
        0.5 * std::min(camera.HorizontalFovRad(), camera.VerticalFovRad());
  }
  p.target_height_m = -s.sim.world.p_W_T_m.z();
  return p;
}

Eigen::Vector2d AscentDirection_W(const MissionScenario& s) {
  return s.autopilot.mission.u_D_apriori.head<2>().normalized();
}

bool TargetWithinReach(const MissionScenario& s, double margin_m) {
  return core::TargetSeenOnAscent(ReachParamsOf(s), s.sim.world.p_W_T_m.head<2>(),
                                  AscentDirection_W(s),
                                  s.autopilot.mission.switch_max_off_axis_rad, margin_m);
}

}  // namespace cbfnav::sim
