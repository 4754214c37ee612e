#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include "cbfnav/sim/faults/fault_spec.h"
#include "cbfnav/solvers/qp_solver.h"

namespace cbfnav::sim {

/// A QP backend decorator that makes another backend fail or time out, for testing the safety
/// filter's fallback. Per solve it draws one uniform number u: u < failure_probability (or the
/// simulated time inside a failure window) gives kSolverError; then u < failure_probability +
/// timeout_probability gives kIterationLimit, as a backend stopped at its time limit would. The
/// timeout is simulated, not slept: the simulator models no compute time, so it costs neither
/// simulated nor wall time. Otherwise the inner backend solves. The id is the inner backend's.
class FaultyQpSolver final : public solvers::QpSolver {
 public:
  struct Faults {
    double failure_probability = 0.0;   ///< in [0, 1]
    double timeout_probability = 0.0;   ///< in [0, 1 - failure_probability]
    std::vector<TimeWindow> failure_windows;  ///< simulated time, s
  };

  /// Throws std::invalid_argument when `inner` is null or the probabilities are out of range.
  FaultyQpSolver(std::unique_ptr<solvers::QpSolver> inner, const Faults& faults,
                 std::uint64_t seed);
  ~FaultyQpSolver() override;

  std::string_view id() const override { return inner_->id(); }
  /// The wrapped backend's (an exact one's answers are not re-checked for optimality twice).
  std::optional<double> optimality_tolerance() const override {
    return inner_->optimality_tolerance();
  }

  /// The simulated time of the next solves, for the failure windows.
  void set_time(double t_s) { t_s_ = t_s; }

  int failures() const { return failures_; }
  int timeouts() const { return timeouts_; }

 protected:
  void DoSolve(const solvers::QpProblem& problem, solvers::QpResult* result) override;

 private:
  std::unique_ptr<solvers::QpSolver> inner_;
  Faults faults_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  double t_s_ = 0.0;
  int failures_ = 0;
  int timeouts_ = 0;
};

}  // namespace cbfnav::sim
