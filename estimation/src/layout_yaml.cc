// Reading marker layouts (configs/layouts/*.yaml).

#include <cmath>
#include <set>

#include "cbfnav/estimation/config_error.h"
#include "cbfnav/estimation/marker_detector.h"
#include "cbfnav/estimation/marker_layout.h"
#include "cbfnav/config/yaml_fields.h"

namespace cbfnav::estimation {
namespace {

using config::YamlFields;

Eigen::Vector3d Position(YamlFields& f, const char* key) {
  f.Require(key);
  std::vector<double> p;
  f.Numbers(key, &p, 3, "([x, y, z])");
  return {p[0], p[1], p[2]};
}

Eigen::Isometry3d ReadPose(YamlFields f, const char* rotation_key, const char* position_key) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  f.Rotation(rotation_key, &R);
  T.linear() = R;
  T.translation() = Position(f, position_key);
  return T;
}

MarkerPlacement ReadMarker(YamlFields f, int dictionary_size) {
  MarkerPlacement m;
  f.Require("id");
  f.Integer("id", &m.id);
  f.CheckRange("id", m.id, 0, dictionary_size - 1,
               "an id of the dictionary, [0, " + std::to_string(dictionary_size - 1) + "]");
  m.T_L_A.translation() = Position(f, "p_L_A_m");
  const bool has_rotation = f.Has("R_L_A");
  const bool has_yaw = f.Has("yaw_deg");
  if (has_rotation && has_yaw) f.Problem("", "give either yaw_deg or R_L_A, not both");
  if (has_rotation) {
    Eigen::Matrix3d R;
    f.Rotation("R_L_A", &R);
    m.T_L_A.linear() = R;
  } else if (has_yaw) {
    double yaw_rad = 0.0;
    f.Degrees("yaw_deg", &yaw_rad, -360.0, 360.0);
    m.T_L_A.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  }
  return m;
}

}  // namespace

MarkerLayout ParseLayoutYaml(const std::string& yaml_text, const std::string& source) {
  const YAML::Node root = config::ParseYaml(yaml_text, source);
  if (!root.IsMap()) {
    throw ConfigError(source +
                      ": expected a layout map (name, frame, dictionary, marker_size_m, "
                      "frame_in_layout, markers)");
  }
  YamlFields r(root, "", source);
  MarkerLayout layout;
  for (const char* key : {"name", "frame", "dictionary", "marker_size_m", "markers"}) {
    r.Require(key);
  }
  r.String("name", &layout.name);
  r.String("frame", &layout.frame);
  r.String("dictionary", &layout.dictionary);
  if (!IsKnownDictionary(layout.dictionary)) {
    r.Fail("dictionary", YAML::Node(layout.dictionary),
           "an OpenCV predefined dictionary, e.g. DICT_6X6_250, DICT_4X4_250, "
           "DICT_ARUCO_ORIGINAL, DICT_APRILTAG_36h11");
  }
  r.FiniteNumber("marker_size_m", &layout.marker_size_m);
  r.CheckRange("marker_size_m", layout.marker_size_m, 0.005, 5.0, "in [0.005, 5] m");
  if (r.Has("frame_in_layout")) {
    layout.T_L_F = ReadPose(r.Map("frame_in_layout"), "R_L_F", "p_L_F_m");
  }

  const std::size_t count = r.ListSize("markers", "a non-empty list of {id, p_L_A_m, yaw_deg}");
  if (count == 0) r.Problem("markers", "expected a non-empty list of {id, p_L_A_m, yaw_deg}");
  const int dictionary_size = DictionarySize(layout.dictionary);
  std::set<int> ids;
  for (std::size_t i = 0; i < count; ++i) {
    YamlFields marker = r.Item("markers", i);
    MarkerPlacement m = ReadMarker(marker, dictionary_size);
    if (!ids.insert(m.id).second) {
      marker.Fail("id", YAML::Node(m.id), "an id no other marker has (a duplicate)");
    }
    layout.markers.push_back(m);
  }
  // Two markers closer than one side overlap: almost surely a typo in a position.
  for (std::size_t i = 0; i < layout.markers.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      const double d =
          (layout.markers[i].T_L_A.translation() - layout.markers[j].T_L_A.translation()).norm();
      if (d < layout.marker_size_m) {
        r.Problem("markers[" + std::to_string(i) + "].p_L_A_m",
                  "is " + std::to_string(d) + " m from markers[" + std::to_string(j) +
                      "]: expected >= marker_size_m (markers would overlap)");
      }
    }
  }
  return layout;
}

MarkerLayout LoadLayoutYaml(const std::string& path) {
  return ParseLayoutYaml(config::ReadTextFile(path, "the file"), path);
}

}  // namespace cbfnav::estimation
