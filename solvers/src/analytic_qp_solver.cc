#include "cbfnav/solvers/analytic_qp_solver.h"

#include <algorithm>
#include <cmath>

#include "dual_active_set.h"
#include "option_reader.h"
#include "qp_feasibility.h"

namespace cbfnav::solvers {

bool AnalyticQpSolver::Options::IsValid(std::string* why) const {
  const internal::RangeCheck check(kId, why);
  // Up to the re-check's tolerance, so that an answer accepted here is accepted by Solve().
  return check.InRange("feasibility_tolerance", feasibility_tolerance, 0.0,
                       kFeasibilityTolerance) &&
         check.InRange("max_steps", max_steps, 1, 1'000'000);
}

AnalyticQpSolver::Options AnalyticQpSolver::Options::FromMap(const SolverOptionMap& options) {
  return internal::ParseOptions<Options>(kId, options, [](auto& reader, Options& parsed) {
    reader.Read("feasibility_tolerance", &parsed.feasibility_tolerance);
    reader.Read("max_steps", &parsed.max_steps);
  });
}

AnalyticQpSolver::AnalyticQpSolver() : AnalyticQpSolver(Options{}) {}

AnalyticQpSolver::AnalyticQpSolver(const Options& options)
    : options_(options),
      rows3_(std::make_unique<internal::DualActiveSet<3>>()),
      rows_(std::make_unique<internal::DualActiveSet<Eigen::Dynamic>>()) {
  internal::RequireValid(options_);
}

AnalyticQpSolver::~AnalyticQpSolver() = default;

void AnalyticQpSolver::DoSolve(const QpProblem& problem, QpResult* result) {
  result->status = SolveValidated(problem, &result->u, &result->iterations);
  if (result->status == QpStatus::kInfeasible) {
    result->message = "no u in the box satisfies A u >= b";
  } else if (result->status == QpStatus::kSolverError) {
    result->message = "the dual active-set method reached max_steps = " +
                      std::to_string(options_.max_steps) + " (rounding-induced cycling)";
  }
}

QpStatus AnalyticQpSolver::SolveValidated(const QpProblem& problem, Eigen::VectorXd* u,
                                          int* steps) {
  int taken = 0;
  QpStatus status;
  if (problem.num_rows() <= 1) {
    status = SolveOneRow(problem, u);
  } else if (problem.num_vars() == 3 &&
             problem.num_rows() <= internal::DualActiveSet<3>::kMaxFixedRows) {
    status = rows3_->Solve(problem, options_.feasibility_tolerance, options_.max_steps, u, &taken);
  } else {
    status = rows_->Solve(problem, options_.feasibility_tolerance, options_.max_steps, u, &taken);
  }
  if (steps != nullptr) *steps = taken;
  return status;
}

namespace {

// eq. (vcbf_quad) / (dcbf_quad) with m <= 1: u(t) = clip(u_nom + t a, lo, hi), where t = mu / 2 is
// the smallest t >= 0 with a . u(t) >= b. kN is n when known at compile time (the paper's 3,
// so the loops unroll and the breakpoints live on the stack), Eigen::Dynamic otherwise.
// `breakpoints` holds 2 n entries. Returns false if b exceeds the box's sup (beyond rounding).
template <int kN, typename Breakpoint>
bool ProjectOntoRowInBox(const QpProblem& problem, int n, double feasibility_tolerance,
                         Breakpoint* breakpoints, double* u) {
  const int size = kN == Eigen::Dynamic ? n : kN;
  const double* u_nom = problem.u_nom.data();
  const double* lo = problem.lo.data();
  const double* hi = problem.hi.data();
  for (int j = 0; j < size; ++j) u[j] = std::min(std::max(u_nom[j], lo[j]), hi[j]);
  if (problem.num_rows() == 0) return true;

  const double* a = problem.A.data();  // the single row: contiguous in a 1 x n matrix
  const double b = problem.b[0];
  double g = 0.0;  // a . u(t) at the current t
  for (int j = 0; j < size; ++j) g += a[j] * u[j];
  if (g >= b) return true;  // the row holds at clip(u_nom)

  // Each coordinate with a_j != 0 is free (slope a_j^2) on [enter, leave], at a bound outside.
  int count = 0;
  double slope = 0.0;
  for (int j = 0; j < size; ++j) {
    const double a_j = a[j];
    if (a_j == 0.0) continue;
    const double t_lo = (lo[j] - u_nom[j]) / a_j;
    const double t_hi = (hi[j] - u_nom[j]) / a_j;
    const double enter = std::min(t_lo, t_hi);
    const double leave = std::max(t_lo, t_hi);
    if (leave <= 0.0) continue;  // at its bound for every t > 0
    if (enter <= 0.0) {
      slope += a_j * a_j;
    } else {
      breakpoints[count++] = {enter, a_j * a_j};
    }
    breakpoints[count++] = {leave, -a_j * a_j};
  }
  const auto earlier = [](const Breakpoint& x, const Breakpoint& y) { return x.t < y.t; };
  if constexpr (kN == Eigen::Dynamic) {
    std::sort(breakpoints, breakpoints + count, earlier);
  } else {
    // At most 2 kN entries: insertion, which std::sort would also pick for so few.
    for (int k = 1; k < count; ++k) {
      std::rotate(std::upper_bound(breakpoints, breakpoints + k, breakpoints[k], earlier),
                  breakpoints + k, breakpoints + k + 1);
    }
  }

  double t = 0.0;
  bool found = false;
  for (int k = 0; k < count && !found; ++k) {
    const double g_next = g + slope * (breakpoints[k].t - t);
    if (g_next >= b) {
      // g < b <= g_next, so slope > 0 on this segment and the root lies inside it.
      t += (b - g) / slope;
      found = true;
    } else {
      g = g_next;
      t = breakpoints[k].t;
      slope += breakpoints[k].slope_change;
    }
  }
  // Not found: every coordinate with a_j != 0 sits at the bound a points to, so a . u is the
  // sup over the box. If b equals it up to rounding (the filter's relaxed bound), that face is
  // the answer; above it, nothing is feasible.
  if (!found && internal::FirstUnreachableRow(problem, feasibility_tolerance) == 0) return false;
  for (int j = 0; j < size; ++j) u[j] = std::min(std::max(u_nom[j] + t * a[j], lo[j]), hi[j]);
  return true;
}

}  // namespace

QpStatus AnalyticQpSolver::SolveOneRow(const QpProblem& problem, Eigen::VectorXd* u) {
  const int n = problem.num_vars();
  bool feasible = false;
  if (n == 3) {  // the paper's filter: fixed size, no workspace
    Breakpoint breakpoints[6];
    feasible =
        ProjectOntoRowInBox<3>(problem, n, options_.feasibility_tolerance, breakpoints, u->data());
  } else {
    if (breakpoints_.size() < static_cast<size_t>(2 * n)) breakpoints_.resize(2 * n);
    feasible = ProjectOntoRowInBox<Eigen::Dynamic>(problem, n, options_.feasibility_tolerance,
                                                   breakpoints_.data(), u->data());
  }
  return feasible ? QpStatus::kSolved : QpStatus::kInfeasible;
}

}  // namespace cbfnav::solvers
