#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "cbfnav/solvers/qp_solver.h"
#include "cbfnav/solvers/qp_solver_registry.h"

namespace cbfnav::solvers {

namespace internal {
template <int kN>
class DualActiveSet;
}  // namespace internal

/// The exact backend: a closed form for one row, the dual active-set method for several. Both
/// end in finitely many exact steps (no iteration tolerance), for any n >= 1 and m >= 0.
///
/// m <= 1 (the paper's filter, eq. vcbf_quad / dcbf_quad): closed form. The KKT conditions of
/// the projection give u(t) = clip(u_nom + t a, lo, hi) with t = mu / 2 >= 0, and a . u(t) is
/// non-decreasing and piecewise linear in t. If the row holds at t = 0 the answer is
/// clip(u_nom); otherwise t is found exactly on the sorted breakpoints where coordinates enter or
/// leave the box (2 n of them: O(n log n)). When b equals the sup of a . u over the box (the
/// filter's relaxed bound) the answer is the point of that face closest to u_nom; above the sup
/// (beyond feasibility_tolerance) the problem is infeasible.
///
/// m > 1 (the filter's several rows, issue 13): the Goldfarb-Idnani dual active-set method with
/// the box as 2 n more rows (solvers/src/dual_active_set.h). Starting at clip(u_nom) it adds one
/// violated constraint at a time and drops those whose multipliers would turn negative, keeping
/// the active normals independent; duplicate rows and rows that are combinations of active rows
/// or bounds are dropped or prove infeasibility (Farkas), rows at their sup over the box pin the
/// coordinates they force. At most n constraints are active, so each step costs O(n (m + n));
/// the number of steps is finite (typically a few times the number of active constraints) and
/// bounded by max_steps against rounding.
///
/// Heap allocation: none per solve for n = 3 with m <= 32 (fixed-size storage in both methods).
/// Other n, or more rows: the closed form's breakpoint list and the active-set workspace (O(n^2)
/// plus a copy of the rows) are sized on the first solve of each shape (allocating then), and
/// reused. Solve()'s result is re-checked for feasibility like any backend's; its optimality is
/// exact by construction and not re-checked (tests/solvers checks it against an independent KKT
/// test and against exhaustive active-set enumeration).
class AnalyticQpSolver final : public QpSolver {
 public:
  static constexpr std::string_view kId = "analytic";

  struct Options {
    /// Relative slack (scaled like kFeasibilityTolerance) within which a bound b just above the
    /// box's sup still counts as reachable (the filter's relaxed bound after rounding), and, for
    /// m > 1, within which a constraint counts as met (never below 1e-12: rounding).
    double feasibility_tolerance = 1e-9;
    /// For m > 1, the most constraint additions and removals of the dual active-set method: a
    /// guard against rounding-induced cycling only (the method is finite); reaching it gives
    /// kSolverError.
    int max_steps = 1000;

    /// False, with the reason in *why, when a value is out of range.
    bool IsValid(std::string* why) const;
    /// Keys: feasibility_tolerance, max_steps. Throws std::invalid_argument naming the key,
    /// the value and what is expected, for unknown keys and bad or out-of-range values.
    static Options FromMap(const SolverOptionMap& options);
  };

  AnalyticQpSolver();
  /// Throws std::invalid_argument when !options.IsValid().
  explicit AnalyticQpSolver(const Options& options);
  ~AnalyticQpSolver() override;

  std::string_view id() const override { return kId; }
  /// nullopt: exact by construction, so Solve() re-checks feasibility only.
  std::optional<double> optimality_tolerance() const override { return std::nullopt; }
  const Options& options() const { return options_; }

  /// What Solve() wraps, without its validation, timing and re-check: for callers that have
  /// validated the problem (ValidateQpProblem) and sized *u to n. Returns kSolved, kInfeasible or
  /// (max_steps reached) kSolverError; *steps (optional) receives the number of active-set steps
  /// (0 for m <= 1).
  QpStatus SolveValidated(const QpProblem& problem, Eigen::VectorXd* u, int* steps = nullptr);

 protected:
  void DoSolve(const QpProblem& problem, QpResult* result) override;

 private:
  /// Where coordinate j enters or leaves the box along u_nom + t a: the slope of a . u(t)
  /// changes by +a_j^2 or -a_j^2 there.
  struct Breakpoint {
    double t;
    double slope_change;
  };

  QpStatus SolveOneRow(const QpProblem& problem, Eigen::VectorXd* u);

  Options options_;
  std::vector<Breakpoint> breakpoints_;
  std::unique_ptr<internal::DualActiveSet<3>> rows3_;   // n = 3, m > 1
  std::unique_ptr<internal::DualActiveSet<-1>> rows_;   // other n, m > 1 (-1: Eigen::Dynamic)
};

}  // namespace cbfnav::solvers
