#pragma once

#include <string_view>

#include "cbfnav/solvers/qp_problem.h"
#include "cbfnav/solvers/qp_result.h"

namespace cbfnav::solvers {

/// A backend for QpProblem. Solve() does the common work (reset the result, check sizes and
/// finiteness, time the call, set the solver id) and calls DoSolve() only on valid input.
/// Numerical outcomes are reported in the result's status; Solve() never throws.
class QpSolver {
 public:
  virtual ~QpSolver() = default;
  QpSolver(const QpSolver&) = delete;
  QpSolver& operator=(const QpSolver&) = delete;

  /// Solves `problem` into `result`, reusing result's storage (no allocation once sized).
  void Solve(const QpProblem& problem, QpResult* result);

  /// Convenience form that returns a fresh result.
  QpResult Solve(const QpProblem& problem);

  /// The registry id of this backend ("analytic", "ipopt", "nlopt").
  virtual std::string_view id() const = 0;

 protected:
  QpSolver() = default;

  /// Called with a valid problem and a result whose `u` is sized n and status is kNotSolved.
  /// Must set status, u, iterations, backend_code and (on failure) message. Must not throw.
  virtual void DoSolve(const QpProblem& problem, QpResult* result) = 0;
};

/// Relative tolerance of the re-check Solve() applies to every answer a backend calls solved:
/// row i may fall short by kFeasibilityTolerance * (1 + |b_i| + sum_j |A_ij u_j|), and u_j may
/// leave [lo_j, hi_j] by kFeasibilityTolerance * (1 + |bound|) (it is then clamped into the box).
inline constexpr double kFeasibilityTolerance = 1e-7;

/// Checks sizes, finiteness and lo <= hi. Returns an empty string when valid, otherwise a
/// message naming the offending field and index (e.g. "lo[2] = 1 > hi[2] = 0").
std::string ValidateQpProblem(const QpProblem& problem);

}  // namespace cbfnav::solvers
