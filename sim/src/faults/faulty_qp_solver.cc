#include "cbfnav/sim/faults/faulty_qp_solver.h"

#include <stdexcept>
#include <string>

#include "schedule.h"

namespace cbfnav::sim {

FaultyQpSolver::FaultyQpSolver(std::unique_ptr<solvers::QpSolver> inner, const Faults& faults,
                               std::uint64_t seed)
    : inner_(std::move(inner)), faults_(faults), rng_(seed) {
  if (inner_ == nullptr) throw std::invalid_argument("FaultyQpSolver: no backend given");
  const double p_fail = faults_.failure_probability;
  const double p_timeout = faults_.timeout_probability;
  if (!(p_fail >= 0.0 && p_timeout >= 0.0 && p_fail + p_timeout <= 1.0)) {
    throw std::invalid_argument("FaultyQpSolver: failure_probability = " + std::to_string(p_fail) +
                                ", timeout_probability = " + std::to_string(p_timeout) +
                                ": expected both >= 0 with a sum <= 1");
  }
}

FaultyQpSolver::~FaultyQpSolver() = default;

void FaultyQpSolver::DoSolve(const solvers::QpProblem& problem, solvers::QpResult* result) {
  const double u = uniform_(rng_);
  if (InAnyWindow(faults_.failure_windows, t_s_) || u < faults_.failure_probability) {
    ++failures_;
    result->status = solvers::QpStatus::kSolverError;
    result->message = "injected failure";
    return;
  }
  if (u < faults_.failure_probability + faults_.timeout_probability) {
    ++timeouts_;
    result->status = solvers::QpStatus::kIterationLimit;
    result->message = "injected timeout (stopped at the time limit)";
    return;
  }
  inner_->Solve(problem, result);
}

}  // namespace cbfnav::sim
