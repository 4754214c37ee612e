#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "cbfnav/core/barriers/barrier_function.h"
#include "cbfnav/config/parameter_map.h"

namespace cbfnav::core {

/// Makes one barrier from its parameters: reads them through `reader` (which names the barrier in
/// its errors), calls reader.RejectUnknownKeys(), and throws std::invalid_argument for a bad value.
using BarrierFactory =
    std::function<std::unique_ptr<BarrierFunction>(config::ParameterReader& reader)>;

/// The names of all registered barrier functions: the built-in ones in table order, then those
/// added by RegisterBarrier in the order they were added.
std::vector<std::string> KnownBarrierNames();

/// Creates the barrier registered as `name` from its parameters (units as in the barrier's
/// Params struct; angles in radians). Throws std::invalid_argument for an unknown name (the
/// message lists the known ones), an unknown parameter or a value out of range.
std::unique_ptr<BarrierFunction> MakeBarrier(std::string_view name,
                                             const config::ParameterMap& params = {});

/// Adds a barrier that is not in the built-in table (a program's or a test's own), so that a
/// mission file can name it. Thread-safe; throws std::invalid_argument for an empty name, a name
/// already known, or no factory.
void RegisterBarrier(std::string name, BarrierFactory factory);

}  // namespace cbfnav::core
