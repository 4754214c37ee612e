#include "cbfnav/sim/mission/marker_visibility.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cbfnav::sim {
namespace {

ImageCorners ImageOf(const estimation::CameraModel& camera, const Eigen::Isometry3d& T_W_D,
                     const std::vector<Eigen::Vector3d>& corners_W) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  ImageCorners out;
  out.fill(Eigen::Vector2d(kNaN, kNaN));
  if (corners_W.size() != out.size()) return out;
  // Far outside the image the lens's distortion polynomial is no model of anything (it folds
  // back or runs off to 1e11 px): beyond half an image past the border a corner is only "out".
  const estimation::CameraIntrinsics& k = camera.intrinsics();
  const double far_x = (std::max(k.cx_px, k.width_px - k.cx_px) + 0.5 * k.width_px) / k.fx_px;
  const double far_y = (std::max(k.cy_px, k.height_px - k.cy_px) + 0.5 * k.height_px) / k.fy_px;
  const Eigen::Isometry3d T_Copt_W = (T_W_D * camera.mount().T_D_Copt()).inverse();
  for (std::size_t i = 0; i < out.size(); ++i) {
    const Eigen::Vector3d p_Copt = T_Copt_W * corners_W[i];
    const auto uv = camera.ProjectUnbounded(p_Copt);
    if (uv && std::abs(p_Copt.x()) <= far_x * p_Copt.z() &&
        std::abs(p_Copt.y()) <= far_y * p_Copt.z()) {
      out[i] = *uv;
    }
  }
  return out;
}

}  // namespace

bool AllInImage(const estimation::CameraModel& camera, const Eigen::Isometry3d& T_W_D,
                const std::vector<Eigen::Vector3d>& points_W) {
  const Eigen::Isometry3d T_Copt_W = (T_W_D * camera.mount().T_D_Copt()).inverse();
  for (const Eigen::Vector3d& p_W : points_W) {
    if (!camera.Project(T_Copt_W * p_W)) return false;
  }
  return true;
}

std::vector<Eigen::Vector3d> MarkerCornersInW(const estimation::MarkerLayout& layout,
                                              const Eigen::Isometry3d& T_W_F) {
  std::vector<Eigen::Vector3d> corners_W;
  for (const estimation::MarkerPlacement& marker : layout.markers) {
    for (const Eigen::Vector3d& p_F : layout.CornersInF(marker)) corners_W.push_back(T_W_F * p_F);
  }
  return corners_W;
}

std::vector<Eigen::Vector3d> OuterCornersInW(const estimation::MarkerLayout& layout,
                                             const Eigen::Isometry3d& T_W_F) {
  if (layout.markers.empty()) return {};
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  double sum_z = 0.0;
  int n = 0;
  for (const estimation::MarkerPlacement& marker : layout.markers) {
    for (const Eigen::Vector3d& p_F : layout.CornersInF(marker)) {
      lo = lo.cwiseMin(p_F);
      hi = hi.cwiseMax(p_F);
      sum_z += p_F.z();
      ++n;
    }
  }
  const double z = sum_z / n;
  return {T_W_F * Eigen::Vector3d(lo.x(), lo.y(), z), T_W_F * Eigen::Vector3d(hi.x(), lo.y(), z),
          T_W_F * Eigen::Vector3d(lo.x(), hi.y(), z), T_W_F * Eigen::Vector3d(hi.x(), hi.y(), z)};
}

MarkerVisibility::MarkerVisibility(const estimation::CameraModel& camera,
                                   const estimation::MarkerLayout& base,
                                   const estimation::MarkerLayout& target, const World& world)
    : camera_(camera),
      base_W_(MarkerCornersInW(base, Eigen::Isometry3d::Identity())),
      base_outer_W_(OuterCornersInW(base, Eigen::Isometry3d::Identity())) {
  Eigen::Isometry3d T_W_T = Eigen::Isometry3d::Identity();
  T_W_T.linear() = world.R_W_T();
  T_W_T.translation() = world.p_W_T();
  target_W_ = MarkerCornersInW(target, T_W_T);
  target_outer_W_ = OuterCornersInW(target, T_W_T);
}

ImageCorners MarkerVisibility::BaseOuterCornersPx(const Eigen::Isometry3d& T_W_D) const {
  return ImageOf(camera_, T_W_D, base_outer_W_);
}

ImageCorners MarkerVisibility::TargetOuterCornersPx(const Eigen::Isometry3d& T_W_D) const {
  return ImageOf(camera_, T_W_D, target_outer_W_);
}

bool MarkerVisibility::BaseInImage(const Eigen::Isometry3d& T_W_D) const {
  return AllInImage(camera_, T_W_D, base_W_);
}

bool MarkerVisibility::TargetInImage(const Eigen::Isometry3d& T_W_D) const {
  return AllInImage(camera_, T_W_D, target_W_);
}

}  // namespace cbfnav::sim
