#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "cbfnav/core/filters/safety_filter.h"
#include "cbfnav/solvers/qp_solver_registry.h"

namespace cbfnav::core {

/// What a filter may need to be built; each filter reads what it uses.
struct SafetyFilterOptions {
  std::string backend = "analytic";           ///< QP backend id (see solvers::KnownQpSolverIds)
  solvers::SolverOptionMap backend_options;   ///< that backend's options
  std::string fallback_backend;               ///< asked when the backend fails; empty: none
};

/// The names of all registered safety filters, in registration order.
std::vector<std::string> KnownSafetyFilterNames();

/// Creates the filter registered as `name`. Throws std::invalid_argument for an unknown name (the
/// message lists the known ones) or options its backends reject.
std::unique_ptr<SafetyFilter> MakeSafetyFilter(std::string_view name,
                                               const SafetyFilterOptions& options = {});

}  // namespace cbfnav::core
