#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "cbfnav/solvers/qp_problem.h"
#include "cbfnav/solvers/qp_result.h"

namespace cbfnav::solvers {

namespace internal {
class CycleClock;
class OptimalityCheck;
}  // namespace internal

/// A backend for QpProblem. Solve() does the common work (reset the result, check sizes and
/// finiteness, time the call, set the solver id) and calls DoSolve() only on valid input; then
/// it re-checks every answer the backend calls solved: feasibility for every backend
/// (kFeasibilityTolerance), optimality for every backend that is not exact by construction
/// (optimality_tolerance(), the KKT test below). Numerical outcomes are reported in the
/// result's status; Solve() never throws.
class QpSolver {
 public:
  virtual ~QpSolver();
  QpSolver(const QpSolver&) = delete;
  QpSolver& operator=(const QpSolver&) = delete;

  /// Solves `problem` into `result`, reusing result's storage (no allocation once sized, unless
  /// the backend allocates: each backend's header says whether it does).
  void Solve(const QpProblem& problem, QpResult* result);

  /// Convenience form that returns a fresh result.
  QpResult Solve(const QpProblem& problem);

  /// The registry id of this backend ("analytic", "ipopt", "nlopt").
  virtual std::string_view id() const = 0;

  /// The tolerance of Solve()'s optimality re-check of this backend's solved answers (see
  /// kOptimalityTolerance), or nullopt for a backend that is exact by construction (analytic).
  /// An answer that fails it is reported kInaccurate.
  virtual std::optional<double> optimality_tolerance() const;

 protected:
  /// Calibrates the per-solve stopwatch on the first construction in the process (~2 ms).
  QpSolver();

  /// Timing: a solve is timed with the CPU's time-stamp counter (steady_clock where it is not
  /// invariant), ~10 ns a read on a VM. A solve shorter than kCheapSolve_s would pay as much
  /// for its two reads as for itself, so after such a solve only every kTimingStride-th solve
  /// is timed, and the others report the last timed solve's time (QpResult::solve_time_measured
  /// false). Solves of kCheapSolve_s or more are all timed.
  static constexpr double kCheapSolve_s = 1e-6;
  static constexpr int kTimingStride = 16;

  /// Called with a valid problem and a result whose `u` is sized n (contents unspecified) and
  /// status is kNotSolved. Must set status, u (when solved), iterations, backend_code and (on
  /// failure) message. Must not throw. Solve() zeroes u whenever the status is not kSolved.
  virtual void DoSolve(const QpProblem& problem, QpResult* result) = 0;

 private:
  const internal::CycleClock* clock_;
  int solves_until_timed_ = 0;
  double last_solve_time_s_ = 0.0;
  bool optimality_tolerance_known_ = false;  // optimality_tolerance(), read on the first solve
  std::optional<double> optimality_tolerance_;
  std::unique_ptr<internal::OptimalityCheck> optimality_;  // created on the first check
};

/// Relative tolerance of the re-check Solve() applies to every answer a backend calls solved:
/// row i may fall short by kFeasibilityTolerance * (1 + |b_i| + sum_j |A_ij u_j|), and u_j may
/// leave [lo_j, hi_j] by kFeasibilityTolerance * (1 + |bound|) (it is then clamped into the box).
inline constexpr double kFeasibilityTolerance = 1e-7;

/// The default tolerance t of Solve()'s optimality re-check (the KKT residual), each iterative
/// backend's `optimality_tolerance` option. Multipliers are derived by Solve(), not taken from
/// the backend. With r = 2 (u - u_nom):
///   dual feasibility mu, nu >= 0: the non-negative least-squares fit of r on the normals of the
///                    constraints whose planes lie within t (1 + ||u||_inf) of u (mu for rows,
///                    nu_lo, nu_hi for the bounds; zero on all others);
///   stationarity     ||r - A^T mu - nu_lo + nu_hi||_inf <= t (1 + ||r||_inf);
///   complementarity  multiplier times slack <= t (1 + ||r||_inf) (1 + ||u||_inf), each.
/// Passing bounds the distance to the optimum only up to the conditioning of the active normals
/// (tests/solvers/rechecks_test.cc: within 1e-4 on problems where loose stopping rules stop early).
inline constexpr double kOptimalityTolerance = 1e-6;

/// Checks sizes, finiteness and lo <= hi. Returns an empty string when valid, otherwise a
/// message naming the offending field and index (e.g. "lo[2] = 1 > hi[2] = 0").
std::string ValidateQpProblem(const QpProblem& problem);

}  // namespace cbfnav::solvers
