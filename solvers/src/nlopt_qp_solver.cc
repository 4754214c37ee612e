#include "cbfnav/solvers/nlopt_qp_solver.h"

#include <algorithm>
#include <new>
#include <optional>
#include <stdexcept>
#include <vector>

#include <nlopt.hpp>

#include "cbfnav/frames/format.h"
#include "option_reader.h"
#include "qp_feasibility.h"

namespace cbfnav::solvers {
namespace {

bool IsAuglag(const std::string& algorithm) {
  return algorithm.find("AUGLAG") != std::string::npos;
}

// NLopt's CCSA family (MMA, CCSAQ) can stop at a feasible but non-optimal point when it starts
// outside the feasible set, so it is given a feasible start (see FeasibleStart).
bool NeedsFeasibleStart(const std::string& algorithm) {
  return algorithm.find("MMA") != std::string::npos || algorithm.find("CCSA") != std::string::npos;
}

// For one row: if a.x < b, moves x along the segment towards the box corner that maximizes a.u
// (feasible, since no row is unreachable) until a.x = b. The box is convex, so x stays in it.
void MoveOntoRow(const QpProblem& problem, std::vector<double>* x) {
  const int n = problem.num_vars();
  double at_x = 0.0;
  for (int j = 0; j < n; ++j) at_x += problem.A(0, j) * (*x)[j];
  const double at_corner = RowSupremumOverBox(problem.A.row(0), problem.lo, problem.hi);
  if (at_x >= problem.b[0] || at_corner <= at_x) return;
  const double s = std::min(1.0, (problem.b[0] - at_x) / (at_corner - at_x));
  for (int j = 0; j < n; ++j) {
    const double a = problem.A(0, j);
    const double corner = a > 0.0 ? problem.hi[j] : (a < 0.0 ? problem.lo[j] : (*x)[j]);
    (*x)[j] += s * (corner - (*x)[j]);
  }
}

// Whether NLopt knows `name` and accepts an inequality constraint with it; *why says otherwise.
bool AcceptsInequalities(const std::string& key, const std::string& name, std::string* why) {
  if (nlopt_algorithm_from_string(name.c_str()) < 0) {
    *why = "nlopt option " + key + " = '" + name +
           "': expected an NLopt algorithm name such as LD_SLSQP, LD_MMA, LD_CCSAQ, LN_COBYLA "
           "or AUGLAG";
    return false;
  }
  try {
    nlopt::opt probe(name.c_str(), 1);
    probe.add_inequality_constraint([](unsigned, const double*, double*, void*) { return 0.0; },
                                    nullptr, 0.0);
  } catch (const std::exception&) {
    *why = "nlopt option " + key + " = '" + name +
           "': this algorithm does not handle inequality constraints; expected one that does, "
           "such as LD_SLSQP, LD_MMA, LD_CCSAQ, LN_COBYLA or AUGLAG";
    return false;
  }
  return true;
}

}  // namespace

bool NloptQpSolver::Options::IsValid(std::string* why) const {
  if (!AcceptsInequalities("algorithm", algorithm, why)) return false;
  if (IsAuglag(algorithm)) {
    if (nlopt_algorithm_from_string(local_algorithm.c_str()) < 0) {
      *why = "nlopt option local_algorithm = '" + local_algorithm +
             "': expected an NLopt algorithm name such as LD_TNEWTON, LD_LBFGS or LD_SLSQP";
      return false;
    }
  }
  const internal::RangeCheck check(kId, why);
  return check.Positive("tolerance", tolerance) &&
         check.InRange("relative_objective_tolerance", relative_objective_tolerance, 0.0, 1.0) &&
         check.InRange("constraint_tolerance", constraint_tolerance, 0.0, kFeasibilityTolerance) &&
         check.AtLeast("max_iterations", max_iterations, 1) &&
         check.Positive("max_time_s", max_time_s, " s") &&
         check.InRange("optimality_tolerance", optimality_tolerance, 1e-12, 1.0);
}

NloptQpSolver::Options NloptQpSolver::Options::FromMap(const SolverOptionMap& options) {
  return internal::ParseOptions<Options>(kId, options, [](auto& reader, Options& parsed) {
    reader.Read("algorithm", &parsed.algorithm);
    reader.Read("local_algorithm", &parsed.local_algorithm);
    reader.Read("tolerance", &parsed.tolerance);
    reader.Read("relative_objective_tolerance", &parsed.relative_objective_tolerance);
    reader.Read("constraint_tolerance", &parsed.constraint_tolerance);
    reader.Read("max_iterations", &parsed.max_iterations);
    reader.Read("max_time_s", &parsed.max_time_s);
    reader.Read("warm_start", &parsed.warm_start);
    reader.Read("optimality_tolerance", &parsed.optimality_tolerance);
  });
}

struct NloptQpSolver::Impl {
  std::optional<nlopt::opt> opt;  // built for (n, m); rebuilt when they change
  int num_vars = -1;
  int num_rows = -1;
  const QpProblem* problem = nullptr;  // the problem being solved, read by the callbacks
  std::vector<double> x, lo, hi;
  bool has_last_solution = false;

  // ||u - u_nom||^2 and its gradient 2 (u - u_nom).
  static double Objective(unsigned n, const double* x, double* grad, void* data) {
    const QpProblem& p = *static_cast<const Impl*>(data)->problem;
    double f = 0.0;
    for (unsigned j = 0; j < n; ++j) {
      const double d = x[j] - p.u_nom[j];
      f += d * d;
      if (grad != nullptr) grad[j] = 2.0 * d;
    }
    return f;
  }

  // NLopt's c(u) <= 0 form of A u >= b: c = b - A u, with Jacobian -A (row-major).
  static void Rows(unsigned m, double* c, unsigned n, const double* x, double* grad, void* data) {
    const QpProblem& p = *static_cast<const Impl*>(data)->problem;
    for (unsigned i = 0; i < m; ++i) {
      double lhs = 0.0;
      for (unsigned j = 0; j < n; ++j) {
        lhs += p.A(i, j) * x[j];
        if (grad != nullptr) grad[i * n + j] = -p.A(i, j);
      }
      c[i] = p.b[i] - lhs;
    }
  }

  // Built in place: nlopt::opt's callback data points back at the opt object, so it must not be
  // copied or moved after the callbacks are set.
  void Build(const Options& options, int n, int m) {
    opt.reset();
    num_vars = -1;
    has_last_solution = false;
    nlopt::opt& built = opt.emplace(options.algorithm.c_str(), static_cast<unsigned>(n));
    built.set_min_objective(&Impl::Objective, this);
    if (m > 0) {
      built.add_inequality_mconstraint(&Impl::Rows, this,
                                       std::vector<double>(m, options.constraint_tolerance));
    }
    built.set_xtol_abs(options.tolerance);
    built.set_ftol_rel(options.relative_objective_tolerance);
    built.set_maxeval(options.max_iterations);
    built.set_maxtime(options.max_time_s);
    if (IsAuglag(options.algorithm)) {
      nlopt::opt local(options.local_algorithm.c_str(), static_cast<unsigned>(n));
      local.set_xtol_abs(options.tolerance);
      local.set_ftol_rel(options.relative_objective_tolerance);
      built.set_local_optimizer(local);
    }
    x.resize(n);
    lo.resize(n);
    hi.resize(n);
    num_vars = n;
    num_rows = m;
  }
};

NloptQpSolver::NloptQpSolver() : NloptQpSolver(Options{}) {}

NloptQpSolver::NloptQpSolver(const Options& options)
    : options_(options), impl_(std::make_unique<Impl>()) {
  internal::RequireValid(options_);
}

NloptQpSolver::~NloptQpSolver() = default;

void NloptQpSolver::DoSolve(const QpProblem& problem, QpResult* result) {
  const int n = problem.num_vars();
  const int m = problem.num_rows();
  if (const int row = internal::FirstUnreachableRow(problem, kFeasibilityTolerance); row >= 0) {
    result->status = QpStatus::kInfeasible;
    result->message = "row " + std::to_string(row) + " cannot be met anywhere in the box: sup " +
                      FormatNumber(RowSupremumOverBox(problem.A.row(row), problem.lo, problem.hi)) +
                      " < b = " + FormatNumber(problem.b[row]);
    return;
  }

  Impl& impl = *impl_;
  if (!impl.opt || impl.num_vars != n || impl.num_rows != m) impl.Build(options_, n, m);
  impl.problem = &problem;
  for (int j = 0; j < n; ++j) {
    impl.lo[j] = problem.lo[j];
    impl.hi[j] = problem.hi[j];
  }
  for (int j = 0; j < n; ++j) {
    const double start =
        options_.warm_start && impl.has_last_solution ? impl.x[j] : problem.u_nom[j];
    impl.x[j] = std::clamp(start, impl.lo[j], impl.hi[j]);
  }
  if (NeedsFeasibleStart(options_.algorithm) && m > 0) {
    if (m > 1) {
      result->status = QpStatus::kUnsupported;
      result->message = options_.algorithm +
                        " needs a feasible start, which cbfnav builds only "
                        "for m <= 1; use LD_SLSQP or AUGLAG for m = " +
                        std::to_string(m);
      return;
    }
    MoveOntoRow(problem, &impl.x);
  }
  nlopt::opt& opt = *impl.opt;
  opt.set_lower_bounds(impl.lo);
  opt.set_upper_bounds(impl.hi);

  nlopt::result code = nlopt::FAILURE;
  std::string detail;
  double objective = 0.0;
  try {
    code = opt.optimize(impl.x, objective);
  } catch (const nlopt::roundoff_limited&) {
    code = nlopt::ROUNDOFF_LIMITED;
  } catch (const nlopt::forced_stop&) {
    code = nlopt::FORCED_STOP;
  } catch (const std::bad_alloc&) {
    code = nlopt::OUT_OF_MEMORY;
  } catch (const std::invalid_argument& e) {
    code = nlopt::INVALID_ARGS;
    detail = e.what();
  } catch (const std::runtime_error& e) {
    code = nlopt::FAILURE;
    detail = e.what();
  }
  impl.problem = nullptr;
  impl.has_last_solution = code == nlopt::SUCCESS || code == nlopt::FTOL_REACHED ||
                           code == nlopt::XTOL_REACHED;
  result->backend_code = static_cast<int>(code);
  result->iterations = opt.get_numevals();
  for (int j = 0; j < n; ++j) result->u[j] = impl.x[j];

  switch (code) {
    case nlopt::SUCCESS:
    case nlopt::FTOL_REACHED:
    case nlopt::XTOL_REACHED:
      result->status = QpStatus::kSolved;  // Solve() re-checks the constraints
      return;
    case nlopt::MAXEVAL_REACHED:
      result->status = QpStatus::kIterationLimit;
      result->message = "stopped at max_iterations = " + std::to_string(options_.max_iterations);
      return;
    case nlopt::MAXTIME_REACHED:
      result->status = QpStatus::kIterationLimit;
      result->message =
          "stopped at max_time_s = " + FormatNumber(options_.max_time_s) + " s of wall time";
      return;
    case nlopt::STOPVAL_REACHED:
      result->status = QpStatus::kSolverError;
      result->message = "reported stopval reached, but no stopval is set";
      return;
    case nlopt::ROUNDOFF_LIMITED:
      result->status = QpStatus::kSolverError;
      result->message = "roundoff errors limited progress (" + options_.algorithm + ")";
      return;
    case nlopt::FORCED_STOP:
      result->status = QpStatus::kSolverError;
      result->message = "forced stop";
      return;
    case nlopt::OUT_OF_MEMORY:
      result->status = QpStatus::kSolverError;
      result->message = "out of memory";
      return;
    case nlopt::INVALID_ARGS:
      result->status = QpStatus::kSolverError;
      result->message = "invalid arguments: " + detail;
      return;
    case nlopt::FAILURE:
      result->status = QpStatus::kSolverError;
      result->message = "failed: " + detail;
      return;
    case nlopt::NUM_FAILURES:  // sentinels of the enum, never returned
    case nlopt::NUM_RESULTS:
      break;
  }
  result->status = QpStatus::kSolverError;
  result->message = "returned unknown code " + std::to_string(static_cast<int>(code));
}

}  // namespace cbfnav::solvers
