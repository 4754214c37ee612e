#pragma once

#include <memory>

#include "cbfnav/core/filters/safety_filter.h"
#include "cbfnav/solvers/qp_problem.h"
#include "cbfnav/solvers/qp_solver.h"

namespace cbfnav::core {

/// The CBF-QP filter of eq. (vcbf_quad) / (dcbf_quad) for the kinematics p' = s u:
///
///   u* = argmin_{u in U} ||u - u_nom||^2   s.t.   s dh/dp . u >= -alpha h(p).
///
/// Infeasibility is this filter's policy, not the backends': when even the best u in the box
/// violates the condition (sup_U s dh/dp . u < -alpha h), the bound is lowered to that sup and the
/// result flagged kRelaxed, so every backend solves a feasible problem whose answer is the point
/// closest to u_nom among the least-violating ones. When the primary backend fails, the fallback
/// backend (if any) is asked; when that fails too, the hold command is returned.
/// No allocation per call once constructed.
class CbfQpFilter final : public SafetyFilter {
 public:
  /// Throws std::invalid_argument when `solver` is null.
  explicit CbfQpFilter(std::unique_ptr<solvers::QpSolver> solver,
                       std::unique_ptr<solvers::QpSolver> fallback = nullptr);
  ~CbfQpFilter() override;

  std::string_view name() const override { return "cbf_qp"; }
  const solvers::QpSolver& solver() const { return *solver_; }
  const solvers::QpSolver* fallback() const { return fallback_.get(); }

 private:
  void DoFilter(const FilterRequest& request, FilterResult* result) override;
  bool SolveWith(solvers::QpSolver& solver, FilterResult* result);

  std::unique_ptr<solvers::QpSolver> solver_;
  std::unique_ptr<solvers::QpSolver> fallback_;
  solvers::QpProblem problem_{3, 1};
  solvers::QpResult qp_result_;
};

/// The supremum of row . u over the box [lo, hi]: what the best admissible u achieves.
double SupOverBox(const Eigen::Vector3d& row, const Eigen::Vector3d& lo,
                  const Eigen::Vector3d& hi);

}  // namespace cbfnav::core
