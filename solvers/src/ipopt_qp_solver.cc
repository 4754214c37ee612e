#include "cbfnav/solvers/ipopt_qp_solver.h"

#include <algorithm>
#include <stdexcept>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>

#include "cbfnav/frames/format.h"
#include "ipopt_qp_tnlp.h"
#include "option_reader.h"

namespace cbfnav::solvers {
namespace {

struct StatusMapping {
  QpStatus status;
  const char* meaning;  // the message for anything but a plain success
};

// Every ApplicationReturnStatus of Ipopt 3.11, explicitly.
StatusMapping MapStatus(Ipopt::ApplicationReturnStatus code) {
  switch (code) {
    case Ipopt::Solve_Succeeded:
      return {QpStatus::kSolved, ""};
    case Ipopt::Solved_To_Acceptable_Level:
      // Only the acceptable tolerances were met; Solve()'s re-check decides.
      return {QpStatus::kSolved, ""};
    case Ipopt::Infeasible_Problem_Detected:
      return {QpStatus::kInfeasible, "Ipopt converged to a point of local infeasibility"};
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return {QpStatus::kSolverError, "Ipopt: search direction became too small"};
    case Ipopt::Diverging_Iterates:
      return {QpStatus::kSolverError, "Ipopt: iterates diverged"};
    case Ipopt::User_Requested_Stop:  // DoSolve tells a stop for max_time_s apart
      return {QpStatus::kSolverError, "Ipopt: stop requested by the TNLP"};
    case Ipopt::Feasible_Point_Found:
      return {QpStatus::kSolverError, "Ipopt: stopped at a feasible point only"};
    case Ipopt::Maximum_Iterations_Exceeded:
      return {QpStatus::kIterationLimit, "Ipopt: max_iterations reached"};
    case Ipopt::Maximum_CpuTime_Exceeded:  // max_cpu_time is left at 1e6 s: not expected
      return {QpStatus::kIterationLimit, "Ipopt: max_cpu_time reached"};
    case Ipopt::Restoration_Failed:
      return {QpStatus::kSolverError, "Ipopt: restoration phase failed"};
    case Ipopt::Error_In_Step_Computation:
      return {QpStatus::kSolverError, "Ipopt: error in step computation"};
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return {QpStatus::kSolverError, "Ipopt: not enough degrees of freedom"};
    case Ipopt::Invalid_Problem_Definition:
      return {QpStatus::kSolverError, "Ipopt: invalid problem definition"};
    case Ipopt::Invalid_Option:
      return {QpStatus::kSolverError, "Ipopt: invalid option"};
    case Ipopt::Invalid_Number_Detected:
      return {QpStatus::kSolverError, "Ipopt: invalid number detected"};
    case Ipopt::Unrecoverable_Exception:
      return {QpStatus::kSolverError, "Ipopt: unrecoverable exception"};
    case Ipopt::NonIpopt_Exception_Thrown:
      return {QpStatus::kSolverError, "Ipopt: non-Ipopt exception thrown"};
    case Ipopt::Insufficient_Memory:
      return {QpStatus::kSolverError, "Ipopt: insufficient memory"};
    case Ipopt::Internal_Error:
      return {QpStatus::kSolverError, "Ipopt: internal error"};
  }
  return {QpStatus::kSolverError, "Ipopt: unknown return status"};
}

}  // namespace

bool IpoptQpSolver::Options::IsValid(std::string* why) const {
  const internal::RangeCheck check(kId, why);
  return check.Positive("tolerance", tolerance) &&
         check.AtLeast("max_iterations", max_iterations, 1) &&
         check.Positive("max_time_s", max_time_s, " s") && check.Positive("mu_init", mu_init) &&
         check.OneOf("mu_strategy", mu_strategy, {"monotone", "adaptive"}) &&
         check.InRange("optimality_tolerance", optimality_tolerance, 1e-12, 1.0);
}

IpoptQpSolver::Options IpoptQpSolver::Options::FromMap(const SolverOptionMap& options) {
  return internal::ParseOptions<Options>(kId, options, [](auto& reader, Options& parsed) {
    reader.Read("tolerance", &parsed.tolerance);
    reader.Read("max_iterations", &parsed.max_iterations);
    reader.Read("max_time_s", &parsed.max_time_s);
    reader.Read("mu_strategy", &parsed.mu_strategy);
    reader.Read("mu_init", &parsed.mu_init);
    reader.Read("warm_start", &parsed.warm_start);
    reader.Read("optimality_tolerance", &parsed.optimality_tolerance);
  });
}

struct IpoptQpSolver::Impl {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Ipopt::SmartPtr<internal::IpoptQpTnlp> tnlp;
};

IpoptQpSolver::IpoptQpSolver() : IpoptQpSolver(Options{}) {}

IpoptQpSolver::IpoptQpSolver(const Options& options)
    : options_(options), impl_(std::make_unique<Impl>()) {
  internal::RequireValid(options_);
  // No console journal at all: the library never prints.
  impl_->app = new Ipopt::IpoptApplication(/*create_console_out=*/false);
  impl_->tnlp = new internal::IpoptQpTnlp();
  Ipopt::OptionsList& list = *impl_->app->Options();
  bool ok = list.SetIntegerValue("print_level", 0) && list.SetStringValue("sb", "yes") &&
            list.SetStringValue("hessian_constant", "yes") &&
            list.SetStringValue("jac_c_constant", "yes") &&
            list.SetStringValue("jac_d_constant", "yes") &&
            list.SetNumericValue("tol", options_.tolerance) &&
            // The barrier must be able to fall below the tolerance: near-degenerate bounds
            // (u_nom a hair inside the box) bias an interior point by about mu / distance.
            list.SetNumericValue("mu_min", std::min(1e-11, 0.1 * options_.tolerance)) &&
            list.SetIntegerValue("max_iter", options_.max_iterations) &&
            // Wall time is limited per iteration by the TNLP (max_time_s); Ipopt's own CPU-time
            // limit would count every thread of the process, so it stays at its 1e6 s default.
            list.SetNumericValue("max_cpu_time", 1e6) &&
            list.SetStringValue("mu_strategy", options_.mu_strategy) &&
            list.SetNumericValue("mu_init", options_.mu_init) &&
            // Tuned for a tiny, well-scaled, convex QP where MUMPS' per-call overhead dominates:
            // no gradient scaling, no iterative refinement or residual checks (the KKT system
            // is tiny and well conditioned), no second-order corrections (the rows are
            // linear), no least-squares estimate of the row multipliers at the start.
            list.SetStringValue("nlp_scaling_method", "none") &&
            list.SetStringValue("fast_step_computation", "yes") &&
            list.SetIntegerValue("min_refinement_steps", 0) && list.SetIntegerValue("max_soc", 0) &&
            list.SetNumericValue("constr_mult_init_max", 0.0) &&
            // Ipopt relaxes every bound by this factor; the default 1e-8 shifts the answer by
            // up to 1e-6 when a row has small coefficients. A little relaxation stays, so the
            // filter's relaxed problems (a feasible set without interior) keep an interior.
            list.SetNumericValue("bound_relax_factor", 1e-10);
  // An empty file name: read no ipopt.opt from the working directory.
  ok = ok && impl_->app->Initialize(std::string()) == Ipopt::Solve_Succeeded;
  if (!ok) throw std::invalid_argument("ipopt rejected its options during initialization");
}

IpoptQpSolver::~IpoptQpSolver() = default;

void IpoptQpSolver::DoSolve(const QpProblem& problem, QpResult* result) {
  Impl& impl = *impl_;
  impl.tnlp->BeginSolve(&problem, options_.max_time_s);
  const bool warm =
      options_.warm_start && impl.tnlp->HasWarmStart(problem.num_vars(), problem.num_rows());
  impl.app->Options()->SetStringValue("warm_start_init_point", warm ? "yes" : "no");

  const Ipopt::ApplicationReturnStatus code = impl.app->OptimizeTNLP(impl.tnlp);
  impl.tnlp->EndSolve();
  result->backend_code = static_cast<int>(code);
  if (Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = impl.app->Statistics();
      Ipopt::IsValid(stats)) {
    result->iterations = stats->IterationCount();
  }
  if (impl.tnlp->finalized()) result->u = impl.tnlp->x();

  if (code == Ipopt::User_Requested_Stop && impl.tnlp->stopped_for_time()) {
    result->status = QpStatus::kIterationLimit;
    result->message = "Ipopt: stopped at max_time_s = " + FormatNumber(options_.max_time_s) +
                      " s of wall time";
    return;
  }
  const StatusMapping mapping = MapStatus(code);
  result->status = mapping.status;
  if (mapping.status == QpStatus::kSolved && !impl.tnlp->finalized()) {
    result->status = QpStatus::kSolverError;
    result->message = "Ipopt reported success but returned no point";
    return;
  }
  result->message = mapping.meaning;
}

}  // namespace cbfnav::solvers
