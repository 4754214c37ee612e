#pragma once

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "cbfnav/sim/mission/mission_config.h"

namespace cbfnav::sim {

/// The folder of the shipped configs, which mission snippets' relative paths resolve against.
inline const std::string kConfigsDir = std::string(CBFNAV_SOURCE_DIR) + "/configs";

/// The error a mission-file snippet gives, in a scenario that senses with the ideal sensor
/// unless the snippet says otherwise; "no error" when it loads.
inline std::string MissionConfigError(const std::string& yaml) {
  try {
    ParseMissionScenario(
        yaml.find("sensing") == std::string::npos ? "sensing: ideal\n" + yaml : yaml, "test.yaml",
        kConfigsDir);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

/// setting1.yaml with `lines` added to its mission section, flown with ideal sensing and the
/// analytic backend.
inline MissionScenario Setting1With(const std::string& lines) {
  std::ifstream file(kConfigsDir + "/setting1.yaml");
  std::ostringstream buffer;
  buffer << file.rdbuf();
  std::string text = buffer.str();
  const std::string section = "\nmission:\n";
  const std::size_t mission = text.find(section);
  if (mission == std::string::npos) throw std::logic_error("setting1.yaml has no mission section");
  text.insert(mission + section.size(), lines);
  MissionScenario s = ParseMissionScenario(text, "setting1+test.yaml", kConfigsDir);
  s.sensing = Sensing::kIdeal;
  s.filter_options.backend = "analytic";
  return s;
}

}  // namespace cbfnav::sim
