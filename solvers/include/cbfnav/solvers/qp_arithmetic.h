#pragma once

// Small pieces of QP arithmetic shared by the backends, Solve()'s re-checks and the safety filter
// (which builds its rows from barriers and must know what the box allows before it asks a
// backend). Header-only: each is a few flops, and the filter calls them on fixed-size vectors.

#include <cmath>

#include <Eigen/Core>

namespace cbfnav::solvers {

/// sup of a . u over the box lo <= u <= hi: each term takes the bound its coefficient points to
/// (a zero coefficient contributes nothing, whatever the bound). `a`, `lo` and `hi` are vectors
/// of one size n, or a row of A and two vectors. *magnitude (optional) receives
/// sum_j |a_j u_j| at that maximizing corner, the scale of RowAllowance there.
template <typename Row, typename Lo, typename Hi>
double RowSupremumOverBox(const Eigen::DenseBase<Row>& a, const Eigen::DenseBase<Lo>& lo,
                          const Eigen::DenseBase<Hi>& hi, double* magnitude = nullptr) {
  double sup = 0.0;
  double sum_abs = 0.0;
  for (Eigen::Index j = 0; j < a.size(); ++j) {
    const double a_j = a.derived().coeff(j);
    const double term =
        a_j > 0.0 ? a_j * hi.derived().coeff(j) : (a_j < 0.0 ? a_j * lo.derived().coeff(j) : 0.0);
    sup += term;
    sum_abs += std::abs(term);
  }
  if (magnitude != nullptr) *magnitude = sum_abs;
  return sup;
}

/// How far u_j may leave [lo_j, hi_j]: rel_tol * (1 + |bound|).
inline double BoundAllowance(double bound, double rel_tol) {
  return rel_tol * (1.0 + std::abs(bound));
}

/// How far a row a . u >= b may fall short at u: rel_tol * (1 + |b| + sum_j |a_j u_j|), so the
/// slack scales with the size of the terms whose rounding it absorbs.
template <typename Row, typename U>
double RowAllowance(const Eigen::DenseBase<Row>& a, double b, const Eigen::DenseBase<U>& u,
                    double rel_tol) {
  double magnitude = 1.0 + std::abs(b);
  for (Eigen::Index j = 0; j < a.size(); ++j) {
    magnitude += std::abs(a.derived().coeff(j) * u.derived().coeff(j));
  }
  return rel_tol * magnitude;
}

}  // namespace cbfnav::solvers
