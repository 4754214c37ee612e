#pragma once

// Feasibility arithmetic shared by Solve()'s re-check and the backends (internal header).

#include <string>

#include <Eigen/Core>

#include "cbfnav/solvers/qp_problem.h"

namespace cbfnav::solvers::internal {

/// sup of A.row(row) . u over the box lo <= u <= hi: each term takes the bound its coefficient
/// points to (zero coefficients contribute nothing).
double RowSupremumOverBox(const QpProblem& problem, int row);

/// How far row `row` may fall short at u: rel_tol * (1 + |b| + sum_j |A_ij u_j|), so the slack
/// scales with the size of the terms whose rounding it absorbs.
double RowAllowance(const QpProblem& problem, int row, const Eigen::VectorXd& u, double rel_tol);

/// How far u_j may leave [lo_j, hi_j]: rel_tol * (1 + |bound|).
inline double BoundAllowance(double bound, double rel_tol) {
  return rel_tol * (1.0 + (bound < 0.0 ? -bound : bound));
}

/// The first row that no u in the box can satisfy within rel_tol (its sup over the box is below
/// b), or -1. A single such row proves the whole problem infeasible, whatever m is.
int FirstUnreachableRow(const QpProblem& problem, double rel_tol);

/// Whether b of `row` is at (or, within rel_tol, above) its sup over the box: then every feasible
/// u has each coordinate with A_ij != 0 at the bound A_ij points to (the filter's relaxed bound,
/// whose feasible set is a face of the box without interior).
bool RowForcesItsFace(const QpProblem& problem, int row, double rel_tol);

/// Narrows [lo, hi] (n entries each, initially the problem's box) for every row that forces its
/// face (RowForcesItsFace within 1e-12, i.e. rounding of the filter's relaxed bound): each
/// coordinate with A_ij != 0 is fixed at the bound A_ij points to. The feasible set is unchanged,
/// but it no longer looks like a set without interior to an iterative backend.
void PinForcedFaces(const QpProblem& problem, double* lo, double* hi);

/// The shortest text that reads back as `value` ("0.1", "-inf", "nan").
std::string FormatNumber(double value);

}  // namespace cbfnav::solvers::internal
