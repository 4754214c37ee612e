#pragma once

// Feasibility arithmetic shared by Solve()'s re-check and the backends (internal header).
// The per-row pieces (sup over the box, allowances) are public: cbfnav/solvers/qp_arithmetic.h.

#include "cbfnav/solvers/qp_arithmetic.h"
#include "cbfnav/solvers/qp_problem.h"

namespace cbfnav::solvers::internal {

/// The first row that no u in the box can satisfy within rel_tol (its sup over the box is below
/// b by more than RowAllowance at the maximizing corner), or -1. A single such row proves the
/// whole problem infeasible, whatever m is.
int FirstUnreachableRow(const QpProblem& problem, double rel_tol);

/// RowAllowance of row `row` of the problem at u.
inline double RowAllowance(const QpProblem& problem, int row, const Eigen::VectorXd& u,
                           double rel_tol) {
  return solvers::RowAllowance(problem.A.row(row), problem.b[row], u, rel_tol);
}

}  // namespace cbfnav::solvers::internal
