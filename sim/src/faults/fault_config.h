#pragma once

#include <string>

#include <yaml-cpp/yaml.h>

#include "cbfnav/sim/faults/fault_spec.h"

namespace cbfnav::sim {

/// Reads the `faults:` section of a mission config (an absent or null node leaves *spec as it
/// is) and validates it. Throws std::invalid_argument "<source>: faults.<key> = <value>: expected
/// <what>" for an unknown key, a value of the wrong type or out of range.
void ReadFaults(const YAML::Node& node, const std::string& source, FaultSpec* spec);

}  // namespace cbfnav::sim
