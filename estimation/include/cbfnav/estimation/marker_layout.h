#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

namespace cbfnav::estimation {

/// Marker frames. The marker frame A of this project is z-down like every robot frame:
/// origin at the marker's centre, x along the printed marker's top edge to the right, y toward
/// its bottom edge, z into the surface. OpenCV's marker frame M (x right, y up, z out of the
/// marker) is A turned half a revolution about x: R_A_M = diag(1, -1, -1).
/// Corner k of a detection (OpenCV order: top-left, top-right, bottom-right, bottom-left, as
/// printed) is at MarkerCornerInA(k) = (-s/2, -s/2), (s/2, -s/2), (s/2, s/2), (-s/2, s/2).
Eigen::Vector3d MarkerCornerInA(int corner, double marker_size_m);
/// R_A_M = diag(1, -1, -1): OpenCV's marker frame M in the project's marker frame A.
Eigen::Matrix3d R_A_M();

/// One marker of a layout: its id and the pose of its frame A in the layout frame L.
struct MarkerPlacement {
  int id = 0;
  Eigen::Isometry3d T_L_A = Eigen::Isometry3d::Identity();
};

/// A set of markers rigidly attached to one robot frame F (the base W or the target T): a
/// dictionary, one marker size, and each marker's pose in the layout frame L, plus the pose of
/// F in L (the paper's T_6^W for the base array and T_4^T for the target marker, read as
/// "the frame F expressed in L"). The 3x3 base array and the single target marker are two
/// instances of this, loaded from configs/layouts/*.yaml.
struct MarkerLayout {
  std::string name;                         ///< e.g. "base"; used in messages and output
  std::string frame = "W";                  ///< the robot frame F this layout locates: W, T, ...
  std::string dictionary = "DICT_6X6_250";  ///< an OpenCV predefined dictionary name
  double marker_size_m = 0.13;              ///< black square's side, m
  Eigen::Isometry3d T_L_F = Eigen::Isometry3d::Identity();  ///< F in L (paper's T_6^W)
  std::vector<MarkerPlacement> markers;

  /// The placement of marker `id`, or nullptr when the id is not in the layout.
  const MarkerPlacement* Find(int id) const;
  /// Pose of a marker's frame A in F: T_F_A = T_L_F^-1 T_L_A.
  Eigen::Isometry3d T_F_A(const MarkerPlacement& marker) const;
  /// The four corners of a marker in F, in OpenCV's detection order, m.
  std::array<Eigen::Vector3d, 4> CornersInF(const MarkerPlacement& marker) const;
  /// True when every marker lies in L's z = 0 plane with A's z along L's z (a flat pad).
  bool IsFlat() const;
};

/// Reads a layout YAML (see configs/layouts/base_array.yaml for the format):
///   name, frame, dictionary, marker_size_m, frame_in_layout {R_L_F, p_L_F_m},
///   markers: [{id, p_L_A_m: [x, y, z], yaw_deg (about z_L) | R_L_A: 3x3}].
/// Throws ConfigError naming the key, the value and the expected range (unknown dictionary,
/// id outside the dictionary, duplicate id, markers overlapping, ...).
MarkerLayout LoadLayoutYaml(const std::string& path);
MarkerLayout ParseLayoutYaml(const std::string& yaml_text, const std::string& source);

}  // namespace cbfnav::estimation
