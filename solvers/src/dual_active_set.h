#pragma once

// The analytic backend's exact method for several rows (internal header): the dual active-set
// method of Goldfarb and Idnani (Math. Programming 27, 1983) for the projection objective.

#include <Eigen/Core>

#include "cbfnav/solvers/qp_problem.h"
#include "cbfnav/solvers/qp_result.h"

namespace cbfnav::solvers::internal {

/// minimize 1/2 ||u - u_nom||^2 s.t. A u >= b and lo <= u <= hi, the box as 2 n more rows
/// (e_j . u >= lo_j, -e_j . u >= -hi_j). The Hessian is I, so Goldfarb-Idnani's factor J = L^-T Q
/// is the orthogonal Q of the active normals' QR (N_A = J [R; 0]), updated by Givens rotations as
/// constraints enter and leave. It starts at clip(u_nom, lo, hi) with the clipped bounds active
/// (the optimum of the box alone, multipliers |u_nom_j - u_j|) and adds one violated constraint at
/// a time, keeping every multiplier >= 0 and the active normals independent:
///  - a primal step along z = J_2 J_2^T n_p (n_p's part outside the active normals' span), as
///    long as no active multiplier would turn negative;
///  - when n_p lies in that span (duplicate rows, a row that is a combination of active rows or
///    bounds), a dual step that drops the active constraint whose multiplier vanishes first; if no
///    multiplier decreases, n_p = sum r_i n_i with every r_i <= 0 certifies that no u satisfies
///    the active constraints and p together: kInfeasible.
/// The dual objective rises at every full step, so no active set repeats and the method ends in
/// finitely many steps (max_steps guards against rounding only).
///
/// Before it starts, each row is compared with its sup over the box: a row above its sup (beyond
/// `tolerance`) is infeasible on its own; a row at (or, within `tolerance`, above) its sup forces
/// every coordinate it involves onto the bound it points to, and those coordinates are pinned
/// (lo_j = hi_j), so that the method never sees a feasible set without interior.
///
/// kN = 3 (the filter's n) runs on fixed-size storage, up to kMaxFixedRows rows: no heap
/// allocation. kN = Eigen::Dynamic sizes its workspace on the first solve of each (n, m)
/// (allocating only then). The workspace is O(n^2) plus a contiguous copy of the rows.
template <int kN>
class DualActiveSet {
 public:
  /// The most rows the fixed-size (kN = 3) workspace holds; AnalyticQpSolver hands larger m to
  /// the dynamic one.
  static constexpr int kMaxFixedRows = 32;

  /// kSolved, kInfeasible, or kSolverError when max_steps is reached (rounding-induced cycling,
  /// never seen). *steps receives the number of constraint additions and removals.
  /// A constraint counts as violated when it falls short by more than `tolerance` times its
  /// scale (rows: 1 + |b| + sum |a_j u_j|, bounds: 1 + |bound|).
  QpStatus Solve(const QpProblem& problem, double tolerance, int max_steps, Eigen::VectorXd* u,
                 int* steps);

 private:
  using Vector = Eigen::Matrix<double, kN, 1>;
  using Matrix = Eigen::Matrix<double, kN, kN>;
  using IndexVector = Eigen::Matrix<int, kN, 1>;
  static constexpr int kMaxRows = kN == Eigen::Dynamic ? Eigen::Dynamic : kMaxFixedRows;
  using RowMatrix = Eigen::Matrix<double, kN, Eigen::Dynamic, 0, kN, kMaxRows>;
  using RowNorms = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxRows, 1>;

  // Constraint k: rows 0..m-1, then lower bounds m..m+n-1, then upper bounds m+n..m+2n-1.
  double Slack(int k) const;
  double Allowance(int k) const;
  double NormalSquaredNorm(int k) const;
  void ProjectNormal(int k);  // d_ = J^T n_k

  bool PresolveRows();  // false: a row is above its sup over the box
  void StartAtClippedNominal();
  int MostViolated() const;  // -1 when none is violated beyond its allowance
  void Add(int k, double multiplier);
  void Drop(int position);

  const QpProblem* problem_ = nullptr;
  int n_ = 0;
  int m_ = 0;
  double tolerance_ = 0.0;
  int q_ = 0;              // active constraints
  Vector x_, lo_, hi_;     // iterate; the box with forced faces pinned
  Vector d_, z_, r_;       // J^T n_p; the primal direction; the dual direction
  Vector lambda_;          // multipliers of the active constraints (of the 1/2-scaled objective)
  Vector active_norm2_;    // ||n_k||^2 of each active constraint
  Vector inverse_diagonal_;  // 1 / R(i, i)
  IndexVector active_;     // their indices
  Matrix J_, R_;
  RowMatrix rows_;     // A^T: row i of A is column i, contiguous
  RowNorms row_norm2_;  // ||a_i||^2
};

extern template class DualActiveSet<3>;
extern template class DualActiveSet<Eigen::Dynamic>;

}  // namespace cbfnav::solvers::internal
