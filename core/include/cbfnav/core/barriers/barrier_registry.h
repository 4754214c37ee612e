#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "cbfnav/core/barriers/barrier_function.h"
#include "cbfnav/core/common/parameter_map.h"

namespace cbfnav::core {

/// The names of all registered barrier functions, in registration order.
std::vector<std::string> KnownBarrierNames();

/// Creates the barrier registered as `name` from its parameters (units as in the barrier's
/// Params struct; angles in radians). Throws std::invalid_argument for an unknown name (the
/// message lists the known ones), an unknown parameter or a value out of range.
std::unique_ptr<BarrierFunction> MakeBarrier(std::string_view name,
                                             const ParameterMap& params = {});

}  // namespace cbfnav::core
