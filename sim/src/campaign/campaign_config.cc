#include "cbfnav/sim/campaign/campaign_spec.h"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "cbfnav/sim/mission/mission_config.h"
#include "cbfnav/config/yaml_fields.h"

namespace cbfnav::sim {
namespace {

void ReadRange(config::YamlFields& f, const char* key, Range* r) {
  Eigen::Vector2d v(r->min, r->max);
  f.Vector(key, v);
  *r = {v.x(), v.y()};
}

void ReadRangeDegrees(config::YamlFields& f, const char* key, Range* r) {
  Eigen::Vector2d v(r->min, r->max);
  f.VectorDegrees(key, v);
  *r = {v.x(), v.y()};
}

// An absent key leaves the range unset (the mission's value).
void ReadOptionalRange(config::YamlFields& f, const YAML::Node& section, const char* key,
                       std::optional<Range>* r, bool degrees = false) {
  // An absent section is an invalid node, whose IsMap() throws: test it first.
  if (!section || !section.IsMap() || !section[key]) return;
  Range range;
  degrees ? ReadRangeDegrees(f, key, &range) : ReadRange(f, key, &range);
  *r = range;
}

}  // namespace

CampaignConfig LoadCampaignConfig(const std::string& path) {
  const YAML::Node root = config::ParseYaml(config::ReadTextFile(path, "the campaign file"), path);
  if (root.IsMap() && root["mission"] && !root["mission"].IsScalar()) {
    throw std::invalid_argument(path + ": mission: expected the path of a mission file (a "
                                "campaign file names its mission; docs/montecarlo.md)");
  }
  CampaignConfig config;
  config::YamlFields top(root, "", path);
  std::string mission;
  top.String("mission", &mission);
  if (mission.empty()) throw std::invalid_argument(path + ": mission: expected a mission file");
  const std::filesystem::path mission_path =
      std::filesystem::path(mission).is_absolute()
          ? std::filesystem::path(mission)
          : std::filesystem::path(path).parent_path() / mission;
  config.mission_path = mission_path.lexically_normal().string();
  config.base = LoadMissionScenario(config.mission_path);
  std::string sensing = config.base.sensing == Sensing::kCamera ? "camera" : "ideal";
  top.OneOf("sensing", &sensing, {"camera", "ideal"});
  config.base.sensing = sensing == "camera" ? Sensing::kCamera : Sensing::kIdeal;

  CampaignSpec& spec = config.spec;
  config::YamlFields f = top.Map("campaign");
  double runs = spec.runs;
  f.Number("runs", &runs);
  if (runs != std::floor(runs) || runs < 1 || runs > 1e7) {
    throw std::invalid_argument(path + ": campaign.runs = " + std::to_string(runs) +
                                ": expected a whole number in [1, 1e7]");
  }
  spec.runs = static_cast<int>(runs);
  f.Seed("seed", &spec.seed);
  ReadRange(f, "wind_speed_mps", &spec.wind_speed_mps);
  ReadRangeDegrees(f, "wind_direction_deg", &spec.wind_direction_rad);
  f.Bool("turbulence", &spec.turbulence);
  ReadRange(f, "mass_scale", &spec.mass_scale);
  ReadRange(f, "inertia_scale", &spec.inertia_scale);
  ReadRange(f, "drag_scale", &spec.drag_scale);
  ReadRange(f, "noise_sigma_dn", &spec.noise_sigma_dn);
  ReadRange(f, "latency_s", &spec.latency_s);
  const YAML::Node section = static_cast<const YAML::Node&>(root)["campaign"];  // no insertion
  ReadOptionalRange(f, section, "exposure_s", &spec.exposure_s);
  ReadOptionalRange(f, section, "optics_blur_px", &spec.optics_blur_px);
  ReadRange(f, "focal_length_error", &spec.focal_length_error);
  ReadRange(f, "principal_point_offset_px", &spec.principal_point_offset_px);
  ReadRange(f, "camera_position_error_m", &spec.camera_position_error_m);
  ReadRangeDegrees(f, "camera_rotation_error_deg", &spec.camera_rotation_error_rad);
  ReadOptionalRange(f, section, "frame_drop_probability", &spec.frame_drop_probability);
  f.Number("target_offset_m", &spec.target_offset_m);
  f.Degrees("target_yaw_offset_deg", &spec.target_yaw_offset_rad, 0.0, 180.0);
  ReadOptionalRange(f, section, "target_distance_m", &spec.target_distance_m);
  ReadOptionalRange(f, section, "target_bearing_deg", &spec.target_bearing_rad, true);
  f.Degrees("apriori_direction_error_deg", &spec.apriori_direction_error_rad, 0.0, 45.0);
  ReadOptionalRange(f, section, "landing_gust_peak_mps", &spec.landing_gust_peak_mps);
  ReadRange(f, "landing_gust_duration_s", &spec.landing_gust_duration_s);
  ReadRange(f, "landing_gust_delay_s", &spec.landing_gust_delay_s);
  f.Number("start_offset_m", &spec.start_offset_m);
  f.Number("max_time_s", &spec.max_time_s);
  f.Number("landing_tolerance_m", &spec.landing_tolerance_m);
  f.Number("barrier_margin", &spec.barrier_margin);
  f.Number("altitude_tolerance_m", &spec.altitude_tolerance_m);
  f.RejectUnknownKeys();
  f.Check(spec.Validate());
  f.Check(spec.ValidateFor(config.base));
  top.RejectUnknownKeys();
  return config;
}

}  // namespace cbfnav::sim
