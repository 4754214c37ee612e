#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "cbfnav/estimation/camera_model.h"
#include "cbfnav/estimation/marker_layout.h"
#include "cbfnav/sim/plant/world.h"

namespace cbfnav::sim {

/// Whether every one of `points_W` (given in W) images inside `camera`'s image, seen from the
/// body pose T_W_D: each goes W -> D (T_W_D^-1) -> Copt (the mount's T_D_Copt^-1) and through the
/// camera's projection (distortion included). A point behind the camera (depth <= 1 cm) or
/// outside [-0.5, size - 0.5] px counts as out.
bool AllInImage(const estimation::CameraModel& camera, const Eigen::Isometry3d& T_W_D,
                const std::vector<Eigen::Vector3d>& points_W);

/// The corners of every marker of a layout that locates frame F, in W (T_W_F the pose of F).
std::vector<Eigen::Vector3d> MarkerCornersInW(const estimation::MarkerLayout& layout,
                                              const Eigen::Isometry3d& T_W_F);

/// The rectangle that bounds a layout's marker corners in F's x-y plane (at their mean z_F), its
/// corners in W in RectFovCbf's order (x_min y_min, x_max y_min, x_min y_max, x_max y_max): the
/// layout's extent, which the rect_fov barrier protects. Empty for a layout without markers.
std::vector<Eigen::Vector3d> OuterCornersInW(const estimation::MarkerLayout& layout,
                                             const Eigen::Isometry3d& T_W_F);

/// Four points' image positions in the real camera, px, distortion included and not clipped
/// to the image (which spans [-0.5, size - 0.5]); NaN for a point behind the camera or more than
/// half an image beyond its border (where the distortion model means nothing).
using ImageCorners = std::array<Eigen::Vector2d, 4>;

/// The markers-in-view check of MissionResult::base_markers_out_s and target_markers_out_s:
/// the base's and the target's marker corners, fixed in W, against the real camera.
class MarkerVisibility {
 public:
  MarkerVisibility(const estimation::CameraModel& camera, const estimation::MarkerLayout& base,
                   const estimation::MarkerLayout& target, const World& world);

  /// False when the layout has no markers (nothing to check).
  bool has_base() const { return !base_W_.empty(); }
  bool has_target() const { return !target_W_.empty(); }
  bool BaseInImage(const Eigen::Isometry3d& T_W_D) const;
  bool TargetInImage(const Eigen::Isometry3d& T_W_D) const;
  /// Where the layout's outer corners (OuterCornersInW) image from T_W_D; all NaN for a layout
  /// without markers. The trajectory's image-plane columns (docs/rect_fov.md, "Figures").
  ImageCorners BaseOuterCornersPx(const Eigen::Isometry3d& T_W_D) const;
  ImageCorners TargetOuterCornersPx(const Eigen::Isometry3d& T_W_D) const;

 private:
  estimation::CameraModel camera_;
  std::vector<Eigen::Vector3d> base_W_, target_W_;
  std::vector<Eigen::Vector3d> base_outer_W_, target_outer_W_;
};

}  // namespace cbfnav::sim
