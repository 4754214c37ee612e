#pragma once

// The paper's scene for the camera benchmarks: config paths, the target at p_W^T1 with R_W^T1,
// and the views of the base array (estimation_benchmark, detector_comparison_benchmark).

#include <Eigen/Geometry>
#include <string>

namespace cbfnav::bench {

inline std::string Config(const std::string& relative) {
  return std::string(CBFNAV_SOURCE_DIR) + "/" + relative;
}

inline Eigen::Isometry3d T_W_T1() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 0, 1, 0, -1, 0, 0, 0, 0, 1;
  T.translation() << 1.1, -0.1, -0.07;
  return T;
}

/// Body pose with the camera about `height_m` above the base array's centre, turned and tilted
/// by view k; `step` > 0 moves it back along `step` frames of a ~1 m/s, ~20 deg/s motion.
inline Eigen::Isometry3d View(double height_m, int k, double step = 0.0) {
  Eigen::Isometry3d T_W_D = Eigen::Isometry3d::Identity();
  T_W_D.linear() = (Eigen::AngleAxisd(0.05 * k + 0.01 * step, Eigen::Vector3d::UnitX()) *
                    Eigen::AngleAxisd(0.4 * k + 0.01 * step, Eigen::Vector3d::UnitZ()))
                       .toRotationMatrix();
  T_W_D.translation() =
      Eigen::Vector3d(0.01 * k + 0.033 * step, -0.02 * k, -height_m - 0.1 + 0.01 * step);
  return T_W_D;
}

}  // namespace cbfnav::bench
