#pragma once

#include <string>

#include "cbfnav/sim/plant/quadrotor_params.h"
#include "cbfnav/sim/plant/world.h"
#include "cbfnav/sim/sensors/ideal_pose_sensor.h"
#include "cbfnav/sim/sensors/imu_sensor.h"
#include "cbfnav/sim/wind/dryden_wind.h"

namespace cbfnav::sim {

/// Everything the simulated world needs, as read from YAML (configs/plant/x500.yaml documents
/// every key). A section or key left out keeps the default of its struct.
struct SimConfig {
  QuadrotorParams plant;
  WorldParams world;
  WindParams wind;
  ImuParams imu;
  IdealPoseSensorParams pose_sensor;
};

/// Reads the sections plant, world, wind, imu and pose_sensor of a YAML document. Keys carry
/// their units (mass_kg, direction_deg: degrees only where the key says so). Throws
/// std::invalid_argument with the source, the key path, the value and what was expected, e.g.
/// "x500.yaml: plant.mass_kg = -2: expected a number in [0.05, 100]"; unknown keys are errors,
/// and so are unknown top-level sections unless ignore_other_sections (a mission file may hold
/// the sim sections beside its own).
SimConfig ParseSimConfig(const std::string& yaml_text, const std::string& source_name,
                         bool ignore_other_sections = false);

/// ParseSimConfig on a file's contents; a missing or unreadable file is an error naming it.
SimConfig LoadSimConfig(const std::string& path, bool ignore_other_sections = false);

}  // namespace cbfnav::sim
