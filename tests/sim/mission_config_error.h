#pragma once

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

}  // namespace cbfnav::sim
