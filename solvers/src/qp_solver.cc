#include "cbfnav/solvers/qp_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <string>
#include <utility>

#include "cbfnav/frames/format.h"
#include "cycle_clock.h"
#include "qp_feasibility.h"
#include "qp_optimality.h"

namespace cbfnav::solvers {
namespace {

std::string SizeMismatch(std::string_view field, Eigen::Index actual, std::string_view what,
                         Eigen::Index expected) {
  std::string message(field);
  message += " has " + std::to_string(actual) + " ";
  message += what;
  message += ", expected " + std::to_string(expected);
  return message;
}

// "u_nom[2] = nan is not finite", or empty.
std::string FirstNonFinite(std::string_view field, const Eigen::VectorXd& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      return std::string(field) + "[" + std::to_string(i) + "] = " + FormatNumber(v[i]) +
             " is not finite";
    }
  }
  return {};
}

// Resets every field but u, whose storage stays in place (a sized result never reallocates) and
// whose contents DoSolve overwrites; ClearAnswer zeroes it on every exit without an answer.
void ResetResult(std::string_view solver_id, int num_vars, QpResult* result) {
  result->status = QpStatus::kNotSolved;
  if (result->u.size() != num_vars) result->u.resize(num_vars);
  result->objective = 0.0;
  result->iterations = 0;
  result->solve_time_s = 0.0;
  result->solve_time_measured = false;
  result->backend_code = 0;
  result->message.clear();
  result->solver_id = solver_id;
}

void ClearAnswer(QpResult* result) { result->u.setZero(); }

// The number of variables as a compile-time constant where it is the filter's (kN = 3, so the
// loops below unroll) and at run time otherwise (kN = 0).
template <int kN>
int Size(const QpProblem& problem) {
  return kN > 0 ? kN : problem.num_vars();
}

// Whether the problem is valid, without composing a message (ValidateQpProblem says why not):
// the path every solve takes, so it allocates nothing and reads each number once. Sizes are
// checked by the caller.
template <int kN>
bool NumbersAreValid(const QpProblem& problem) {
  const int n = Size<kN>(problem);
  const int m = problem.num_rows();
  // x * 0 is NaN exactly when x is NaN or infinite, so one sum tests every number.
  double zero = 0.0;
  bool ordered = true;
  for (int j = 0; j < n; ++j) {
    zero += problem.u_nom[j] * 0.0 + problem.lo[j] * 0.0 + problem.hi[j] * 0.0;
    ordered = ordered && problem.lo[j] <= problem.hi[j];
  }
  for (int i = 0; i < m; ++i) {
    zero += problem.b[i] * 0.0;
    for (int j = 0; j < n; ++j) zero += problem.A(i, j) * 0.0;
  }
  return ordered && zero == 0.0;
}

bool SizesAreValid(const QpProblem& problem) {
  const Eigen::Index n = problem.u_nom.size();
  const Eigen::Index m = problem.b.size();
  return n > 0 && problem.lo.size() == n && problem.hi.size() == n && problem.A.rows() == m &&
         (m == 0 || problem.A.cols() == n);
}

bool IsValidProblem(const QpProblem& problem) {
  if (!SizesAreValid(problem)) return false;
  return problem.num_vars() == 3 ? NumbersAreValid<3>(problem) : NumbersAreValid<0>(problem);
}

// A backend's "solved" is trusted only after this: u finite, inside the box and satisfying every
// row within kFeasibilityTolerance. Entries within tolerance outside the box are clamped onto it,
// so a solved u never exceeds the box (a hard actuator limit for the filter). Returns -1 when u
// passes, otherwise the failing variable j (0..n-1) or row n + i, before any clamping of u.
template <int kN>
int FirstRecheckFailure(const QpProblem& problem, Eigen::VectorXd* u) {
  const int n = Size<kN>(problem);
  double* x = u->data();
  for (int j = 0; j < n; ++j) {
    const double lo = problem.lo[j];
    const double hi = problem.hi[j];
    if (x[j] >= lo && x[j] <= hi) continue;  // the common case: no allowance to compute
    if (!(x[j] >= lo - BoundAllowance(lo, kFeasibilityTolerance) &&
          x[j] <= hi + BoundAllowance(hi, kFeasibilityTolerance))) {
      return j;  // also NaN
    }
  }
  for (int j = 0; j < n; ++j) x[j] = std::clamp(x[j], problem.lo[j], problem.hi[j]);
  for (int i = 0; i < problem.num_rows(); ++i) {
    double lhs = 0.0;
    for (int j = 0; j < n; ++j) lhs += problem.A(i, j) * x[j];
    if (lhs >= problem.b[i]) continue;
    if (lhs < problem.b[i] - internal::RowAllowance(problem, i, *u, kFeasibilityTolerance)) {
      return n + i;
    }
  }
  return -1;
}

int FirstRecheckFailure(const QpProblem& problem, Eigen::VectorXd* u) {
  return problem.num_vars() == 3 ? FirstRecheckFailure<3>(problem, u)
                                 : FirstRecheckFailure<0>(problem, u);
}

double Objective(const QpProblem& problem, const Eigen::VectorXd& u) {
  double objective = 0.0;
  for (int j = 0; j < problem.num_vars(); ++j) {
    const double d = u[j] - problem.u_nom[j];
    objective += d * d;
  }
  return objective;
}

// What FirstRecheckFailure found, for the message (u is the backend's answer, row checks at its
// clamped value).
std::string DescribeRecheckFailure(const QpProblem& problem, const Eigen::VectorXd& u,
                                   int failure) {
  const int n = problem.num_vars();
  if (failure < n) {
    const int j = failure;
    const std::string where = "u[" + std::to_string(j) + "] = " + FormatNumber(u[j]);
    if (!std::isfinite(u[j])) return where;
    return where + " is outside [" + FormatNumber(problem.lo[j]) + ", " +
           FormatNumber(problem.hi[j]) + "]";
  }
  const int i = failure - n;
  const double lhs = problem.A.row(i).dot(u);
  const double allowance = internal::RowAllowance(problem, i, u, kFeasibilityTolerance);
  return "row " + std::to_string(i) + ": A u = " + FormatNumber(lhs) +
         " < b = " + FormatNumber(problem.b[i]) + " (allowance " + FormatNumber(allowance) + ")";
}

// Records a failure; never throws, even if composing the message cannot allocate.
void Fail(QpStatus status, std::string_view solver_id, std::string_view what,
          std::string_view detail, QpResult* result) noexcept {
  result->status = status;
  ClearAnswer(result);
  try {
    result->message.assign(solver_id).append(" ").append(what).append(detail);
  } catch (...) {
    result->message.clear();
  }
}

}  // namespace

std::string_view ToString(QpStatus status) {
  switch (status) {
    case QpStatus::kNotSolved:
      return "not_solved";
    case QpStatus::kSolved:
      return "solved";
    case QpStatus::kInfeasible:
      return "infeasible";
    case QpStatus::kIterationLimit:
      return "iteration_limit";
    case QpStatus::kInvalidInput:
      return "invalid_input";
    case QpStatus::kUnsupported:
      return "unsupported";
    case QpStatus::kSolverError:
      return "solver_error";
    case QpStatus::kInaccurate:
      return "inaccurate";
  }
  return "unknown";
}

std::string ValidateQpProblem(const QpProblem& problem) {
  const Eigen::Index n = problem.u_nom.size();
  if (n == 0) return "u_nom is empty: the problem needs at least one variable";
  if (problem.lo.size() != n) return SizeMismatch("lo", problem.lo.size(), "entries", n);
  if (problem.hi.size() != n) return SizeMismatch("hi", problem.hi.size(), "entries", n);
  if (problem.A.rows() != problem.b.size()) {
    return "A has " + std::to_string(problem.A.rows()) + " rows but b has " +
           std::to_string(problem.b.size()) + " entries";
  }
  if (problem.A.rows() > 0 && problem.A.cols() != n) {
    return SizeMismatch("A", problem.A.cols(), "columns", n) + " (the size of u_nom)";
  }
  const bool all_finite = problem.u_nom.allFinite() && problem.b.allFinite() &&
                          problem.lo.allFinite() && problem.hi.allFinite() && problem.A.allFinite();
  if (all_finite && (problem.lo.array() <= problem.hi.array()).all()) return {};
  // Something is wrong: find the first offender for the message.
  for (const auto& [field, vector] :
       {std::pair<std::string_view, const Eigen::VectorXd*>{"u_nom", &problem.u_nom},
        {"b", &problem.b},
        {"lo", &problem.lo},
        {"hi", &problem.hi}}) {
    if (std::string message = FirstNonFinite(field, *vector); !message.empty()) return message;
  }
  for (Eigen::Index i = 0; i < problem.A.rows(); ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      if (!std::isfinite(problem.A(i, j))) {
        return "A[" + std::to_string(i) + "][" + std::to_string(j) +
               "] = " + FormatNumber(problem.A(i, j)) + " is not finite";
      }
    }
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    if (problem.lo[j] > problem.hi[j]) {
      return "lo[" + std::to_string(j) + "] = " + FormatNumber(problem.lo[j]) + " > hi[" +
             std::to_string(j) + "] = " + FormatNumber(problem.hi[j]);
    }
  }
  return {};
}

QpSolver::QpSolver() : clock_(&internal::CycleClock::Get()) {}

QpSolver::~QpSolver() = default;

std::optional<double> QpSolver::optimality_tolerance() const { return kOptimalityTolerance; }

void QpSolver::Solve(const QpProblem& problem, QpResult* result) {
  try {
    ResetResult(id(), problem.num_vars(), result);
    if (!IsValidProblem(problem)) {
      ClearAnswer(result);
      result->status = QpStatus::kInvalidInput;
      result->message = ValidateQpProblem(problem);
      return;
    }
    const bool timed = solves_until_timed_ == 0;
    const std::int64_t start = timed ? clock_->Now() : 0;
    DoSolve(problem, result);
    if (timed) {
      last_solve_time_s_ = clock_->Seconds(start, clock_->Now());
      solves_until_timed_ = last_solve_time_s_ < kCheapSolve_s ? kTimingStride - 1 : 0;
    } else {
      --solves_until_timed_;
    }
    result->solve_time_s = last_solve_time_s_;
    result->solve_time_measured = timed;
    if (result->status != QpStatus::kSolved) return ClearAnswer(result);
    if (const int failure = FirstRecheckFailure(problem, &result->u); failure >= 0) {
      Fail(QpStatus::kSolverError, id(), "reported solved, but the re-check failed: ",
           DescribeRecheckFailure(problem, result->u, failure), result);
      return;
    }
    if (!optimality_tolerance_known_) {  // a backend's options are fixed at construction
      optimality_tolerance_ = optimality_tolerance();
      optimality_tolerance_known_ = true;
    }
    if (optimality_tolerance_) {
      if (!optimality_) optimality_ = std::make_unique<internal::OptimalityCheck>();
      if (std::string why = optimality_->Check(problem, result->u, *optimality_tolerance_);
          !why.empty()) {
        Fail(QpStatus::kInaccurate, id(), "reported solved, but the optimality re-check failed: ",
             why, result);
        return;
      }
    }
    result->objective = Objective(problem, result->u);
  } catch (const std::exception& e) {
    Fail(QpStatus::kSolverError, id(), "threw: ", e.what(), result);
  } catch (...) {
    Fail(QpStatus::kSolverError, id(), "threw a non-standard exception", {}, result);
  }
}

QpResult QpSolver::Solve(const QpProblem& problem) {
  QpResult result;
  Solve(problem, &result);
  return result;
}

}  // namespace cbfnav::solvers
