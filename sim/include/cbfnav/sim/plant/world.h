#pragma once

#include <numbers>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace cbfnav::sim {

/// A robot's top surface: a rectangle in its own frame's z = 0 plane (the frame is z-down), the
/// top of a box that reaches down to the ground.
struct PlatformParams {
  Eigen::Vector2d center_xy_m = Eigen::Vector2d::Zero();  ///< in the robot's frame
  Eigen::Vector2d size_xy_m{0.99, 0.67};                  ///< full lengths (Husky: 0.99 x 0.67)
};

/// The stationary world in the simulation frame W, the base frame (z-down, origin on the base
/// robot's top surface where its marker array is).
struct WorldParams {
  double ground_depth_m = 0.4;  ///< the ground plane is z_W = +ground_depth (below the base top)
  PlatformParams base_platform;
  /// The target frame T: origin p_W^T and heading (a rotation about Z_W). The paper's setting 1
  /// (R_W^T1 = [[0,1,0],[-1,0,0],[0,0,1]] is a yaw of -90 degrees).
  Eigen::Vector3d p_W_T_m{1.1, -0.1, -0.07};
  double target_yaw_rad = -0.5 * std::numbers::pi;
  PlatformParams target_platform;

  std::string Validate() const;
};

/// The world's geometry with R_W^T precomputed.
class World {
 public:
  /// Throws std::invalid_argument when params.Validate() fails.
  explicit World(const WorldParams& params = {});

  const WorldParams& params() const { return params_; }
  const Eigen::Matrix3d& R_W_T() const { return R_W_T_; }
  const Eigen::Quaterniond& q_W_T() const { return q_W_T_; }
  const Eigen::Vector3d& p_W_T() const { return params_.p_W_T_m; }

  /// A point given in W, expressed in T.
  Eigen::Vector3d ToTarget(const Eigen::Vector3d& p_W) const {
    return R_W_T_.transpose() * (p_W - params_.p_W_T_m);
  }

 private:
  WorldParams params_;
  Eigen::Matrix3d R_W_T_;
  Eigen::Quaterniond q_W_T_;
};

}  // namespace cbfnav::sim
