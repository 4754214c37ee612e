#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>

namespace cbfnav::estimation {

/// Pinhole intrinsics with OpenCV's five-coefficient distortion (k1, k2, p1, p2, k3), in the
/// OpenCV optical frame Copt: x right, y down, z along the optical axis; pixel (0, 0) is the
/// centre of the top-left pixel.
struct CameraIntrinsics {
  int width_px = 640;
  int height_px = 400;
  double fx_px = 320.0;
  double fy_px = 320.0;
  double cx_px = 319.5;
  double cy_px = 199.5;
  std::array<double, 5> distortion{};  ///< k1, k2, p1, p2, k3 (OpenCV order)
};

/// Where the camera sits on the drone. The paper's camera frame C has the body's axes
/// (forward-right-down) and origin p_D^C (eq. body_camera); the optical frame Copt shares C's
/// origin and is rotated by R_D_Copt. Default: down-facing, image top = forward, so
/// x_Copt = y_D (right), y_Copt = -x_D (aft), z_Copt = z_D (down).
struct CameraMount {
  Eigen::Vector3d p_D_C{-0.1, 0.0, 0.1};  ///< camera origin in D, m (paper: p_D^C)
  Eigen::Matrix3d R_D_Copt = (Eigen::Matrix3d() << 0, -1, 0, 1, 0, 0, 0, 0, 1).finished();

  /// Pose of the optical frame in the body frame, T_D_Copt.
  Eigen::Isometry3d T_D_Copt() const;
};

/// Pixel of a point given in Copt (no visibility check): eq. of OpenCV's projectPoints. Templated
/// so the Ceres residual and the double-precision path share one implementation.
template <typename T>
void ProjectToPixel(const CameraIntrinsics& k, const T* p_Copt, T* uv_px) {
  const T x = p_Copt[0] / p_Copt[2];
  const T y = p_Copt[1] / p_Copt[2];
  const auto& d = k.distortion;
  const T r2 = x * x + y * y;
  const T radial = T(1.0) + r2 * (T(d[0]) + r2 * (T(d[1]) + r2 * T(d[4])));
  const T xd = x * radial + T(2.0 * d[2]) * x * y + T(d[3]) * (r2 + T(2.0) * x * x);
  const T yd = y * radial + T(d[2]) * (r2 + T(2.0) * y * y) + T(2.0 * d[3]) * x * y;
  uv_px[0] = T(k.fx_px) * xd + T(k.cx_px);
  uv_px[1] = T(k.fy_px) * yd + T(k.cy_px);
}

/// The camera: intrinsics plus mounting. Immutable after construction.
class CameraModel {
 public:
  CameraModel() = default;
  CameraModel(const CameraIntrinsics& intrinsics, const CameraMount& mount);

  /// The D455-like default: 90 x 64 degree field of view (fx = fy = width / 2), the colour
  /// sensor's mild distortion, the paper's mount. Sizes 1280x800 (native) or 640x400 (binned).
  static CameraModel D455Default(int width_px = 640, int height_px = 400);

  const CameraIntrinsics& intrinsics() const { return intrinsics_; }
  const CameraMount& mount() const { return mount_; }

  /// Pixel of p_Copt, or nullopt when behind the camera (z <= 1 cm) or outside the image.
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p_Copt) const;
  /// Pixel of p_Copt without the image-bounds check (still nullopt behind the camera).
  std::optional<Eigen::Vector2d> ProjectUnbounded(const Eigen::Vector3d& p_Copt) const;
  /// Normalized ray [x, y, 1] in Copt through pixel uv (iterative inverse of the distortion).
  Eigen::Vector3d Unproject(const Eigen::Vector2d& uv_px) const;

  /// Horizontal and vertical field of view through the principal point, rad (no distortion).
  double HorizontalFovRad() const;
  double VerticalFovRad() const;

 private:
  CameraIntrinsics intrinsics_{};
  CameraMount mount_{};
};

/// Reads an OpenCV / ROS camera_info-style YAML: image_width, image_height, camera_matrix
/// {rows: 3, cols: 3, data: [9]}, distortion_coefficients {rows, cols, data: [4, 5 or 8; only
/// the first five are used, the rest must be 0]}, and the optional cbfnav mount
/// {p_D_C_m: [3], R_D_Copt: [[3],[3],[3]]} (default: the paper's, see CameraMount). OpenCV
/// FileStorage files (%YAML:1.0 header, !!opencv-matrix tags) are accepted too.
/// OpenCV's own calibration files may lack image_width / image_height: then fallback_size_px
/// (e.g. the image's size) is used, and without one that is an error.
/// Throws ConfigError naming the key, the value and the expected range.
CameraModel LoadCameraYaml(const std::string& path,
                           std::optional<std::array<int, 2>> fallback_size_px = std::nullopt);

/// The same from a YAML text (source names the text in error messages).
CameraModel ParseCameraYaml(const std::string& yaml_text, const std::string& source,
                            std::optional<std::array<int, 2>> fallback_size_px = std::nullopt);

}  // namespace cbfnav::estimation
