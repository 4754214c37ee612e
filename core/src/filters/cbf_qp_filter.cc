#include "cbfnav/core/filters/cbf_qp_filter.h"

#include <stdexcept>

namespace cbfnav::core {

double SupOverBox(const Eigen::Vector3d& row, const Eigen::Vector3d& lo,
                  const Eigen::Vector3d& hi) {
  return row.cwiseProduct(lo).cwiseMax(row.cwiseProduct(hi)).sum();
}

CbfQpFilter::CbfQpFilter(std::unique_ptr<solvers::QpSolver> solver,
                         std::unique_ptr<solvers::QpSolver> fallback)
    : solver_(std::move(solver)), fallback_(std::move(fallback)) {
  if (solver_ == nullptr) throw std::invalid_argument("CbfQpFilter: no QP solver given");
  qp_result_.u.resize(3);
}

CbfQpFilter::~CbfQpFilter() = default;

void CbfQpFilter::DoFilter(const FilterRequest& request, FilterResult* result) {
  // eq. (vcbf_quad) / (dcbf_quad) with the kinematics p' = s u.
  const double sup = SupOverBox(result->constraint_row, request.u_lo, request.u_hi);
  const bool relax = sup < result->bound;
  result->enforced_bound = relax ? sup : result->bound;

  problem_.u_nom = request.u_nom;
  problem_.A.row(0) = result->constraint_row.transpose();
  problem_.b[0] = result->enforced_bound;
  problem_.lo = request.u_lo;
  problem_.hi = request.u_hi;

  if (SolveWith(*solver_, result)) {
    result->status = relax ? FilterStatus::kRelaxed : FilterStatus::kFiltered;
    return;
  }
  std::string failure = std::string(solver_->id()) + ": " + qp_result_.message;
  if (fallback_ != nullptr && SolveWith(*fallback_, result)) {
    // Relaxation is still reported: it is a property of the problem, not of the backend.
    result->status = relax ? FilterStatus::kRelaxed : FilterStatus::kFallback;
    result->fallback_used = true;
    result->message = "primary backend failed (" + failure + "); used " +
                      std::string(fallback_->id());
    return;
  }
  result->status = FilterStatus::kHold;
  result->u = HoldVelocity(request.u_lo, request.u_hi);
  result->solver_id = {};
  result->message = "backend failed (" + failure + "); holding";
}

bool CbfQpFilter::SolveWith(solvers::QpSolver& solver, FilterResult* result) {
  solver.Solve(problem_, &qp_result_);
  result->qp_status = qp_result_.status;
  result->iterations = qp_result_.iterations;
  result->solve_time_s += qp_result_.solve_time_s;
  if (!qp_result_.ok()) return false;
  result->u = qp_result_.u.head<3>();
  result->solver_id = qp_result_.solver_id;
  return true;
}

}  // namespace cbfnav::core
