#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "cbfnav/solvers/qp_solver.h"
#include "cbfnav/solvers/qp_solver_registry.h"

namespace cbfnav::solvers {

/// The Ipopt backend: the QP as an Ipopt TNLP (diagonal Hessian 2 I, dense constant Jacobian A).
/// One IpoptApplication is created and initialized per backend object and reused for every
/// solve; it prints nothing. Hessian and Jacobians are declared constant, and each solve starts
/// from the previous solution and multipliers when warm_start is set (the first, and any solve
/// after n or m changes, starts from clip(u_nom, lo, hi)).
///
/// Solve_Succeeded and Solved_To_Acceptable_Level are re-checked by Solve() for feasibility and
/// optimality (the KKT test of kOptimalityTolerance, at the optimality_tolerance option): an early
/// stop is reported kInaccurate. A feasible set without interior (a row at its sup over the box)
/// is approached slowly by an interior point; CbfQpFilter pins such rows' coordinates first.
///
/// Heap allocation: every solve allocates (Ipopt's iterate vectors and MUMPS' factorizations,
/// 0.8 to 2.1 MB each): about 9,500 to 19,000 blocks per solve at m = 1 to 9 in
/// qp_backends_benchmark. Not for a hard real-time loop. Not thread-safe (see the registry).
class IpoptQpSolver final : public QpSolver {
 public:
  static constexpr std::string_view kId = "ipopt";

  struct Options {
    /// Ipopt's convergence tolerance (option tol) on the KKT error. Tight, because an interior
    /// point's bias near a weakly active bound is about the final barrier parameter divided by
    /// the distance to it; 1e-12 keeps answers within 1e-6 of the exact optimum.
    double tolerance = 1e-12;
    /// Ipopt's iteration limit (max_iter).
    int max_iterations = 100;
    /// Wall-time limit of one solve, in seconds, checked at every Ipopt iteration
    /// (intermediate_callback: Ipopt 3.11 has no wall-time option, and its max_cpu_time counts
    /// the whole process's CPU time). Reaching it gives kIterationLimit. The same meaning as
    /// nlopt's max_time_s.
    double max_time_s = 1.0;
    /// Ipopt's barrier update: "monotone" or "adaptive" (mu_strategy).
    std::string mu_strategy = "monotone";
    /// Ipopt's initial barrier parameter (mu_init); small, as the QP starts near its optimum.
    double mu_init = 1e-4;
    /// Start from the previous solution and multipliers (warm_start_init_point).
    bool warm_start = true;
    /// The tolerance of Solve()'s KKT re-check of a converged answer (kOptimalityTolerance).
    double optimality_tolerance = kOptimalityTolerance;

    bool IsValid(std::string* why) const;
    /// Keys: the field names above. Throws std::invalid_argument naming the key, the value and
    /// what is expected, for unknown keys and bad or out-of-range values.
    static Options FromMap(const SolverOptionMap& options);
  };

  IpoptQpSolver();
  /// Throws std::invalid_argument when !options.IsValid() or Ipopt rejects its options.
  explicit IpoptQpSolver(const Options& options);
  ~IpoptQpSolver() override;

  std::string_view id() const override { return kId; }
  std::optional<double> optimality_tolerance() const override {
    return options_.optimality_tolerance;
  }
  const Options& options() const { return options_; }

 protected:
  void DoSolve(const QpProblem& problem, QpResult* result) override;

 private:
  struct Impl;  // holds the IpoptApplication and the TNLP; keeps Ipopt's headers out of here
  Options options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cbfnav::solvers
