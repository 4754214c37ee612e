#pragma once

// An independent oracle for the solver tests: exhaustive active-set enumeration, 3^n 2^m
// candidates (the analytic backend's method for m > 1 until the dual active-set method replaced
// it). Slow but simple, and it shares no code with the backend it checks.

#include <cstdint>

#include <Eigen/Core>
#include <Eigen/QR>

#include "cbfnav/solvers/qp_problem.h"
#include "cbfnav/solvers/qp_result.h"

namespace cbfnav::solvers::testing {

/// Solves the projection QP exactly by enumerating active sets: every variable at lo, at hi or
/// free, every row active (held with equality) or not. For each candidate the free variables
/// solve the equality-constrained least-distance problem
///   u_R = u_nom_R + A_WR^T y,   A_WR A_WR^T y = b_W - A_WF u_F - A_WR u_nom_R,   mu_W = 2 y,
/// and a candidate that is feasible and has non-negative multipliers (mu_W and the bound
/// multipliers from stationarity 2 (u - u_nom) = A^T mu + nu_lo - nu_hi) is the optimum, because
/// the objective is a projection and KKT is sufficient. Some optimal candidate always has
/// linearly independent active gradients, so rank-deficient candidates are skipped.
/// Workspaces have a fixed capacity: no heap allocation.
class ActiveSetReference {
 public:
  /// The most variables the fixed-capacity workspaces hold; 3^kMaxVars already exceeds
  /// kMaxCandidates, so every problem within the candidate limit fits.
  static constexpr int kMaxVars = 16;
  static constexpr int kMaxCandidates = 10'000'000;

  /// kSolved, kInfeasible (no candidate is feasible) or kUnsupported (3^n 2^m > max_candidates).
  QpStatus Solve(const QpProblem& problem, double feasibility_tolerance, int max_candidates,
                 Eigen::VectorXd* u, int* candidates);

 private:
  using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxVars, 1>;
  using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxVars, kMaxVars>;
  using IndexList = Eigen::Matrix<int, Eigen::Dynamic, 1, 0, kMaxVars, 1>;

  enum class CandidateOutcome { kSkipped, kInfeasible, kFeasible, kOptimal };

  /// Builds and checks the candidate `code` into candidate_.
  CandidateOutcome Evaluate(const QpProblem& problem, std::int64_t code, double tolerance);

  Vector candidate_;     // u of the candidate being examined
  Vector best_;          // the best feasible candidate so far
  Vector rhs_;           // k: b_W - A_WF u_F - A_WR u_nom_R, then the multipliers y
  Matrix a_wr_t_;        // r x k: A_WR^T
  IndexList free_vars_;  // R
  IndexList rows_;       // W
  Eigen::ColPivHouseholderQR<Matrix> qr_;
};

}  // namespace cbfnav::solvers::testing
