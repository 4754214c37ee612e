#pragma once

#include "cbfnav/config/yaml_fields.h"
#include "cbfnav/sim/faults/fault_spec.h"

namespace cbfnav::sim {

/// Reads the `faults:` section of a mission config (an absent or null section leaves *spec as it
/// is) and validates it. Throws config::ConfigError "<source>: faults.<key> = <value>: expected
/// <what>" for an unknown key, a value of the wrong type or out of range.
void ReadFaults(config::YamlFields faults, FaultSpec* spec);

}  // namespace cbfnav::sim
