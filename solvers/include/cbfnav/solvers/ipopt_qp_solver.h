#pragma once

#include <memory>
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
    /// Ipopt's limit on the CPU time of one solve, in seconds (max_cpu_time).
    double max_time_s = 1.0;
    /// Ipopt's barrier update: "monotone" or "adaptive" (mu_strategy).
    std::string mu_strategy = "monotone";
    /// Ipopt's initial barrier parameter (mu_init); small, as the QP starts near its optimum.
    double mu_init = 1e-4;
    /// Start from the previous solution and multipliers (warm_start_init_point).
    bool warm_start = true;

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
  const Options& options() const { return options_; }

 protected:
  void DoSolve(const QpProblem& problem, QpResult* result) override;

 private:
  struct Impl;  // holds the IpoptApplication and the TNLP; keeps Ipopt's headers out of here
  Options options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cbfnav::solvers
