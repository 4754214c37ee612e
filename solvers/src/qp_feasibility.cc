#include "qp_feasibility.h"

#include <cmath>

namespace cbfnav::solvers::internal {

int FirstUnreachableRow(const QpProblem& problem, double rel_tol) {
  for (int i = 0; i < problem.num_rows(); ++i) {
    double magnitude = 0.0;
    const double sup = RowSupremumOverBox(problem.A.row(i), problem.lo, problem.hi, &magnitude);
    magnitude += 1.0 + std::abs(problem.b[i]);  // RowAllowance's scale at that corner
    if (sup < problem.b[i] - rel_tol * magnitude) return i;
  }
  return -1;
}

}  // namespace cbfnav::solvers::internal
