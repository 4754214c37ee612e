// Reading marker layouts (configs/layouts/*.yaml).

#include <cmath>
#include <numbers>
#include <set>

#include "cbfnav/estimation/config_error.h"
#include "cbfnav/estimation/marker_detector.h"
#include "cbfnav/estimation/marker_layout.h"
#include "yaml_checks.h"

namespace cbfnav::estimation {
namespace {

using internal::YamlReader;

Eigen::Isometry3d ReadPose(const YamlReader& r, const YAML::Node& node, const std::string& key,
                           const std::string& rotation_key, const std::string& position_key) {
  if (!node.IsMap()) r.Fail(key, "expected a map {" + rotation_key + ", " + position_key + "}");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (node[rotation_key].IsDefined()) {
    T.linear() = r.Rotation(node[rotation_key], key + "." + rotation_key);
  }
  T.translation() = r.Vector3(node[position_key], key + "." + position_key);
  return T;
}

MarkerPlacement ReadMarker(const YamlReader& r, const YAML::Node& node, const std::string& key,
                           int dictionary_size) {
  if (!node.IsMap()) r.Fail(key, "expected a map {id, p_L_A_m, yaw_deg | R_L_A}");
  MarkerPlacement m;
  m.id = r.Integer(node["id"], key + ".id");
  r.CheckRange(m.id, 0, dictionary_size - 1, key + ".id",
               "an id of the dictionary, [0, " + std::to_string(dictionary_size - 1) + "]");
  m.T_L_A.translation() = r.Vector3(node["p_L_A_m"], key + ".p_L_A_m");
  if (node["R_L_A"].IsDefined() && node["yaw_deg"].IsDefined()) {
    r.Fail(key, "give either yaw_deg or R_L_A, not both");
  }
  if (node["R_L_A"].IsDefined()) {
    m.T_L_A.linear() = r.Rotation(node["R_L_A"], key + ".R_L_A");
  } else if (node["yaw_deg"].IsDefined()) {
    const double yaw_deg = r.Number(node["yaw_deg"], key + ".yaw_deg");
    r.CheckRange(yaw_deg, -360.0, 360.0, key + ".yaw_deg", "in [-360, 360] degrees");
    m.T_L_A.linear() =
        Eigen::AngleAxisd(yaw_deg * std::numbers::pi / 180.0, Eigen::Vector3d::UnitZ())
            .toRotationMatrix();
  }
  return m;
}

}  // namespace

MarkerLayout ParseLayoutYaml(const std::string& yaml_text, const std::string& source) {
  const YAML::Node root = internal::ParseYamlText(yaml_text, source);
  if (!root.IsMap()) {
    throw ConfigError(source +
                      ": expected a layout map (name, frame, dictionary, marker_size_m, "
                      "frame_in_layout, markers)");
  }
  const YamlReader r(root, source);
  MarkerLayout layout;
  layout.name = r.String(r.Required("name"), "name");
  layout.frame = r.String(r.Required("frame"), "frame");
  layout.dictionary = r.String(r.Required("dictionary"), "dictionary");
  if (!IsKnownDictionary(layout.dictionary)) {
    r.Fail("dictionary", "= '" + layout.dictionary +
                             "': expected an OpenCV predefined dictionary, e.g. DICT_6X6_250, "
                             "DICT_4X4_250, DICT_ARUCO_ORIGINAL, DICT_APRILTAG_36h11");
  }
  layout.marker_size_m = r.Number(r.Required("marker_size_m"), "marker_size_m");
  r.CheckRange(layout.marker_size_m, 0.005, 5.0, "marker_size_m", "in [0.005, 5] m");
  if (r.Has("frame_in_layout")) {
    layout.T_L_F = ReadPose(r, root["frame_in_layout"], "frame_in_layout", "R_L_F", "p_L_F_m");
  }

  const YAML::Node markers = r.Required("markers");
  if (!markers.IsSequence() || markers.size() == 0) {
    r.Fail("markers", "expected a non-empty list of {id, p_L_A_m, yaw_deg}");
  }
  const int dictionary_size = DictionarySize(layout.dictionary);
  std::set<int> ids;
  for (std::size_t i = 0; i < markers.size(); ++i) {
    const std::string key = "markers[" + std::to_string(i) + "]";
    MarkerPlacement m = ReadMarker(r, markers[i], key, dictionary_size);
    if (!ids.insert(m.id).second) r.Fail(key + ".id", "= " + std::to_string(m.id) + ": duplicate");
    layout.markers.push_back(m);
  }
  // Two markers closer than one side overlap: almost surely a typo in a position.
  for (std::size_t i = 0; i < layout.markers.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      const double d =
          (layout.markers[i].T_L_A.translation() - layout.markers[j].T_L_A.translation()).norm();
      if (d < layout.marker_size_m) {
        r.Fail("markers[" + std::to_string(i) + "].p_L_A_m",
               "is " + std::to_string(d) + " m from markers[" + std::to_string(j) +
                   "]: expected >= marker_size_m (markers would overlap)");
      }
    }
  }
  return layout;
}

MarkerLayout LoadLayoutYaml(const std::string& path) {
  return ParseLayoutYaml(internal::ReadTextFile(path), path);
}

}  // namespace cbfnav::estimation
