#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "cbfnav/solvers/qp_solver.h"
#include "cbfnav/solvers/qp_solver_registry.h"

namespace cbfnav::solvers {

/// The NLopt backend: an nlopt::opt with the box as bounds, the rows as one vector inequality
/// constraint b - A u <= 0 and exact gradients, built once per (n, m) and reused. Each solve
/// starts from clip(u_nom, lo, hi) (or the previous solution with warm_start).
///
/// NLopt cannot certify infeasibility, so a row whose sup over the box is below b is reported
/// kInfeasible before NLopt runs, and an answer that breaks rows only jointly infeasible fails
/// Solve()'s re-check (kSolverError). A row whose b equals its sup over the box leaves a feasible
/// set without interior, on which SLSQP's subproblem can degenerate (NLopt then fails:
/// kSolverError, never a wrong answer); CbfQpFilter hands its backends such rows with the forced
/// coordinates already pinned (lo_j = hi_j).
///
/// Every NLopt "converged" code (SUCCESS, XTOL_REACHED, FTOL_REACHED) is re-checked by Solve()
/// for feasibility and optimality (the KKT test of kOptimalityTolerance, at the
/// optimality_tolerance option): an early stop is reported kInaccurate.
///
/// Algorithms (option `algorithm`, NLopt's names): LD_SLSQP, the default, is exact to about
/// 1e-10 here; AUGLAG / LD_AUGLAG with local_algorithm LD_TNEWTON are as accurate but slower;
/// LD_MMA and LD_CCSAQ converge slowly near the optimum (about 1e-5: give them a looser
/// optimality_tolerance) and need a feasible start, which is built for m <= 1 only
/// (kUnsupported for m > 1). Any other algorithm that accepts inequality constraints is allowed,
/// with no accuracy promise (e.g. LN_COBYLA).
///
/// Heap allocation: every solve allocates (nlopt::opt::optimize copies the bounds and builds the
/// algorithm's work arrays, and Solve()'s optimality re-check factorizes its least-squares
/// problems): 34 to 46 blocks per solve with LD_SLSQP at m = 1 to 9 in qp_backends_benchmark.
/// Not for a hard real-time loop.
class NloptQpSolver final : public QpSolver {
 public:
  static constexpr std::string_view kId = "nlopt";

  struct Options {
    /// NLopt's algorithm name (nlopt_algorithm_from_string); must accept inequality constraints.
    std::string algorithm = "LD_SLSQP";
    /// For the AUGLAG family: the subsidiary algorithm that minimizes each penalty subproblem
    /// (LD_TNEWTON: LD_LBFGS's line search fails on some of these problems).
    std::string local_algorithm = "LD_TNEWTON";
    /// Stop when a step changes every u_j by less than this (xtol_abs), in the units of u.
    double tolerance = 1e-10;
    /// Stop when a step changes the objective by less than this relative amount (ftol_rel).
    double relative_objective_tolerance = 1e-14;
    /// A point violating a row by at most this counts as feasible for NLopt's stopping tests.
    double constraint_tolerance = 1e-10;
    /// Limit on objective evaluations (NLopt's maxeval).
    int max_iterations = 500;
    /// Wall-time limit of one solve, in seconds (NLopt's maxtime, checked at each evaluation);
    /// reaching it gives kIterationLimit. The same meaning as ipopt's max_time_s.
    double max_time_s = 0.1;
    /// Start from the previous solution (clipped into the box) instead of clip(u_nom, lo, hi).
    bool warm_start = false;
    /// The tolerance of Solve()'s KKT re-check of a converged answer (kOptimalityTolerance).
    double optimality_tolerance = kOptimalityTolerance;

    bool IsValid(std::string* why) const;
    /// Keys: the field names above. Throws std::invalid_argument naming the key, the value and
    /// what is expected, for unknown keys and bad or out-of-range values.
    static Options FromMap(const SolverOptionMap& options);
  };

  NloptQpSolver();
  /// Throws std::invalid_argument when !options.IsValid().
  explicit NloptQpSolver(const Options& options);
  ~NloptQpSolver() override;

  std::string_view id() const override { return kId; }
  std::optional<double> optimality_tolerance() const override {
    return options_.optimality_tolerance;
  }
  const Options& options() const { return options_; }

 protected:
  void DoSolve(const QpProblem& problem, QpResult* result) override;

 private:
  struct Impl;  // holds the nlopt::opt; keeps <nlopt.hpp> out of this header
  Options options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cbfnav::solvers
