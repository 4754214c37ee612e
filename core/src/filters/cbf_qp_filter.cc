#include "cbfnav/core/filters/cbf_qp_filter.h"

#include <stdexcept>

#include "cbfnav/solvers/qp_arithmetic.h"

namespace cbfnav::core {
namespace {

// Rounding of a relaxed bound's sup, not a real slack: a row this close to its sup is at it.
constexpr double kFaceTolerance = 1e-12;

// For each row at its sup over the request's box (within kFaceTolerance), fixes each coordinate
// the row involves at the bound its coefficient points to: the only points of the box that meet
// the row. The feasible set is unchanged; it no longer looks like one without interior.
void PinForcedFaces(const FilterRequest& request, solvers::QpProblem* problem) {
  for (int i = 0; i < problem->num_rows(); ++i) {
    double magnitude = 0.0;
    const double sup = solvers::RowSupremumOverBox(problem->A.row(i), request.u_lo, request.u_hi,
                                                   &magnitude);
    const double b = problem->b[i];
    if (sup > b + kFaceTolerance * (1.0 + std::abs(b) + magnitude)) continue;
    for (int j = 0; j < 3; ++j) {
      const double a = problem->A(i, j);
      if (a > 0.0) problem->lo[j] = problem->hi[j];
      if (a < 0.0) problem->hi[j] = problem->lo[j];
    }
  }
}

}  // namespace

CbfQpFilter::CbfQpFilter(std::unique_ptr<solvers::QpSolver> solver,
                         std::unique_ptr<solvers::QpSolver> fallback)
    : solver_(std::move(solver)), fallback_(std::move(fallback)) {
  if (solver_ == nullptr) throw std::invalid_argument("CbfQpFilter: no QP solver given");
  for (int m = 0; m <= kMaxFilterRows; ++m) problems_[m].Resize(3, m);
  qp_result_.u.resize(3);
}

CbfQpFilter::~CbfQpFilter() = default;

void CbfQpFilter::DoFilter(const FilterRequest& request, FilterResult* result) {
  // eq. (vcbf_quad) / (dcbf_quad) with the kinematics p' = s u, one row per condition.
  const int m = result->rows.size();
  solvers::QpProblem& problem = problems_[m];
  bool relax = false;
  for (int i = 0; i < m; ++i) {
    FilterRow& row = result->rows[i];
    const double sup = solvers::RowSupremumOverBox(row.row, request.u_lo, request.u_hi);
    if (sup < row.bound) {
      row.enforced_bound = sup;
      relax = true;
    }
    problem.A.row(i) = row.row.transpose();
    problem.b[i] = row.enforced_bound;
  }
  problem.u_nom = request.u_nom;
  problem.lo = request.u_lo;
  problem.hi = request.u_hi;
  PinForcedFaces(request, &problem);
  result->row_tolerance = solvers::kFeasibilityTolerance;  // Solve()'s re-check

  if (SolveWith(*solver_, problem, result)) {
    result->status = relax ? FilterStatus::kRelaxed : FilterStatus::kFiltered;
    return;
  }
  std::string failure = std::string(solver_->id()) + ": " + qp_result_.message;
  if (fallback_ != nullptr && SolveWith(*fallback_, problem, result)) {
    // Relaxation is still reported: it is a property of the problem, not of the backend.
    result->status = relax ? FilterStatus::kRelaxed : FilterStatus::kFallback;
    result->fallback_used = true;
    result->message = "primary backend failed (" + failure + "); used " +
                      std::string(fallback_->id());
    return;
  }
  result->status = FilterStatus::kFilterFailed;
  result->u = HoldVelocity(request.u_lo, request.u_hi);
  result->solver_id = {};
  result->message = "backend failed (" + failure + "); holding";
}

bool CbfQpFilter::SolveWith(solvers::QpSolver& solver, const solvers::QpProblem& problem,
                            FilterResult* result) {
  solver.Solve(problem, &qp_result_);
  result->qp_status = qp_result_.status;
  result->iterations = qp_result_.iterations;
  result->solve_time_s += qp_result_.solve_time_s;
  if (!qp_result_.ok()) return false;
  result->u = qp_result_.u.head<3>();
  result->solver_id = qp_result_.solver_id;
  return true;
}

}  // namespace cbfnav::core
