#pragma once

#include <string>
#include <string_view>

#include <Eigen/Core>

namespace cbfnav::solvers {

/// How a solve ended. Every backend maps each of its own codes onto one of these explicitly.
enum class QpStatus {
  kNotSolved,       ///< the default: no solve has been attempted
  kSolved,          ///< optimal: feasibility (and, for iterative backends, KKT) re-checked
  kInfeasible,      ///< no u satisfies A u >= b within the box
  kIterationLimit,  ///< stopped at the iteration or time limit
  kInvalidInput,    ///< NaN/Inf, lo > hi or sizes that disagree; `message` says which
  kUnsupported,     ///< the backend cannot solve this problem shape exactly
  kSolverError,     ///< the backend failed (exception, numerical trouble); `message` says how
  kInaccurate,      ///< the backend said solved, but u fails the KKT re-check (not optimal
                    ///< within its optimality_tolerance); `message` says which condition
};

/// A short lower-case name ("solved", "infeasible", ...) for logs and JSON.
std::string_view ToString(QpStatus status);

struct QpResult {
  QpStatus status = QpStatus::kNotSolved;
  Eigen::VectorXd u;            ///< the solution (n); meaningful only when status is kSolved
  double objective = 0.0;       ///< ||u - u_nom||^2 at u
  int iterations = 0;           ///< backend iterations (0 for closed form)
  double solve_time_s = 0.0;    ///< wall time of the backend call (DoSolve), in seconds
  /// Whether solve_time_s was measured on this solve; false when it is the time of the same
  /// backend object's last measured solve (sub-microsecond solves are timed one in 16:
  /// QpSolver::kTimingStride).
  bool solve_time_measured = false;
  int backend_code = 0;         ///< the backend's own return code, unmapped
  std::string message;          ///< empty on success; what went wrong otherwise
  std::string_view solver_id;   ///< the id of the backend that produced this result

  bool ok() const { return status == QpStatus::kSolved; }
};

}  // namespace cbfnav::solvers
