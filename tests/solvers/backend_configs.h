#pragma once

// The backend configurations the parameterized solver tests run against.

#include <ostream>
#include <string>
#include <vector>

#include "cbfnav/solvers/qp_solver_registry.h"

namespace cbfnav::solvers::testing {

struct BackendConfig {
  std::string label;  ///< test-name part: letters, digits and underscores
  std::string id;
  SolverOptionMap options;
  double tolerance = 1e-6;  ///< how close to the known optimum its answers must be
  bool handles_multiple_rows = true;
  /// Whether it reports kInfeasible for rows that are only jointly infeasible (NLopt cannot).
  bool certifies_joint_infeasibility = true;
  /// Whether it solves a row at exactly its sup over the box (a feasible set without interior)
  /// without help; NLopt's SLSQP and AUGLAG may fail there (never with a wrong answer), which is
  /// why CbfQpFilter pins such rows' coordinates before any backend sees them.
  bool solves_without_interior = true;
};

/// Every registered backend with its default options (but a generous wall-time limit), from
/// KnownQpSolverIds().
std::vector<BackendConfig> DefaultBackends();

/// NLopt with its other algorithms (the default, LD_SLSQP, is in DefaultBackends()).
std::vector<BackendConfig> NloptAlgorithmVariants();

inline void PrintTo(const BackendConfig& config, std::ostream* os) { *os << config.label; }

}  // namespace cbfnav::solvers::testing
