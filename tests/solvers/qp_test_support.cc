#include "qp_test_support.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include <Eigen/QR>

#include "active_set_reference.h"

namespace cbfnav::solvers::testing {
namespace {

constexpr double kFeasibleTol = 1e-7;  // relative primal feasibility
constexpr double kActiveTol = 1e-6;  // a constraint this close to its bound may carry a multiplier
constexpr double kStationaryTol = 1e-6;  // relative residual of stationarity

double Uniform(std::mt19937_64* rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(*rng);
}

bool Chance(std::mt19937_64* rng, double p) { return Uniform(rng, 0.0, 1.0) < p; }

// sup and inf of a.u over the box.
void RowRange(const Eigen::RowVectorXd& a, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
              double* inf, double* sup) {
  *inf = 0.0;
  *sup = 0.0;
  for (Eigen::Index j = 0; j < a.size(); ++j) {
    *sup += a[j] > 0.0 ? a[j] * hi[j] : a[j] * lo[j];
    *inf += a[j] > 0.0 ? a[j] * lo[j] : a[j] * hi[j];
  }
}

}  // namespace

QpProblem MakeProblem(const Eigen::VectorXd& u_nom, const Eigen::MatrixXd& A,
                      const Eigen::VectorXd& b, const Eigen::VectorXd& lo,
                      const Eigen::VectorXd& hi) {
  QpProblem problem;
  problem.u_nom = u_nom;
  problem.A = A;
  problem.b = b;
  problem.lo = lo;
  problem.hi = hi;
  return problem;
}

QpProblem ConeEdgeProblem() {
  QpProblem p(3, 1);
  p.u_nom << 1.0, 0.0, 0.0;
  p.A << -1.0, 0.0, -1.0;
  p.b << -0.05;
  p.lo.setConstant(-0.1);
  p.hi.setConstant(0.1);
  return p;
}

std::string CheckKkt(const QpProblem& p, const Eigen::VectorXd& u) {
  const int n = p.num_vars();
  const int m = p.num_rows();
  std::ostringstream why;
  why.precision(17);
  if (u.size() != n || !u.allFinite()) return "u has the wrong size or is not finite";

  // Primal feasibility, and the candidate gradients of the active constraints: columns of G,
  // with 2 (u - u_nom) = G y, y >= 0, for rows a_i, lower bounds +e_j, upper bounds -e_j.
  std::vector<Eigen::VectorXd> columns;
  std::vector<double> slacks;
  for (int j = 0; j < n; ++j) {
    const double tol_lo = kFeasibleTol * (1.0 + std::abs(p.lo[j]));
    const double tol_hi = kFeasibleTol * (1.0 + std::abs(p.hi[j]));
    if (u[j] < p.lo[j] - tol_lo || u[j] > p.hi[j] + tol_hi) {
      why << "u[" << j << "] = " << u[j] << " outside [" << p.lo[j] << ", " << p.hi[j] << "]";
      return why.str();
    }
    if (u[j] - p.lo[j] <= kActiveTol * (1.0 + std::abs(p.lo[j]))) {
      columns.push_back(Eigen::VectorXd::Unit(n, j));
      slacks.push_back(u[j] - p.lo[j]);
    }
    if (p.hi[j] - u[j] <= kActiveTol * (1.0 + std::abs(p.hi[j]))) {
      columns.push_back(-Eigen::VectorXd::Unit(n, j));
      slacks.push_back(p.hi[j] - u[j]);
    }
  }
  for (int i = 0; i < m; ++i) {
    const double lhs = p.A.row(i).dot(u);
    const double scale =
        1.0 + std::abs(p.b[i]) + (p.A.row(i).transpose().cwiseProduct(u)).cwiseAbs().sum();
    if (lhs < p.b[i] - kFeasibleTol * scale) {
      why << "row " << i << ": A u = " << lhs << " < b = " << p.b[i];
      return why.str();
    }
    if (lhs - p.b[i] <= kActiveTol * scale) {
      columns.push_back(p.A.row(i).transpose());
      slacks.push_back(lhs - p.b[i]);
    }
  }

  const Eigen::VectorXd r = 2.0 * (u - p.u_nom);
  const double tolerance = kStationaryTol * (1.0 + r.cwiseAbs().maxCoeff());
  if (r.cwiseAbs().maxCoeff() <= tolerance) return {};  // no multiplier needed
  const int k = static_cast<int>(columns.size());
  if (k > 20) return "too many active constraints for the exhaustive check";
  double best_residual = std::numeric_limits<double>::infinity();
  std::ostringstream complementarity;
  complementarity.precision(17);
  for (unsigned support = 1; support < (1U << k); ++support) {
    const int size = std::popcount(support);
    if (size > n) continue;  // n-dimensional columns: larger supports are dependent
    Eigen::MatrixXd g(n, size);
    std::vector<int> index;
    for (int c = 0; c < k; ++c) {
      if ((support >> c & 1U) != 0) {
        g.col(static_cast<Eigen::Index>(index.size())) = columns[c];
        index.push_back(c);
      }
    }
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(g);
    if (qr.rank() < size) continue;
    const Eigen::VectorXd y = qr.solve(r);
    if (y.minCoeff() < -tolerance) continue;
    const double residual = (g * y - r).cwiseAbs().maxCoeff();
    best_residual = std::min(best_residual, residual);
    if (residual > tolerance) continue;
    // Complementarity: every multiplier sits on a constraint with (almost) zero slack. Another
    // support may still pass (a near-active row with a tiny normal needs a huge multiplier).
    bool complementary = true;
    for (int q = 0; q < size && complementary; ++q) {
      if (std::abs(y[q] * slacks[index[q]]) > tolerance) {
        complementarity.str("");
        complementarity << "complementarity: multiplier " << y[q] << " on slack "
                        << slacks[index[q]];
        complementary = false;
      }
    }
    if (complementary) return {};
  }
  if (!complementarity.str().empty()) return complementarity.str();
  why << "no non-negative multipliers satisfy stationarity (best residual " << best_residual
      << ", tolerance " << tolerance << ", " << k << " active constraints)";
  return why.str();
}

QpProblem RandomPaperProblem(std::mt19937_64* rng) {
  QpProblem p(3, 1);
  const double v = Chance(rng, 0.7) ? 0.1 : Uniform(rng, 0.05, 1.0);  // the paper's v_m
  for (int j = 0; j < 3; ++j) {
    p.lo[j] = -v * (Chance(rng, 0.8) ? 1.0 : Uniform(rng, 0.2, 1.5));
    p.hi[j] = v * (Chance(rng, 0.8) ? 1.0 : Uniform(rng, 0.2, 1.5));
  }
  Eigen::Vector3d direction(Uniform(rng, -1, 1), Uniform(rng, -1, 1), Uniform(rng, -1, 1));
  if (direction.norm() < 1e-3) direction = Eigen::Vector3d::UnitX();
  p.u_nom = direction.normalized() * Uniform(rng, 0.0, 1.5);
  // Gradients like eq. (hv_derivative) / (hd_derivative): components of very different sizes.
  for (int j = 0; j < 3; ++j) {
    p.A(0, j) =
        Chance(rng, 0.15) ? 0.0 : Uniform(rng, -1.0, 1.0) * std::pow(10.0, Uniform(rng, -2, 1));
  }
  if (Chance(rng, 0.05)) p.A.row(0) << 0.0, 0.0, -1.0;  // approach phase: K2 = 0
  double inf = 0.0;
  double sup = 0.0;
  RowRange(p.A.row(0), p.lo, p.hi, &inf, &sup);
  const double placement = Uniform(rng, 0.0, 1.0);
  if (placement < 0.05) {
    p.b[0] = sup;  // relaxed by the filter: the feasible set is a face of the box
  } else if (placement < 0.10) {
    p.b[0] = sup + (sup - inf + 1e-3) * Uniform(rng, 0.01, 0.5);  // infeasible
  } else {
    p.b[0] = inf + (sup - inf) * Uniform(rng, -0.3, 1.0);
  }
  return p;
}

QpProblem RandomGeneralProblem(std::mt19937_64* rng) {
  const int n = std::uniform_int_distribution<int>(1, 5)(*rng);
  const int m = std::uniform_int_distribution<int>(0, 3)(*rng);
  QpProblem p(n, m);
  Eigen::VectorXd point(n);
  for (int j = 0; j < n; ++j) {
    p.lo[j] = Uniform(rng, -2.0, 1.0);
    p.hi[j] = p.lo[j] + (Chance(rng, 0.05) ? 0.0 : Uniform(rng, 0.01, 2.0));
    point[j] = Uniform(rng, p.lo[j], p.hi[j]);
    p.u_nom[j] = Uniform(rng, -4.0, 4.0);
  }
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j) p.A(i, j) = Chance(rng, 0.2) ? 0.0 : Uniform(rng, -2.0, 2.0);
    p.b[i] = p.A.row(i).dot(point) - (Chance(rng, 0.3) ? 0.0 : Uniform(rng, 0.0, 1.0));
  }
  return p;
}

QpProblem RandomMultiRowProblem(std::mt19937_64* rng) {
  const int m = std::uniform_int_distribution<int>(2, 9)(*rng);
  QpProblem p(3, m);
  Eigen::Vector3d point;
  for (int j = 0; j < 3; ++j) {
    p.lo[j] = -0.1 * (Chance(rng, 0.8) ? 1.0 : Uniform(rng, 0.3, 1.5));
    p.hi[j] = 0.1 * (Chance(rng, 0.8) ? 1.0 : Uniform(rng, 0.3, 1.5));
    point[j] = Uniform(rng, p.lo[j], p.hi[j]);
  }
  Eigen::Vector3d direction(Uniform(rng, -1, 1), Uniform(rng, -1, 1), Uniform(rng, -1, 1));
  p.u_nom = direction.normalized() * Uniform(rng, 0.0, 1.5);
  for (int i = 0; i < m; ++i) {
    const double kind = Uniform(rng, 0.0, 1.0);
    if (i >= 1 && kind < 0.05) {
      p.A.row(i) = p.A.row(i - 1);  // a duplicate, sometimes with a slacker bound
      p.b[i] = p.b[i - 1] - (Chance(rng, 0.5) ? 0.0 : Uniform(rng, 0.0, 0.05));
      continue;
    }
    if (i >= 1 && kind < 0.10) {
      const double scale = Uniform(rng, 0.1, 10.0);  // a scaled duplicate
      p.A.row(i) = scale * p.A.row(i - 1);
      p.b[i] = scale * p.b[i - 1];
      continue;
    }
    if (i >= 2 && kind < 0.15) {  // a non-negative combination of the two rows before
      const double alpha = Uniform(rng, 0.1, 2.0);
      const double beta = Uniform(rng, 0.1, 2.0);
      p.A.row(i) = alpha * p.A.row(i - 1) + beta * p.A.row(i - 2);
      p.b[i] = alpha * p.b[i - 1] + beta * p.b[i - 2];
      continue;
    }
    Eigen::Vector3d normal(Uniform(rng, -1, 1), Uniform(rng, -1, 1), Uniform(rng, -1, 1));
    if (normal.norm() < 1e-3) normal = Eigen::Vector3d::UnitZ();
    for (int j = 0; j < 3; ++j) {
      if (Chance(rng, 0.1)) normal[j] = 0.0;
    }
    if (normal.norm() == 0.0) normal = -Eigen::Vector3d::UnitZ();
    p.A.row(i) = (normal.normalized() * std::pow(10.0, Uniform(rng, -2.0, 1.0))).transpose();
    // Tight at the point, or slack by up to a fifth of the row's range over the box.
    double inf = 0.0;
    double sup = 0.0;
    RowRange(p.A.row(i), p.lo, p.hi, &inf, &sup);
    p.b[i] = p.A.row(i).dot(point) - (Chance(rng, 0.4) ? 0.0 : Uniform(rng, 0.0, 0.2) * (sup - inf));
  }
  return p;
}

QpProblem RandomDegenerateProblem(std::mt19937_64* rng) {
  const int n = std::uniform_int_distribution<int>(1, 4)(*rng);
  const int m = std::uniform_int_distribution<int>(2, 6)(*rng);
  QpProblem p(n, m);
  for (int j = 0; j < n; ++j) {
    p.lo[j] = Uniform(rng, -1.0, 0.0);
    p.hi[j] = Chance(rng, 0.1) ? p.lo[j] : Uniform(rng, 0.0, 1.0);  // sometimes fixed
    p.u_nom[j] = Uniform(rng, -2.0, 2.0);
  }
  // Half the problems have halves as coefficients (sums round exactly, so "at the sup" is
  // exactly at it), half real ones of very different sizes (their sup is rounded).
  const bool exact = Chance(rng, 0.5);
  const auto random_row = [&](int i) {
    for (int j = 0; j < n; ++j) {
      if (Chance(rng, 0.25)) {
        p.A(i, j) = 0.0;
      } else if (exact) {
        p.A(i, j) = std::round(Uniform(rng, -4.0, 4.0)) / 2.0;
      } else {
        p.A(i, j) = Uniform(rng, -1.0, 1.0) * std::pow(10.0, Uniform(rng, -3.0, 1.0));
      }
    }
  };
  for (int i = 0; i < m; ++i) {
    const double kind = Uniform(rng, 0.0, 1.0);
    double inf = 0.0;
    double sup = 0.0;
    if (i >= 1 && kind < 0.15) {  // a duplicate with a tighter or equal bound
      p.A.row(i) = p.A.row(i - 1);
      RowRange(p.A.row(i), p.lo, p.hi, &inf, &sup);
      p.b[i] = std::min(sup, p.b[i - 1] + (Chance(rng, 0.5) ? 0.0 : Uniform(rng, 0.0, 0.3)));
      continue;
    }
    if (i >= 2 && kind < 0.25) {  // a combination of the two before, with the combined bound
      p.A.row(i) = p.A.row(i - 1) + p.A.row(i - 2);
      p.b[i] = p.b[i - 1] + p.b[i - 2];
      continue;
    }
    if (kind < 0.32) {  // a zero row: 0 >= b
      p.A.row(i).setZero();
      p.b[i] = Chance(rng, 0.7) ? 0.0 : Uniform(rng, 0.01, 0.5);
      continue;
    }
    random_row(i);
    RowRange(p.A.row(i), p.lo, p.hi, &inf, &sup);
    const double placement = Uniform(rng, 0.0, 1.0);
    if (placement < 0.25) {
      p.b[i] = sup;  // the row admits only a face of the box
    } else if (placement < 0.30) {
      p.b[i] = sup + Uniform(rng, 0.01, 0.5);  // infeasible on its own
    } else {
      p.b[i] = inf + (sup - inf) * Uniform(rng, 0.0, 1.0);  // jointly maybe infeasible
    }
  }
  return p;
}

QpStatus SolveByEnumeration(const QpProblem& problem, Eigen::VectorXd* u) {
  static ActiveSetReference reference;  // the tests are single-threaded
  int candidates = 0;
  u->resize(problem.num_vars());
  return reference.Solve(problem, 1e-9, ActiveSetReference::kMaxCandidates, u, &candidates);
}

}  // namespace cbfnav::solvers::testing
