#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "cbfnav/solvers/qp_solver.h"
#include "cbfnav/solvers/qp_solver_registry.h"

namespace cbfnav::solvers {

namespace internal {
class ActiveSetEnumerator;
}  // namespace internal

/// The exact backend.
///
/// m <= 1 (the paper's filter, eq. vcbf_quad / dcbf_quad): the KKT conditions of the projection
/// give u(t) = clip(u_nom + t a, lo, hi) with t = mu / 2 >= 0, and a . u(t) is non-decreasing and
/// piecewise linear in t. If the row holds at t = 0 the answer is clip(u_nom); otherwise t is found
/// exactly on the sorted breakpoints where coordinates enter or leave the box. When b equals the
/// sup of a . u over the box (the filter's relaxed bound) the answer is the point of that face
/// closest to u_nom; above the sup the problem is infeasible. No heap allocation: n = 3 runs on
/// fixed-size stack storage, other n on a breakpoint workspace sized on first use.
///
/// m > 1: exact active-set enumeration (each variable at lo, at hi or free; each row active or
/// not), the best feasible candidate that satisfies the KKT signs. Because the objective is a
/// projection, KKT is sufficient, so the first such candidate is the optimum. Used only while
/// 3^n 2^m <= max_active_sets; beyond that the answer is kUnsupported, never an approximation.
class AnalyticQpSolver final : public QpSolver {
 public:
  static constexpr std::string_view kId = "analytic";

  struct Options {
    /// Relative slack (scaled like kFeasibilityTolerance) within which a bound b just above the
    /// box's sup still counts as reachable: the filter's relaxed bound after rounding.
    double feasibility_tolerance = 1e-9;
    /// For m > 1, the most candidate active sets (3^n 2^m) the enumeration may visit.
    int max_active_sets = 100000;

    /// False, with the reason in *why, when a value is out of range.
    bool IsValid(std::string* why) const;
    /// Keys: feasibility_tolerance, max_active_sets. Throws std::invalid_argument naming the key,
    /// the value and what is expected, for unknown keys and bad or out-of-range values.
    static Options FromMap(const SolverOptionMap& options);
  };

  AnalyticQpSolver();
  /// Throws std::invalid_argument when !options.IsValid().
  explicit AnalyticQpSolver(const Options& options);
  ~AnalyticQpSolver() override;

  std::string_view id() const override { return kId; }
  const Options& options() const { return options_; }

  /// What Solve() wraps, without its validation, timing and re-check: for callers that have
  /// validated the problem (ValidateQpProblem) and sized *u to n. Returns kSolved,
  /// kInfeasible or kUnsupported; *candidates (optional) receives the number of active sets
  /// examined (0 for m <= 1).
  QpStatus SolveValidated(const QpProblem& problem, Eigen::VectorXd* u, int* candidates = nullptr);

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
  std::unique_ptr<internal::ActiveSetEnumerator> enumerator_;  // created on the first m > 1
};

}  // namespace cbfnav::solvers
