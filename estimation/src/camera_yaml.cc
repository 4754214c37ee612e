// Reading camera_info-style calibration files (ROS camera_calibration and OpenCV FileStorage).

#include <cmath>
#include <string>

#include "cbfnav/estimation/camera_model.h"
#include "cbfnav/estimation/config_error.h"
#include "yaml_checks.h"

namespace cbfnav::estimation {
namespace {

using internal::YamlReader;

std::vector<double> MatrixData(const YamlReader& r, const std::string& key) {
  const YAML::Node node = r.Required(key);
  if (!node.IsMap()) r.Fail(key, "expected a matrix {rows, cols, data}");
  std::vector<double> data = r.Numbers(node["data"], key + ".data");
  if (node["rows"].IsDefined() && node["cols"].IsDefined()) {
    const int rows = r.Integer(node["rows"], key + ".rows");
    const int cols = r.Integer(node["cols"], key + ".cols");
    if (rows * cols != static_cast<int>(data.size())) {
      r.Fail(key, "rows x cols = " + std::to_string(rows) + " x " + std::to_string(cols) +
                      " but data has " + std::to_string(data.size()) + " numbers");
    }
  }
  return data;
}

CameraIntrinsics ReadIntrinsics(const YamlReader& r,
                                std::optional<std::array<int, 2>> fallback_size_px) {
  CameraIntrinsics k;
  if (r.Has("image_width") || r.Has("image_height") || !fallback_size_px) {
    k.width_px = r.Integer(r.Required("image_width"), "image_width");
    k.height_px = r.Integer(r.Required("image_height"), "image_height");
  } else {
    k.width_px = (*fallback_size_px)[0];
    k.height_px = (*fallback_size_px)[1];
  }
  r.CheckRange(k.width_px, 16, 16384, "image_width", "an integer in [16, 16384] px");
  r.CheckRange(k.height_px, 16, 16384, "image_height", "an integer in [16, 16384] px");

  const std::vector<double> K = MatrixData(r, "camera_matrix");
  if (K.size() != 9) {
    r.Fail("camera_matrix.data",
           "has " + std::to_string(K.size()) + " numbers: expected 9 (3x3, row-major)");
  }
  k.fx_px = K[0];
  k.fy_px = K[4];
  k.cx_px = K[2];
  k.cy_px = K[5];
  r.CheckRange(k.fx_px, 1.0, 1e5, "camera_matrix.data[0] (fx)", "in [1, 1e5] px");
  r.CheckRange(k.fy_px, 1.0, 1e5, "camera_matrix.data[4] (fy)", "in [1, 1e5] px");
  r.CheckRange(k.cx_px, 0.0, k.width_px, "camera_matrix.data[2] (cx)",
               "inside the image, [0, image_width] px");
  r.CheckRange(k.cy_px, 0.0, k.height_px, "camera_matrix.data[5] (cy)",
               "inside the image, [0, image_height] px");
  r.CheckRange(K[1], 0.0, 0.0, "camera_matrix.data[1] (skew)", "0 (skew is not modelled)");
  r.CheckRange(K[3], 0.0, 0.0, "camera_matrix.data[3]", "0");
  r.CheckRange(K[6], 0.0, 0.0, "camera_matrix.data[6]", "0");
  r.CheckRange(K[7], 0.0, 0.0, "camera_matrix.data[7]", "0");
  r.CheckRange(K[8], 1.0, 1.0, "camera_matrix.data[8]", "1");

  // ROS writes 'distortion_model: plumb_bob' (the same five coefficients); others are refused.
  if (r.Has("distortion_model")) {
    const std::string model = r.String(r.root()["distortion_model"], "distortion_model");
    if (model != "plumb_bob" && model != "rational_polynomial") {
      r.Fail("distortion_model", "= '" + model + "': expected plumb_bob (OpenCV k1 k2 p1 p2 k3)");
    }
  }
  const std::vector<double> D = MatrixData(r, "distortion_coefficients");
  if (D.size() != 4 && D.size() != 5 && D.size() != 8) {
    r.Fail("distortion_coefficients.data",
           "has " + std::to_string(D.size()) + " numbers: expected 4, 5 or 8 (k1 k2 p1 p2 [k3])");
  }
  for (std::size_t i = 0; i < D.size(); ++i) {
    const std::string key = "distortion_coefficients.data[" + std::to_string(i) + "]";
    if (i < 5) {
      r.CheckRange(D[i], -100.0, 100.0, key, "in [-100, 100]");
      k.distortion[i] = D[i];
    } else {
      r.CheckRange(D[i], 0.0, 0.0, key, "0 (the rational model k4..k6 is not supported)");
    }
  }
  return k;
}

CameraMount ReadMount(const YamlReader& r) {
  CameraMount mount;
  if (!r.Has("mount")) return mount;
  const YAML::Node node = r.root()["mount"];
  if (!node.IsMap()) r.Fail("mount", "expected a map {p_D_C_m, R_D_Copt}");
  if (node["p_D_C_m"].IsDefined()) {
    mount.p_D_C = r.Vector3(node["p_D_C_m"], "mount.p_D_C_m");
    r.CheckRange(mount.p_D_C.norm(), 0.0, 2.0, "mount.p_D_C_m (norm)", "<= 2 m");
  }
  if (node["R_D_Copt"].IsDefined()) mount.R_D_Copt = r.Rotation(node["R_D_Copt"], "mount.R_D_Copt");
  return mount;
}

}  // namespace

CameraModel ParseCameraYaml(const std::string& yaml_text, const std::string& source,
                            std::optional<std::array<int, 2>> fallback_size_px) {
  const YAML::Node root = internal::ParseYamlText(yaml_text, source);
  if (!root.IsMap()) {
    throw ConfigError(source +
                      ": expected a camera calibration map (image_width, camera_matrix, "
                      "distortion_coefficients)");
  }
  const YamlReader reader(root, source);
  return CameraModel(ReadIntrinsics(reader, fallback_size_px), ReadMount(reader));
}

CameraModel LoadCameraYaml(const std::string& path,
                           std::optional<std::array<int, 2>> fallback_size_px) {
  return ParseCameraYaml(internal::ReadTextFile(path), path, fallback_size_px);
}

}  // namespace cbfnav::estimation
