#include "active_set_reference.h"

#include <bit>
#include <cmath>
#include <limits>

#include "cbfnav/solvers/qp_arithmetic.h"

namespace cbfnav::solvers::testing {
namespace {

enum class VarState { kFree = 0, kAtLo = 1, kAtHi = 2 };

// 3^n 2^m, or -1 once it exceeds `limit`.
std::int64_t CountCandidates(int n, int m, std::int64_t limit) {
  std::int64_t count = 1;
  for (int j = 0; j < n; ++j) {
    count *= 3;
    if (count > limit) return -1;
  }
  for (int i = 0; i < m; ++i) {
    count *= 2;
    if (count > limit) return -1;
  }
  return count;
}

template <typename Vector>
bool SatisfiesRows(const QpProblem& problem, const Vector& u, double tolerance) {
  for (int i = 0; i < problem.num_rows(); ++i) {
    double lhs = 0.0;
    double magnitude = 1.0 + std::abs(problem.b[i]);
    for (int j = 0; j < problem.num_vars(); ++j) {
      const double term = problem.A(i, j) * u[j];
      lhs += term;
      magnitude += std::abs(term);
    }
    if (lhs < problem.b[i] - tolerance * magnitude) return false;
  }
  return true;
}

}  // namespace

QpStatus ActiveSetReference::Solve(const QpProblem& problem, double feasibility_tolerance,
                                    int max_candidates, Eigen::VectorXd* u, int* candidates) {
  const int n = problem.num_vars();
  const int m = problem.num_rows();
  const std::int64_t count = n > kMaxVars ? -1 : CountCandidates(n, m, max_candidates);
  if (count < 0) return QpStatus::kUnsupported;

  // The box projection of u_nom is optimal whenever it satisfies every row.
  candidate_ = problem.u_nom.array().max(problem.lo.array()).min(problem.hi.array());
  if (SatisfiesRows(problem, candidate_, 0.0)) {
    *u = candidate_;
    return QpStatus::kSolved;
  }
  for (int i = 0; i < m; ++i) {
    double magnitude = 0.0;
    const double sup = RowSupremumOverBox(problem.A.row(i), problem.lo, problem.hi, &magnitude);
    if (sup < problem.b[i] - feasibility_tolerance * (1.0 + std::abs(problem.b[i]) + magnitude)) {
      return QpStatus::kInfeasible;
    }
  }

  double best_objective = std::numeric_limits<double>::infinity();
  for (std::int64_t code = 0; code < count; ++code) {
    ++*candidates;
    const CandidateOutcome outcome = Evaluate(problem, code, feasibility_tolerance);
    if (outcome == CandidateOutcome::kOptimal) {
      *u = candidate_;
      return QpStatus::kSolved;
    }
    if (outcome == CandidateOutcome::kFeasible) {
      const double objective = (candidate_ - problem.u_nom).squaredNorm();
      if (objective < best_objective) {
        best_objective = objective;
        best_ = candidate_;
      }
    }
  }
  // Rounding defeated every KKT sign test; the optimum is still the best feasible candidate,
  // since the optimal active set is among those visited.
  if (best_objective < std::numeric_limits<double>::infinity()) {
    *u = best_;
    return QpStatus::kSolved;
  }
  return QpStatus::kInfeasible;
}

ActiveSetReference::CandidateOutcome ActiveSetReference::Evaluate(const QpProblem& problem,
                                                                    std::int64_t code,
                                                                    double tolerance) {
  const int n = problem.num_vars();
  const int m = problem.num_rows();
  const std::uint64_t row_mask = static_cast<std::uint64_t>(code) & ((std::uint64_t{1} << m) - 1);
  std::int64_t var_code = code >> m;

  // Decode: each variable free or at a bound; rows in the low bits of the code.
  const int k = std::popcount(row_mask);
  candidate_.resize(n);
  int r = 0;
  std::int64_t states = var_code;
  for (int j = 0; j < n; ++j, states /= 3) {
    const auto state = static_cast<VarState>(states % 3);
    if (state == VarState::kFree) ++r;
  }
  if (k > r) return CandidateOutcome::kSkipped;  // A_WR cannot have full row rank

  free_vars_.resize(r);
  r = 0;
  for (int j = 0; j < n; ++j, var_code /= 3) {
    switch (static_cast<VarState>(var_code % 3)) {
      case VarState::kFree:
        candidate_[j] = problem.u_nom[j];
        free_vars_[r++] = j;
        break;
      case VarState::kAtLo:
        candidate_[j] = problem.lo[j];
        break;
      case VarState::kAtHi:
        candidate_[j] = problem.hi[j];
        break;
    }
  }

  rows_.resize(k);
  rhs_.resize(k);
  if (k > 0) {
    a_wr_t_.resize(r, k);
    int q = 0;
    for (int i = 0; i < m; ++i) {
      if ((row_mask >> i & 1U) == 0) continue;
      rows_[q] = i;
      // With the free entries still at u_nom, b_i - A_i . candidate = b_W - A_WF u_F - A_WR
      // u_nom_R.
      rhs_[q] = problem.b[i] - problem.A.row(i).dot(candidate_);
      for (int p = 0; p < r; ++p) a_wr_t_(p, q) = problem.A(i, free_vars_[p]);
      ++q;
    }
    // A_WR^T P = Q R, so A_WR A_WR^T = P R^T R P^T and y = P R^-1 R^-T P^T rhs.
    qr_.compute(a_wr_t_);
    if (qr_.rank() < k) return CandidateOutcome::kSkipped;
    Vector z = qr_.colsPermutation().transpose() * rhs_;
    const auto r_k = qr_.matrixR().topLeftCorner(k, k).template triangularView<Eigen::Upper>();
    r_k.transpose().solveInPlace(z);
    r_k.solveInPlace(z);
    rhs_ = qr_.colsPermutation() * z;  // y = mu_W / 2
    for (int p = 0; p < r; ++p) candidate_[free_vars_[p]] += a_wr_t_.row(p).dot(rhs_);
  }

  for (int p = 0; p < r; ++p) {
    const int j = free_vars_[p];
    if (candidate_[j] < problem.lo[j] - BoundAllowance(problem.lo[j], tolerance) ||
        candidate_[j] > problem.hi[j] + BoundAllowance(problem.hi[j], tolerance)) {
      return CandidateOutcome::kInfeasible;
    }
  }
  if (!SatisfiesRows(problem, candidate_, tolerance)) return CandidateOutcome::kInfeasible;

  // KKT signs: mu_W = 2 y >= 0; at a fixed variable nu = 2 (u_j - u_nom_j) - (A_W^T mu)_j is
  // nu_lo >= 0 at lo and -nu_hi <= 0 at hi.
  const double mu_scale = k > 0 ? 2.0 * rhs_.cwiseAbs().maxCoeff() : 0.0;
  const double dual_tolerance =
      tolerance * (1.0 + 2.0 * (candidate_ - problem.u_nom).cwiseAbs().maxCoeff() +
                   mu_scale * (k > 0 ? problem.A.cwiseAbs().maxCoeff() : 0.0));
  for (int q = 0; q < k; ++q) {
    if (2.0 * rhs_[q] < -dual_tolerance) return CandidateOutcome::kFeasible;
  }
  int p = 0;
  for (int j = 0; j < n; ++j) {
    if (p < r && free_vars_[p] == j) {
      ++p;
      continue;
    }
    if (problem.lo[j] == problem.hi[j]) continue;  // a fixed variable's nu may take either sign
    double nu = 2.0 * (candidate_[j] - problem.u_nom[j]);
    for (int q = 0; q < k; ++q) nu -= 2.0 * rhs_[q] * problem.A(rows_[q], j);
    const bool at_lo = candidate_[j] == problem.lo[j];
    if ((at_lo && nu < -dual_tolerance) || (!at_lo && nu > dual_tolerance)) {
      return CandidateOutcome::kFeasible;
    }
  }
  return CandidateOutcome::kOptimal;
}

}  // namespace cbfnav::solvers::testing
