// Reading camera_info-style calibration files (ROS camera_calibration and OpenCV FileStorage).

#include <cmath>
#include <string>

#include "cbfnav/estimation/camera_model.h"
#include "cbfnav/estimation/config_error.h"
#include "cbfnav/config/yaml_fields.h"

namespace cbfnav::estimation {
namespace {

using config::YamlFields;

// A camera_info matrix {rows, cols, data}: its data, checked against rows x cols when both are
// given (OpenCV FileStorage and ROS write them; a hand-written file may not).
std::vector<double> MatrixData(YamlFields& top, const char* key) {
  top.Require(key);
  YamlFields matrix = top.Map(key);
  matrix.Require("data");
  std::vector<double> data;
  matrix.Numbers("data", &data);
  if (matrix.Has("rows") && matrix.Has("cols")) {
    int rows = 0;
    int cols = 0;
    matrix.Integer("rows", &rows);
    matrix.Integer("cols", &cols);
    if (rows * cols != static_cast<int>(data.size())) {
      top.Problem(key, "rows x cols = " + std::to_string(rows) + " x " + std::to_string(cols) +
                           " but data has " + std::to_string(data.size()) + " numbers");
    }
  }
  return data;
}

CameraIntrinsics ReadIntrinsics(YamlFields& r, std::optional<std::array<int, 2>> fallback_size_px) {
  CameraIntrinsics k;
  if (r.Has("image_width") || r.Has("image_height") || !fallback_size_px) {
    r.Require("image_width");
    r.Require("image_height");
    r.Integer("image_width", &k.width_px);
    r.Integer("image_height", &k.height_px);
  } else {
    k.width_px = (*fallback_size_px)[0];
    k.height_px = (*fallback_size_px)[1];
  }
  r.CheckRange("image_width", k.width_px, 16, 16384, "an integer in [16, 16384] px");
  r.CheckRange("image_height", k.height_px, 16, 16384, "an integer in [16, 16384] px");

  const std::vector<double> K = MatrixData(r, "camera_matrix");
  if (K.size() != 9) {
    r.Problem("camera_matrix.data",
              "has " + std::to_string(K.size()) + " numbers: expected 9 (3x3, row-major)");
  }
  k.fx_px = K[0];
  k.fy_px = K[4];
  k.cx_px = K[2];
  k.cy_px = K[5];
  r.CheckRange("camera_matrix.data[0] (fx)", k.fx_px, 1.0, 1e5, "in [1, 1e5] px");
  r.CheckRange("camera_matrix.data[4] (fy)", k.fy_px, 1.0, 1e5, "in [1, 1e5] px");
  r.CheckRange("camera_matrix.data[2] (cx)", k.cx_px, 0.0, k.width_px,
               "inside the image, [0, image_width] px");
  r.CheckRange("camera_matrix.data[5] (cy)", k.cy_px, 0.0, k.height_px,
               "inside the image, [0, image_height] px");
  r.CheckRange("camera_matrix.data[1] (skew)", K[1], 0.0, 0.0, "0 (skew is not modelled)");
  r.CheckRange("camera_matrix.data[3]", K[3], 0.0, 0.0, "0");
  r.CheckRange("camera_matrix.data[6]", K[6], 0.0, 0.0, "0");
  r.CheckRange("camera_matrix.data[7]", K[7], 0.0, 0.0, "0");
  r.CheckRange("camera_matrix.data[8]", K[8], 1.0, 1.0, "1");

  // ROS writes 'distortion_model: plumb_bob' (the same five coefficients); others are refused.
  std::string model = "plumb_bob";
  r.OneOf("distortion_model", &model, {"plumb_bob", "rational_polynomial"});
  const std::vector<double> D = MatrixData(r, "distortion_coefficients");
  if (D.size() != 4 && D.size() != 5 && D.size() != 8) {
    r.Problem("distortion_coefficients.data",
              "has " + std::to_string(D.size()) +
                  " numbers: expected 4, 5 or 8 (k1 k2 p1 p2 [k3])");
  }
  for (std::size_t i = 0; i < D.size(); ++i) {
    const std::string key = "distortion_coefficients.data[" + std::to_string(i) + "]";
    if (i < 5) {
      r.CheckRange(key, D[i], -100.0, 100.0, "in [-100, 100]");
      k.distortion[i] = D[i];
    } else {
      r.CheckRange(key, D[i], 0.0, 0.0, "0 (the rational model k4..k6 is not supported)");
    }
  }
  return k;
}

CameraMount ReadMount(YamlFields& r) {
  CameraMount mount;
  if (!r.Has("mount")) return mount;
  YamlFields m = r.Map("mount");
  if (m.Has("p_D_C_m")) {
    std::vector<double> p;
    m.Numbers("p_D_C_m", &p, 3, "([x, y, z])");
    mount.p_D_C = Eigen::Vector3d(p[0], p[1], p[2]);
    m.CheckRange("p_D_C_m (norm)", mount.p_D_C.norm(), 0.0, 2.0, "<= 2 m");
  }
  m.Rotation("R_D_Copt", &mount.R_D_Copt);
  return mount;
}

}  // namespace

CameraModel ParseCameraYaml(const std::string& yaml_text, const std::string& source,
                            std::optional<std::array<int, 2>> fallback_size_px) {
  const YAML::Node root = config::ParseYaml(yaml_text, source);
  if (!root.IsMap()) {
    throw ConfigError(source +
                      ": expected a camera calibration map (image_width, camera_matrix, "
                      "distortion_coefficients)");
  }
  // A calibration file that ROS or OpenCV wrote carries keys not read here
  // (rectification_matrix, projection_matrix, camera_name): they are tolerated, not rejected.
  YamlFields reader(root, "", source);
  return CameraModel(ReadIntrinsics(reader, fallback_size_px), ReadMount(reader));
}

CameraModel LoadCameraYaml(const std::string& path,
                           std::optional<std::array<int, 2>> fallback_size_px) {
  return ParseCameraYaml(config::ReadTextFile(path, "the file"), path, fallback_size_px);
}

}  // namespace cbfnav::estimation
