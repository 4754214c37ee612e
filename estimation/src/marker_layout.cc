#include "cbfnav/estimation/marker_layout.h"

#include <cmath>

namespace cbfnav::estimation {

Eigen::Vector3d MarkerCornerInA(int corner, double marker_size_m) {
  const double h = 0.5 * marker_size_m;
  // Top-left, top-right, bottom-right, bottom-left with y toward the printed bottom edge.
  static constexpr std::array<std::array<double, 2>, 4> kSigns{
      {{-1.0, -1.0}, {1.0, -1.0}, {1.0, 1.0}, {-1.0, 1.0}}};
  return {kSigns[corner][0] * h, kSigns[corner][1] * h, 0.0};
}

Eigen::Matrix3d R_A_M() { return Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal(); }

const MarkerPlacement* MarkerLayout::Find(int id) const {
  for (const MarkerPlacement& m : markers) {
    if (m.id == id) return &m;
  }
  return nullptr;
}

Eigen::Isometry3d MarkerLayout::T_F_A(const MarkerPlacement& marker) const {
  return T_L_F.inverse() * marker.T_L_A;
}

std::array<Eigen::Vector3d, 4> MarkerLayout::CornersInF(const MarkerPlacement& marker) const {
  const Eigen::Isometry3d T = T_F_A(marker);
  std::array<Eigen::Vector3d, 4> corners;
  for (int k = 0; k < 4; ++k) corners[k] = T * MarkerCornerInA(k, marker_size_m);
  return corners;
}

bool MarkerLayout::IsFlat() const {
  constexpr double kTol = 1e-9;
  for (const MarkerPlacement& m : markers) {
    if (std::abs(m.T_L_A.translation().z()) > kTol) return false;
    if ((m.T_L_A.linear().col(2) - Eigen::Vector3d::UnitZ()).norm() > kTol) return false;
  }
  return true;
}

}  // namespace cbfnav::estimation
