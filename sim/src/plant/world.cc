#include "cbfnav/sim/plant/world.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "cbfnav/config/param_check.h"

namespace cbfnav::sim {

std::string WorldParams::Validate() const {
  return config::ParamCheck()
      .Positive("ground_depth_m", ground_depth_m)
      .Positive("base_platform.size_xy_m", base_platform.size_xy_m)
      .Positive("target_platform.size_xy_m", target_platform.size_xy_m)
      .Finite("base_platform.center_xy_m", base_platform.center_xy_m)
      .Finite("target_platform.center_xy_m", target_platform.center_xy_m)
      .Finite("p_W_T_m", p_W_T_m)
      .Require(p_W_T_m.z() < ground_depth_m, "the target's top (p_W_T_m.z) above the ground")
      .InRange("target_yaw_rad", target_yaw_rad, -2.0 * std::numbers::pi, 2.0 * std::numbers::pi)
      .message();
}

World::World(const WorldParams& params) : params_(params) {
  if (const std::string why = params.Validate(); !why.empty()) {
    throw std::invalid_argument("WorldParams: " + why);
  }
  q_W_T_ = Eigen::Quaterniond(Eigen::AngleAxisd(params.target_yaw_rad, Eigen::Vector3d::UnitZ()));
  R_W_T_ = q_W_T_.toRotationMatrix();
}

}  // namespace cbfnav::sim
