#pragma once

#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "cbfnav/solvers/qp_solver.h"

namespace cbfnav::solvers {

/// Backend options as text, e.g. {"algorithm": "LD_SLSQP", "max_time_s": "0.01"}, so that a
/// config file or a command line can set them. Each backend parses its own Options from it and
/// rejects unknown keys and bad values with a message naming the key, the value and what it
/// expects.
using SolverOptionMap = std::map<std::string, std::string>;

/// The ids of all registered backends, in registration order.
std::vector<std::string> KnownQpSolverIds();

/// Whether objects of backend `id` may solve concurrently on different threads (each thread its
/// own object). A campaign flies a backend that is not in worker processes instead of threads.
/// Throws std::invalid_argument for an unknown id (the message lists the known ids).
bool IsQpSolverThreadSafe(std::string_view id);

/// Creates the backend registered as `id` with `options`.
/// Throws std::invalid_argument for an unknown id (the message lists the known ids) or for
/// invalid options (the message names the key).
std::unique_ptr<QpSolver> MakeQpSolver(std::string_view id, const SolverOptionMap& options = {});

}  // namespace cbfnav::solvers
