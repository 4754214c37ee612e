#include "cbfnav/solvers/qp_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <string>
#include <utility>

#include "qp_feasibility.h"

namespace cbfnav::solvers {
namespace {

using internal::FormatNumber;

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

// Resets every field but leaves u's storage in place, so a sized result never reallocates.
void ResetResult(std::string_view solver_id, int num_vars, QpResult* result) {
  result->status = QpStatus::kNotSolved;
  if (result->u.size() != num_vars) result->u.resize(num_vars);
  result->u.setZero();
  result->objective = 0.0;
  result->iterations = 0;
  result->solve_time_s = 0.0;
  result->backend_code = 0;
  result->message.clear();
  result->solver_id = solver_id;
}

// A backend's "solved" is trusted only after this: u finite, inside the box and satisfying every
// row within kFeasibilityTolerance. Entries within tolerance outside the box are clamped onto it,
// so a solved u never exceeds the box (a hard actuator limit for the filter).
// Returns an empty string when u passes.
std::string RecheckAnswer(const QpProblem& problem, Eigen::VectorXd* u) {
  for (int j = 0; j < problem.num_vars(); ++j) {
    const double x = (*u)[j];
    if (!std::isfinite(x)) return "u[" + std::to_string(j) + "] = " + FormatNumber(x);
    const double lo = problem.lo[j];
    const double hi = problem.hi[j];
    if (x < lo - internal::BoundAllowance(lo, kFeasibilityTolerance) ||
        x > hi + internal::BoundAllowance(hi, kFeasibilityTolerance)) {
      return "u[" + std::to_string(j) + "] = " + FormatNumber(x) + " is outside [" +
             FormatNumber(lo) + ", " + FormatNumber(hi) + "]";
    }
    (*u)[j] = std::clamp(x, lo, hi);
  }
  for (int i = 0; i < problem.num_rows(); ++i) {
    const double lhs = problem.A.row(i).dot(*u);
    const double allowance = internal::RowAllowance(problem, i, *u, kFeasibilityTolerance);
    if (lhs < problem.b[i] - allowance) {
      return "row " + std::to_string(i) + ": A u = " + FormatNumber(lhs) +
             " < b = " + FormatNumber(problem.b[i]) + " (allowance " + FormatNumber(allowance) +
             ")";
    }
  }
  return {};
}

// Records a failure; never throws, even if composing the message cannot allocate.
void Fail(QpStatus status, std::string_view solver_id, std::string_view what,
          std::string_view detail, QpResult* result) noexcept {
  result->status = status;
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

void QpSolver::Solve(const QpProblem& problem, QpResult* result) {
  try {
    ResetResult(id(), problem.num_vars(), result);
    if (std::string why = ValidateQpProblem(problem); !why.empty()) {
      result->status = QpStatus::kInvalidInput;
      result->message = std::move(why);
      return;
    }
    const auto start = std::chrono::steady_clock::now();
    DoSolve(problem, result);
    result->solve_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (result->status != QpStatus::kSolved) return;
    if (std::string why = RecheckAnswer(problem, &result->u); !why.empty()) {
      Fail(QpStatus::kSolverError, id(), "reported solved, but the re-check failed: ", why, result);
      return;
    }
    result->objective = (result->u - problem.u_nom).squaredNorm();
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
