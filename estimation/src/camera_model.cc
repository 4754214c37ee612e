#include "cbfnav/estimation/camera_model.h"

#include <Eigen/LU>
#include <cmath>

namespace cbfnav::estimation {
namespace {

constexpr double kMinDepthM = 0.01;

}  // namespace

Eigen::Isometry3d CameraMount::T_D_Copt() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R_D_Copt;
  T.translation() = p_D_C;
  return T;
}

CameraModel::CameraModel(const CameraIntrinsics& intrinsics, const CameraMount& mount)
    : intrinsics_(intrinsics), mount_(mount) {}

CameraModel CameraModel::D455Default(int width_px, int height_px) {
  // fx = W/2 gives the 90 degree horizontal field of view; square pixels then give
  // 2 atan(H / W) = 64 degrees vertically at 16:10, the D455 colour sensor's aspect.
  CameraIntrinsics k;
  k.width_px = width_px;
  k.height_px = height_px;
  k.fx_px = 0.5 * width_px;
  k.fy_px = 0.5 * width_px;
  k.cx_px = 0.5 * (width_px - 1);
  k.cy_px = 0.5 * (height_px - 1);
  // Typical magnitudes of a factory-calibrated D455 colour stream (mild barrel).
  k.distortion = {-0.055, 0.065, 0.0003, 0.0006, -0.020};
  return CameraModel(k, CameraMount{});
}

std::optional<Eigen::Vector2d> CameraModel::ProjectUnbounded(const Eigen::Vector3d& p_Copt) const {
  if (!(p_Copt.z() > kMinDepthM)) return std::nullopt;
  Eigen::Vector2d uv;
  ProjectToPixel(intrinsics_, p_Copt.data(), uv.data());
  return uv;
}

std::optional<Eigen::Vector2d> CameraModel::Project(const Eigen::Vector3d& p_Copt) const {
  auto uv = ProjectUnbounded(p_Copt);
  if (!uv) return std::nullopt;
  // Pixel centres are at integers, so the image spans [-0.5, size - 0.5].
  if (uv->x() < -0.5 || uv->y() < -0.5 || uv->x() > intrinsics_.width_px - 0.5 ||
      uv->y() > intrinsics_.height_px - 0.5) {
    return std::nullopt;
  }
  return uv;
}

Eigen::Vector3d CameraModel::Unproject(const Eigen::Vector2d& uv_px) const {
  // Newton on the distortion map, started from the undistorted guess; converges in a few
  // steps for the mild distortion of real lenses.
  const CameraIntrinsics& k = intrinsics_;
  const Eigen::Vector2d target((uv_px.x() - k.cx_px) / k.fx_px, (uv_px.y() - k.cy_px) / k.fy_px);
  auto distorted = [&](const Eigen::Vector2d& xy) {
    const Eigen::Vector3d p(xy.x(), xy.y(), 1.0);
    Eigen::Vector2d uv;
    ProjectToPixel(k, p.data(), uv.data());
    return Eigen::Vector2d((uv.x() - k.cx_px) / k.fx_px, (uv.y() - k.cy_px) / k.fy_px);
  };
  Eigen::Vector2d xy = target;
  constexpr double kStep = 1e-7;
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector2d error = distorted(xy) - target;
    if (error.norm() < 1e-14) break;
    Eigen::Matrix2d J;
    for (int c = 0; c < 2; ++c) {
      Eigen::Vector2d h = Eigen::Vector2d::Zero();
      h[c] = kStep;
      J.col(c) = (distorted(xy + h) - distorted(xy - h)) / (2.0 * kStep);
    }
    xy -= J.partialPivLu().solve(error);
  }
  return {xy.x(), xy.y(), 1.0};
}

double CameraModel::HorizontalFovRad() const {
  const CameraIntrinsics& k = intrinsics_;
  return std::atan((k.cx_px + 0.5) / k.fx_px) + std::atan((k.width_px - 0.5 - k.cx_px) / k.fx_px);
}

double CameraModel::VerticalFovRad() const {
  const CameraIntrinsics& k = intrinsics_;
  return std::atan((k.cy_px + 0.5) / k.fy_px) + std::atan((k.height_px - 0.5 - k.cy_px) / k.fy_px);
}

}  // namespace cbfnav::estimation
