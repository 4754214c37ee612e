#pragma once

// Ceres residual of one marker corner (private: Ceres stays out of the public headers).

#include <ceres/autodiff_cost_function.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "cbfnav/estimation/camera_model.h"

namespace cbfnav::estimation::internal {

/// r = pi(R_Copt_F p_F + p_Copt_F) - uv_observed, px, with pi the distorting projection.
class CornerReprojectionResidual {
 public:
  CornerReprojectionResidual(const Eigen::Vector3d& p_F, const Eigen::Vector2d& uv_px,
                             const CameraIntrinsics& intrinsics)
      : p_F_(p_F), uv_px_(uv_px), intrinsics_(intrinsics) {}

  /// q_Copt_F in Eigen's order (x, y, z, w); p_Copt_F in m.
  template <typename T>
  bool operator()(const T* q_Copt_F, const T* p_Copt_F, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(q_Copt_F);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t(p_Copt_F);
    const Eigen::Matrix<T, 3, 1> p_Copt = q * p_F_.cast<T>() + t;
    if (!(p_Copt.z() > T(1e-3))) return false;  // behind the camera: reject the step
    T uv[2];
    ProjectToPixel(intrinsics_, p_Copt.data(), uv);
    residual[0] = uv[0] - T(uv_px_.x());
    residual[1] = uv[1] - T(uv_px_.y());
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector3d& p_F, const Eigen::Vector2d& uv_px,
                                     const CameraIntrinsics& intrinsics) {
    return new ceres::AutoDiffCostFunction<CornerReprojectionResidual, 2, 4, 3>(
        new CornerReprojectionResidual(p_F, uv_px, intrinsics));
  }

 private:
  Eigen::Vector3d p_F_;
  Eigen::Vector2d uv_px_;
  CameraIntrinsics intrinsics_;
};

}  // namespace cbfnav::estimation::internal
