#include "cbfnav/solvers/qp_solver_registry.h"

#include <array>
#include <stdexcept>

#include "cbfnav/solvers/analytic_qp_solver.h"
#include "cbfnav/solvers/ipopt_qp_solver.h"
#include "cbfnav/solvers/nlopt_qp_solver.h"

namespace cbfnav::solvers {
namespace {

struct Backend {
  std::string_view id;
  /// Whether two objects of this backend may solve at the same time on two threads.
  bool thread_safe;
  std::unique_ptr<QpSolver> (*make)(const SolverOptionMap& options);
};

// Each backend parses and validates its own options (throwing std::invalid_argument).
template <typename Solver>
std::unique_ptr<QpSolver> Make(const SolverOptionMap& options) {
  return std::make_unique<Solver>(Solver::Options::FromMap(options));
}

// THE table of backends: adding one is its header and sources plus one line here.
// Ipopt is not thread-safe: Debian's 3.11.9 solves its linear systems with the sequential MUMPS,
// whose global state two concurrent solves corrupt (upstream guards it only from 3.14 on).
constexpr std::array kBackends = {
    Backend{AnalyticQpSolver::kId, true, &Make<AnalyticQpSolver>},
    Backend{IpoptQpSolver::kId, false, &Make<IpoptQpSolver>},
    Backend{NloptQpSolver::kId, true, &Make<NloptQpSolver>},
};

const Backend& Find(std::string_view id) {
  for (const Backend& backend : kBackends) {
    if (backend.id == id) return backend;
  }
  std::string known;
  for (const Backend& backend : kBackends) {
    known += (known.empty() ? "" : ", ") + std::string(backend.id);
  }
  throw std::invalid_argument("unknown QP backend '" + std::string(id) + "'; known: " + known);
}

}  // namespace

std::vector<std::string> KnownQpSolverIds() {
  std::vector<std::string> ids;
  for (const Backend& backend : kBackends) ids.emplace_back(backend.id);
  return ids;
}

bool IsQpSolverThreadSafe(std::string_view id) { return Find(id).thread_safe; }

std::unique_ptr<QpSolver> MakeQpSolver(std::string_view id, const SolverOptionMap& options) {
  return Find(id).make(options);
}

}  // namespace cbfnav::solvers
