#pragma once

// The paper's scene (setting 1) for the estimation tests: the base array at W, the target
// marker at p_W^T1 = [1.1, -0.1, -0.07] m with R_W^T1, the default 640x400 camera.

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "cbfnav/estimation/camera_model.h"
#include "cbfnav/estimation/marker_layout.h"

namespace cbfnav::estimation::testing {

inline std::string Config(const std::string& relative) {
  return std::string(CBFNAV_SOURCE_DIR) + "/" + relative;
}

inline MarkerLayout BaseLayout() {
  return LoadLayoutYaml(Config("configs/layouts/base_array.yaml"));
}
inline MarkerLayout TargetLayout() {
  return LoadLayoutYaml(Config("configs/layouts/target_marker.yaml"));
}
inline CameraModel DefaultCamera() {
  return LoadCameraYaml(Config("configs/camera/d455_640x400.yaml"));
}

inline Eigen::Isometry3d T_W_T1() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 0, 1, 0, -1, 0, 0, 0, 0, 1;
  T.translation() << 1.1, -0.1, -0.07;
  return T;
}

/// The message of the ConfigError that parse(text) throws, or "(no error)".
template <typename Parse>
std::string ConfigErrorOf(Parse parse, const std::string& text) {
  try {
    parse(text);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

/// `s` with the first `from` replaced by `to` (to break a valid config one key at a time).
inline std::string Replace(std::string s, const std::string& from, const std::string& to) {
  s.replace(s.find(from), from.size(), to);
  return s;
}

inline double Deg(double degrees) { return degrees * std::numbers::pi / 180.0; }

/// Body pose whose camera origin is at p_W_C, with yaw and a tilt about a horizontal axis.
inline Eigen::Isometry3d BodyPoseWithCameraAt(const Eigen::Vector3d& p_W_C, double yaw_rad,
                                              double tilt_rad = 0.0, double tilt_axis_rad = 0.0,
                                              const CameraMount& mount = {}) {
  Eigen::Isometry3d T_W_D = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d axis(std::cos(tilt_axis_rad), std::sin(tilt_axis_rad), 0.0);
  T_W_D.linear() =
      (Eigen::AngleAxisd(tilt_rad, axis) * Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()))
          .toRotationMatrix();
  T_W_D.translation() = p_W_C - T_W_D.linear() * mount.p_D_C;
  return T_W_D;
}

}  // namespace cbfnav::estimation::testing
