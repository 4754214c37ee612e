#include "qp_feasibility.h"

#include <charconv>
#include <cmath>

namespace cbfnav::solvers::internal {

namespace {

// The maximizing corner of a.u over the box: each coordinate at the bound its coefficient points
// to. Returns the sup and, in *magnitude, sum_j |a_j u_j| there.
double SupremumAndMagnitude(const QpProblem& problem, int row, double* magnitude) {
  double sup = 0.0;
  double sum_abs = 0.0;
  for (int j = 0; j < problem.num_vars(); ++j) {
    const double a = problem.A(row, j);
    const double term = a > 0.0 ? a * problem.hi[j] : (a < 0.0 ? a * problem.lo[j] : 0.0);
    sup += term;
    sum_abs += std::abs(term);
  }
  if (magnitude != nullptr) *magnitude = sum_abs;
  return sup;
}

}  // namespace

double RowSupremumOverBox(const QpProblem& problem, int row) {
  return SupremumAndMagnitude(problem, row, nullptr);
}

double RowAllowance(const QpProblem& problem, int row, const Eigen::VectorXd& u, double rel_tol) {
  double magnitude = 1.0 + std::abs(problem.b[row]);
  for (int j = 0; j < problem.num_vars(); ++j) magnitude += std::abs(problem.A(row, j) * u[j]);
  return rel_tol * magnitude;
}

int FirstUnreachableRow(const QpProblem& problem, double rel_tol) {
  for (int i = 0; i < problem.num_rows(); ++i) {
    double magnitude = 0.0;
    const double sup = SupremumAndMagnitude(problem, i, &magnitude);
    // The allowance is RowAllowance's at the maximizing corner.
    if (sup < problem.b[i] - rel_tol * (1.0 + std::abs(problem.b[i]) + magnitude)) return i;
  }
  return -1;
}

bool RowForcesItsFace(const QpProblem& problem, int row, double rel_tol) {
  double magnitude = 0.0;
  const double sup = SupremumAndMagnitude(problem, row, &magnitude);
  return sup <= problem.b[row] + rel_tol * (1.0 + std::abs(problem.b[row]) + magnitude);
}

void PinForcedFaces(const QpProblem& problem, double* lo, double* hi) {
  constexpr double kFaceTolerance = 1e-12;  // rounding of the filter's sup, not a real slack
  for (int i = 0; i < problem.num_rows(); ++i) {
    if (!RowForcesItsFace(problem, i, kFaceTolerance)) continue;
    for (int j = 0; j < problem.num_vars(); ++j) {
      const double a = problem.A(i, j);
      if (a > 0.0) lo[j] = hi[j];
      if (a < 0.0) hi[j] = lo[j];
    }
  }
}

std::string FormatNumber(double value) {
  char buffer[32];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  if (error != std::errc()) return "?";
  return std::string(buffer, end);
}

}  // namespace cbfnav::solvers::internal
