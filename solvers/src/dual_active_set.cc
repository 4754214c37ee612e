#include "dual_active_set.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cbfnav/solvers/qp_arithmetic.h"

namespace cbfnav::solvers::internal {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Below this relative size a violation is rounding, whatever the caller's tolerance (with 0, the
// last bound of a face reached through a row would look violated by an ulp, and dependent).
constexpr double kMinTolerance = 1e-12;
// A normal whose part outside the active normals' span is below this fraction of its length lies
// in that span (rounding leaves ~1e-16 there); the same fraction separates a dual direction's
// entries from rounding noise.
constexpr double kDependence = 1e-12;

// Rotates columns i and k of J by (c, s): [J_i, J_k] <- [c J_i + s J_k, -s J_i + c J_k].
template <typename Matrix>
void RotateColumns(Matrix* J, int i, int k, double c, double s) {
  for (Eigen::Index row = 0; row < J->rows(); ++row) {
    const double a = (*J)(row, i);
    const double b = (*J)(row, k);
    (*J)(row, i) = c * a + s * b;
    (*J)(row, k) = -s * a + c * b;
  }
}

}  // namespace

template <int kN>
double DualActiveSet<kN>::Slack(int k) const {
  if (k < m_) return rows_.col(k).dot(x_) - problem_->b[k];
  if (k < m_ + n_) return x_[k - m_] - lo_[k - m_];
  return hi_[k - m_ - n_] - x_[k - m_ - n_];
}

template <int kN>
double DualActiveSet<kN>::Allowance(int k) const {
  if (k < m_) {
    double magnitude = 1.0 + std::abs(problem_->b[k]);
    for (int j = 0; j < n_; ++j) magnitude += std::abs(rows_(j, k) * x_[j]);
    return tolerance_ * magnitude;
  }
  const double bound = k < m_ + n_ ? lo_[k - m_] : hi_[k - m_ - n_];
  return tolerance_ * (1.0 + std::abs(bound));
}

template <int kN>
double DualActiveSet<kN>::NormalSquaredNorm(int k) const {
  return k < m_ ? row_norm2_[k] : 1.0;
}

template <int kN>
void DualActiveSet<kN>::ProjectNormal(int k) {
  if (k < m_) {
    d_.noalias() = J_.transpose() * rows_.col(k);
  } else if (k < m_ + n_) {
    d_ = J_.row(k - m_).transpose();
  } else {
    d_ = -J_.row(k - m_ - n_).transpose();
  }
}

template <int kN>
bool DualActiveSet<kN>::PresolveRows() {
  // Pinning can bring another row to its sup, so repeat until nothing changes (at most n pins).
  for (bool pinned = true; pinned;) {
    pinned = false;
    for (int i = 0; i < m_; ++i) {
      double magnitude = 0.0;
      const double sup = RowSupremumOverBox(rows_.col(i), lo_, hi_, &magnitude);
      magnitude += 1.0 + std::abs(problem_->b[i]);  // RowAllowance's scale at that corner
      if (sup < problem_->b[i] - tolerance_ * magnitude) return false;
      if (sup > problem_->b[i]) continue;
      for (int j = 0; j < n_; ++j) {
        const double a = rows_(j, i);
        if (a > 0.0 && lo_[j] != hi_[j]) {
          lo_[j] = hi_[j];
          pinned = true;
        } else if (a < 0.0 && lo_[j] != hi_[j]) {
          hi_[j] = lo_[j];
          pinned = true;
        }
      }
    }
  }
  return true;
}

template <int kN>
void DualActiveSet<kN>::StartAtClippedNominal() {
  // clip(u_nom) is the optimum of the box alone; its clipped bounds are the first active set,
  // their normals +-e_j the first columns of J (so R = I), the free unit vectors the rest.
  J_.setZero();
  R_.setZero();
  q_ = 0;
  for (int j = 0; j < n_; ++j) {
    const double u_nom = problem_->u_nom[j];
    x_[j] = u_nom;
    if (u_nom < lo_[j] || u_nom > hi_[j]) {
      const bool at_lo = u_nom < lo_[j];
      x_[j] = at_lo ? lo_[j] : hi_[j];
      active_[q_] = at_lo ? m_ + j : m_ + n_ + j;
      lambda_[q_] = std::abs(u_nom - x_[j]);
      active_norm2_[q_] = 1.0;
      J_(j, q_) = at_lo ? 1.0 : -1.0;
      R_(q_, q_) = 1.0;
      inverse_diagonal_[q_] = 1.0;
      ++q_;
    }
  }
  int column = q_;
  for (int j = 0; j < n_; ++j) {
    if (x_[j] == problem_->u_nom[j]) J_(j, column++) = 1.0;
  }
}

template <int kN>
int DualActiveSet<kN>::MostViolated() const {
  // The score violation^2 / ||n_k||^2 compares distances to the planes.
  int worst = -1;
  double worst_score = 0.0;
  for (int i = 0; i < m_; ++i) {
    const double slack = rows_.col(i).dot(x_) - problem_->b[i];
    if (slack >= 0.0 || slack >= -Allowance(i)) continue;
    const double score = slack * slack / row_norm2_[i];
    if (score > worst_score) {
      worst_score = score;
      worst = i;
    }
  }
  for (int j = 0; j < n_; ++j) {
    const double below = x_[j] - lo_[j];
    const double above = hi_[j] - x_[j];
    const double slack = std::min(below, above);
    if (slack >= 0.0) continue;
    const int k = below < above ? m_ + j : m_ + n_ + j;
    if (slack >= -Allowance(k)) continue;
    if (slack * slack > worst_score) {
      worst_score = slack * slack;
      worst = k;
    }
  }
  return worst;
}

template <int kN>
void DualActiveSet<kN>::Add(int k, double multiplier) {
  // Rotate d = J^T n_k so that only its first q + 1 entries remain: they are R's new column.
  for (int i = n_ - 1; i > q_; --i) {
    if (d_[i] == 0.0) continue;
    // sqrt(a^2 + b^2) rather than hypot: normals here are far from over- and underflow.
    const double h = std::sqrt(d_[i - 1] * d_[i - 1] + d_[i] * d_[i]);
    const double inverse = 1.0 / h;
    const double c = d_[i - 1] * inverse;
    const double s = d_[i] * inverse;
    d_[i - 1] = h;
    d_[i] = 0.0;
    RotateColumns(&J_, i - 1, i, c, s);
  }
  for (int i = 0; i < n_; ++i) R_(i, q_) = i <= q_ ? d_[i] : 0.0;
  active_[q_] = k;
  lambda_[q_] = multiplier;
  active_norm2_[q_] = NormalSquaredNorm(k);
  inverse_diagonal_[q_] = 1.0 / d_[q_];
  ++q_;
}

template <int kN>
void DualActiveSet<kN>::Drop(int position) {
  for (int i = position; i < q_ - 1; ++i) {
    R_.col(i) = R_.col(i + 1);
    active_[i] = active_[i + 1];
    lambda_[i] = lambda_[i + 1];
    active_norm2_[i] = active_norm2_[i + 1];
    inverse_diagonal_[i] = inverse_diagonal_[i + 1];
  }
  R_.col(q_ - 1).setZero();
  // R is now upper Hessenberg from column `position` on: rotate its rows (and J's columns) back.
  for (int i = position; i < q_ - 1; ++i) {
    const double a = R_(i, i);
    const double b = R_(i + 1, i);
    if (b == 0.0) {  // already triangular here; R(i, i) is the shifted column's entry
      inverse_diagonal_[i] = 1.0 / a;
      continue;
    }
    const double h = std::sqrt(a * a + b * b);
    const double inverse = 1.0 / h;
    const double c = a * inverse;
    const double s = b * inverse;
    inverse_diagonal_[i] = inverse;  // R(i, i) becomes h
    for (int col = i; col < q_ - 1; ++col) {
      const double upper = R_(i, col);
      const double lower = R_(i + 1, col);
      R_(i, col) = c * upper + s * lower;
      R_(i + 1, col) = -s * upper + c * lower;
    }
    R_(i + 1, i) = 0.0;
    RotateColumns(&J_, i, i + 1, c, s);
  }
  --q_;
}

template <int kN>
QpStatus DualActiveSet<kN>::Solve(const QpProblem& problem, double tolerance, int max_steps,
                                  Eigen::VectorXd* u, int* steps) {
  problem_ = &problem;
  n_ = problem.num_vars();
  m_ = problem.num_rows();
  tolerance_ = std::max(tolerance, kMinTolerance);
  *steps = 0;
  if constexpr (kN == Eigen::Dynamic) {
    if (x_.size() != n_) {
      for (Vector* v : {&x_, &lo_, &hi_, &d_, &z_, &r_, &lambda_, &active_norm2_, &inverse_diagonal_}) {
        v->resize(n_);
      }
      active_.resize(n_);
      J_.resize(n_, n_);
      R_.resize(n_, n_);
    }
  }
  // The rows once, contiguous (A is column-major), with their squared norms.
  if (rows_.rows() != n_ || rows_.cols() != m_) {
    rows_.resize(n_, m_);
    row_norm2_.resize(m_);
  }
  rows_ = problem.A.transpose();
  row_norm2_ = rows_.colwise().squaredNorm().transpose();
  lo_ = problem.lo;
  hi_ = problem.hi;
  if (!PresolveRows()) return QpStatus::kInfeasible;
  StartAtClippedNominal();

  for (int p = MostViolated(); p >= 0; p = MostViolated()) {
    double multiplier_p = 0.0;  // p's multiplier, growing until p enters
    for (;;) {
      if (++*steps > max_steps) return QpStatus::kSolverError;
      ProjectNormal(p);
      double d2_squared = 0.0;
      z_.setZero();
      for (int i = q_; i < n_; ++i) {
        d2_squared += d_[i] * d_[i];
        z_ += d_[i] * J_.col(i);
      }
      for (int i = q_ - 1; i >= 0; --i) {  // r = R^-1 d_1: n_p's coordinates on the active normals
        double sum = d_[i];
        for (int k = i + 1; k < q_; ++k) sum -= R_(i, k) * r_[k];
        r_[i] = sum * inverse_diagonal_[i];
      }
      const double norm2_p = NormalSquaredNorm(p);
      const bool dependent = d2_squared <= kDependence * kDependence * norm2_p;

      // The longest step before an active multiplier reaches zero (t1), and the full step that
      // satisfies p (t2). The smallest ratio lambda_i / r_i is found without dividing.
      int limiting = -1;
      double numerator = 0.0;
      double denominator = 0.0;
      for (int i = 0; i < q_; ++i) {
        // r_i ||n_i|| > kDependence ||n_p||: r_i is more than rounding, and positive.
        if (r_[i] <= 0.0 || r_[i] * r_[i] * active_norm2_[i] <= kDependence * kDependence * norm2_p) {
          continue;
        }
        if (limiting < 0 || lambda_[i] * denominator < numerator * r_[i]) {
          numerator = lambda_[i];
          denominator = r_[i];
          limiting = i;
        }
      }
      const double t1 = limiting < 0 ? kInfinity : numerator / denominator;
      if (dependent && limiting < 0) return QpStatus::kInfeasible;
      const double t2 = dependent ? kInfinity : std::max(0.0, -Slack(p) / d2_squared);
      const double t = std::min(t1, t2);

      for (int i = 0; i < q_; ++i) lambda_[i] = std::max(0.0, lambda_[i] - t * r_[i]);
      multiplier_p += t;
      if (!dependent) x_ += t * z_;
      if (t2 <= t1) {
        Add(p, multiplier_p);
        break;
      }
      Drop(limiting);
    }
  }
  // Within tolerance outside the box is rounding: put u on it.
  for (int j = 0; j < n_; ++j) (*u)[j] = std::min(std::max(x_[j], lo_[j]), hi_[j]);
  return QpStatus::kSolved;
}

template class DualActiveSet<3>;
template class DualActiveSet<Eigen::Dynamic>;

}  // namespace cbfnav::solvers::internal
