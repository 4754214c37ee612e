#include "qp_optimality.h"

#include <cmath>

#include <Eigen/QR>

#include "cbfnav/frames/format.h"

namespace cbfnav::solvers::internal {
namespace {

std::string ConstraintName(int which, int m, int n) {
  if (which < m) return "row " + std::to_string(which);
  if (which < m + n) return "lo[" + std::to_string(which - m) + "]";
  return "hi[" + std::to_string(which - m - n) + "]";
}

}  // namespace

bool OptimalityCheck::SolveNnls(int k) {
  const int n = static_cast<int>(columns_.rows());
  const auto G = columns_.leftCols(k);
  y_.setZero(k);
  passive_.setZero(k);
  if (k == 0) return true;  // no candidates: y is empty
  // A column enters when it would lower the residual by more than rounding could.
  const double entry_tolerance =
      1e-14 * (1.0 + target_.cwiseAbs().maxCoeff()) * (1.0 + G.cwiseAbs().maxCoeff()) * n;
  const int max_rounds = 3 * k + 10;
  Eigen::MatrixXd passive_columns(n, k);
  Eigen::VectorXi passive_index(k);
  for (int round = 0; round < max_rounds; ++round) {
    gradient_.noalias() = G.transpose() * (target_ - G * y_);
    int entering = -1;
    double best = entry_tolerance;
    for (int c = 0; c < k; ++c) {
      if (passive_[c] == 0 && gradient_[c] > best) {
        best = gradient_[c];
        entering = c;
      }
    }
    if (entering < 0) return true;
    passive_[entering] = 1;
    for (int inner = 0; inner < max_rounds; ++inner) {
      int p = 0;
      for (int c = 0; c < k; ++c) {
        if (passive_[c] != 0) {
          passive_columns.col(p) = G.col(c);
          passive_index[p++] = c;
        }
      }
      const Eigen::VectorXd z = passive_columns.leftCols(p).colPivHouseholderQr().solve(target_);
      // Move from y towards z until the first passive entry reaches zero; it leaves.
      double alpha = 1.0;
      int leaving = -1;
      for (int q = 0; q < p; ++q) {
        const double y = y_[passive_index[q]];
        if (z[q] <= 0.0 && y / (y - z[q]) < alpha) {
          alpha = y / (y - z[q]);
          leaving = q;
        }
      }
      for (int q = 0; q < p; ++q) {
        double& y = y_[passive_index[q]];
        y += alpha * (z[q] - y);
        if (leaving >= 0 && (q == leaving || y <= 0.0)) {
          y = 0.0;
          passive_[passive_index[q]] = 0;
        }
      }
      if (leaving < 0) break;
    }
  }
  return false;
}

std::string OptimalityCheck::Check(const QpProblem& problem, const Eigen::VectorXd& u,
                                   double tolerance) {
  const int n = problem.num_vars();
  const int m = problem.num_rows();
  target_ = 2.0 * (u - problem.u_nom);
  const double force_scale = 1.0 + target_.cwiseAbs().maxCoeff();
  const double reach = tolerance * (1.0 + u.cwiseAbs().maxCoeff());  // complementarity's distance
  if (columns_.rows() != n || columns_.cols() < m + 2 * n) columns_.resize(n, m + 2 * n);

  slacks_.resize(m + 2 * n);
  which_.resize(m + 2 * n);

  // The candidates: constraints whose planes are within `reach` of u.
  int k = 0;
  const auto candidate = [&](int which, double slack) {
    slacks_[k] = slack;
    which_[k++] = which;
  };
  for (int j = 0; j < n; ++j) {
    if (const double slack = u[j] - problem.lo[j]; slack <= reach) {
      columns_.col(k) = Eigen::VectorXd::Unit(n, j);
      candidate(m + j, slack);
    }
    if (const double slack = problem.hi[j] - u[j]; slack <= reach) {
      columns_.col(k) = -Eigen::VectorXd::Unit(n, j);
      candidate(m + n + j, slack);
    }
  }
  for (int i = 0; i < m; ++i) {
    const double norm = problem.A.row(i).norm();
    const double slack = problem.A.row(i).dot(u) - problem.b[i];
    if (norm == 0.0 || slack > reach * norm) continue;
    columns_.col(k) = problem.A.row(i).transpose();
    candidate(i, slack);
  }

  if (!SolveNnls(k)) {
    return "no multipliers found: non-negative least squares did not settle on the " +
           std::to_string(k) + " constraints within " + FormatNumber(reach) + " of u";
  }
  const double stationarity = (target_ - columns_.leftCols(k) * y_).cwiseAbs().maxCoeff();
  if (stationarity > tolerance * force_scale) {
    return "stationarity residual " + FormatNumber(stationarity) + " > " +
           FormatNumber(tolerance * force_scale) + ": 2 (u - u_nom) is not a non-negative " +
           "combination of the normals of the " + std::to_string(k) + " constraints within " +
           FormatNumber(reach) + " of u";
  }
  // The duality gap's terms: a multiplier on a constraint u does not quite touch bounds how far
  // the objective can still fall.
  const double gap_bound = tolerance * force_scale * (1.0 + u.cwiseAbs().maxCoeff());
  for (int c = 0; c < k; ++c) {
    const double gap = y_[c] * std::abs(slacks_[c]);
    if (gap > gap_bound) {
      return "complementarity: " + ConstraintName(which_[c], m, n) + " carries multiplier " +
             FormatNumber(y_[c]) + " at slack " + FormatNumber(slacks_[c]) + " (product " +
             FormatNumber(gap) + " > " + FormatNumber(gap_bound) + ")";
    }
  }
  return {};
}

}  // namespace cbfnav::solvers::internal
