#pragma once

#include <Eigen/Core>

namespace cbfnav::solvers {

/// The safety-filter QP, general in the number of variables n and of rows m:
///
///   minimize   ||u - u_nom||^2
///   subject to A u >= b        (m rows)
///              lo <= u <= hi   (n bounds)
///
/// The paper's CBF filter (eq. vcbf_quad / dcbf_quad) is n = 3, m = 1.
/// Sizes are set once (Resize) and reused: filling an already sized problem does not allocate.
struct QpProblem {
  Eigen::VectorXd u_nom;  ///< n: the nominal input
  Eigen::MatrixXd A;      ///< m x n: constraint rows
  Eigen::VectorXd b;      ///< m: constraint bounds
  Eigen::VectorXd lo;     ///< n: lower bounds
  Eigen::VectorXd hi;     ///< n: upper bounds

  QpProblem() = default;
  QpProblem(int num_vars, int num_rows) { Resize(num_vars, num_rows); }

  void Resize(int num_vars, int num_rows) {
    u_nom.resize(num_vars);
    A.resize(num_rows, num_vars);
    b.resize(num_rows);
    lo.resize(num_vars);
    hi.resize(num_vars);
  }

  int num_vars() const { return static_cast<int>(u_nom.size()); }
  int num_rows() const { return static_cast<int>(b.size()); }
};

}  // namespace cbfnav::solvers
