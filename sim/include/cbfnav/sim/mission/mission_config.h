#pragma once

#include <string>

#include "cbfnav/sim/mission/mission_simulation.h"

namespace cbfnav::sim {

/// Reads a mission file (configs/setting1.yaml; docs/config.md documents every key): the sim
/// sections (plant, world, wind, imu, pose_sensor) and the mission's own (mission, controller,
/// autopilot, navigation, filter, sensing, camera, start, run). Paths inside it are relative to
/// the file's folder. Throws std::invalid_argument naming the file, the key path, the value and
/// what was expected; unknown keys and sections are errors.
MissionScenario LoadMissionScenario(const std::string& path);

/// The same from text; `base_dir` resolves relative paths.
MissionScenario ParseMissionScenario(const std::string& yaml_text, const std::string& source,
                                     const std::string& base_dir);

}  // namespace cbfnav::sim
