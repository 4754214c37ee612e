#pragma once

// The two numerical steps of EstimateLayoutPose: the PnP initial guess (OpenCV) and the Ceres
// refinement with covariance.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "cbfnav/estimation/camera_model.h"
#include "cbfnav/estimation/layout_pose.h"

namespace cbfnav::estimation::internal {

/// 3-D corners in F and their observed pixels, in matching order.
struct Correspondences {
  std::vector<Eigen::Vector3d> p_F;
  std::vector<Eigen::Vector2d> uv_px;
};

struct PoseCopt {
  Eigen::Quaterniond q_Copt_F = Eigen::Quaterniond::Identity();
  Eigen::Vector3d p_Copt_F = Eigen::Vector3d::Zero();
};

/// Candidate PnP solutions (up to two for planar targets), not yet ranked.
std::vector<PoseCopt> SolvePnpCandidates(const std::vector<MarkerDetection>& markers,
                                         const MarkerLayout& layout, const Correspondences& c,
                                         const CameraModel& camera);

struct RefinementResult {
  bool usable = false;
  bool robust = false;       ///< re-solved with the Huber loss because of an outlier corner
  std::vector<bool> inlier;  ///< per correspondence: kept for the final fit
  int iterations = 0;
  PoseCopt pose;
  /// Covariance of [p_Copt_F (m); rotation vector in Copt (rad)], scaled by sigma^2.
  std::optional<Eigen::Matrix<double, 6, 6>> covariance_Copt;
  double solve_us = 0.0;
  double covariance_us = 0.0;
};

RefinementResult RefinePose(const Correspondences& c, const CameraModel& camera,
                            const PoseCopt& initial, const PoseOptions& options);

}  // namespace cbfnav::estimation::internal
