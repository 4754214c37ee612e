#include "cbfnav/sim/mission/marker_visibility.h"

namespace cbfnav::sim {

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

MarkerVisibility::MarkerVisibility(const estimation::CameraModel& camera,
                                   const estimation::MarkerLayout& base,
                                   const estimation::MarkerLayout& target, const World& world)
    : camera_(camera), base_W_(MarkerCornersInW(base, Eigen::Isometry3d::Identity())) {
  Eigen::Isometry3d T_W_T = Eigen::Isometry3d::Identity();
  T_W_T.linear() = world.R_W_T();
  T_W_T.translation() = world.p_W_T();
  target_W_ = MarkerCornersInW(target, T_W_T);
}

bool MarkerVisibility::BaseInImage(const Eigen::Isometry3d& T_W_D) const {
  return AllInImage(camera_, T_W_D, base_W_);
}

bool MarkerVisibility::TargetInImage(const Eigen::Isometry3d& T_W_D) const {
  return AllInImage(camera_, T_W_D, target_W_);
}

}  // namespace cbfnav::sim
