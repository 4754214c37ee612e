#pragma once

#include <array>
#include <memory>

#include "cbfnav/core/filters/safety_filter.h"
#include "cbfnav/solvers/qp_problem.h"
#include "cbfnav/solvers/qp_solver.h"

namespace cbfnav::core {

/// The CBF-QP filter of eq. (vcbf_quad) / (dcbf_quad) for the kinematics p' = s u, with every
/// row of the request (the barrier's and the extra rows, m <= kMaxFilterRows):
///
///   u* = argmin_{u in U} ||u - u_nom||^2   s.t.   row_i . u >= bound_i  (row_0 = s dh/dp,
///                                                                        bound_0 = -alpha h).
///
/// Relaxation is this filter's policy, not the backends': a row that even the best u in the box
/// cannot meet (sup_U row_i . u < bound_i) is lowered to that sup and the result flagged
/// kRelaxed, so the backend solves a problem whose answer is the point closest to u_nom among the
/// least-violating ones. A row at its sup (relaxed, or within 1e-12 of it) admits only the face
/// of the box where every coordinate it involves sits at the bound it points to; the filter pins
/// those coordinates (lo_j = hi_j) before any backend sees the problem, since an iterative
/// backend degenerates on a feasible set without interior. Rows that hold one by one but not
/// together are not relaxed further: the backend reports them infeasible.
///
/// Failure policy: kInfeasible, kIterationLimit, kInaccurate (a converged answer that fails the
/// KKT re-check), kSolverError or any other status but kSolved is a failed solve. Then the
/// fallback backend (if any) is asked, and when that fails too, the hold command is returned.
/// No allocation per call once constructed (with the analytic backend; Ipopt and NLopt allocate
/// inside every solve, see their headers).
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
  bool SolveWith(solvers::QpSolver& solver, const solvers::QpProblem& problem,
                 FilterResult* result);

  std::unique_ptr<solvers::QpSolver> solver_;
  std::unique_ptr<solvers::QpSolver> fallback_;
  std::array<solvers::QpProblem, kMaxFilterRows + 1> problems_;  // problems_[m]: n = 3, m rows
  solvers::QpResult qp_result_;
};

}  // namespace cbfnav::core
