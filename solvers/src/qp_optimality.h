#pragma once

// Solve()'s optimality re-check of an iterative backend's answer (internal header).

#include <string>

#include <Eigen/Core>

#include "cbfnav/solvers/qp_problem.h"

namespace cbfnav::solvers::internal {

/// The KKT conditions of minimize ||u - u_nom||^2 s.t. A u >= b, lo <= u <= hi at a feasible u,
/// with multipliers derived here, not taken from the backend (whose multipliers may be what is
/// wrong). With r = 2 (u - u_nom) and t = tolerance:
///   candidates:       the constraints whose planes lie within t (1 + ||u||_inf) of u;
///   dual feasibility: y = argmin_{y >= 0} ||G y - r|| over their normals G (rows a_i, lower
///                     bounds +e_j, upper bounds -e_j), by Lawson-Hanson non-negative least
///                     squares, so y >= 0 (and 0 on every other constraint);
///   stationarity:     ||r - G y||_inf <= t (1 + ||r||_inf);
///   complementarity:  y_i |slack_i| <= t (1 + ||r||_inf) (1 + ||u||_inf) for each candidate
///                     (the duality gap's terms: how far the objective could still fall).
/// Returns an empty string when u passes, otherwise which condition fails and by how much.
class OptimalityCheck {
 public:
  std::string Check(const QpProblem& problem, const Eigen::VectorXd& u, double tolerance);

 private:
  // Lawson-Hanson on columns_ (n x k) against target_: fills y_. Returns false if it did not
  // settle within its iteration bound.
  bool SolveNnls(int k);

  Eigen::MatrixXd columns_;  // G, n x k (capacity grows, never shrinks)
  Eigen::VectorXd y_, target_, gradient_, slacks_;
  Eigen::VectorXi passive_;
  Eigen::VectorXi which_;  // candidate c is row which_[c] < m, lo[which_ - m], or hi[which_ - m - n]
};

}  // namespace cbfnav::solvers::internal
