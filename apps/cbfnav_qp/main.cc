// cbfnav-qp: reads QPs as JSON lines on stdin, solves each with the chosen backend and writes
// one JSON line per problem to stdout. Usage and format: docs/cbfnav_qp.md.

#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cbfnav/solvers/qp_solver_registry.h"
#include "qp_json.h"

namespace {

constexpr int kUsageError = 2;

bool IsBlank(const std::string& line) {
  return line.find_first_not_of(" \t\r\n") == std::string::npos;
}

// Splits "key=value" options; throws std::invalid_argument for anything else.
cbfnav::solvers::SolverOptionMap ParseOptions(const std::vector<std::string>& pairs) {
  cbfnav::solvers::SolverOptionMap options;
  for (const std::string& pair : pairs) {
    const size_t equals = pair.find('=');
    if (equals == std::string::npos || equals == 0) {
      throw std::invalid_argument("--option '" + pair + "': expected key=value");
    }
    options[pair.substr(0, equals)] = pair.substr(equals + 1);
  }
  return options;
}

}  // namespace

int main(int argc, char** argv) {
  std::string known;
  for (const std::string& id : cbfnav::solvers::KnownQpSolverIds()) {
    known += (known.empty() ? "" : ", ") + id;
  }
  CLI::App app{
      "Solves QPs  min ||u - u_nom||^2  s.t.  A u >= b, lo <= u <= hi  read as JSON lines "
      "on stdin; writes one JSON result line per problem."};
  std::string backend;
  std::vector<std::string> option_pairs;
  app.add_option("--backend", backend, "QP backend: " + known)->required();
  app.add_option("--option", option_pairs,
                 "backend option key=value (repeatable), e.g. algorithm=LD_MMA for nlopt");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help (code 0) or the error
    return code == 0 ? 0 : kUsageError;
  }

  std::unique_ptr<cbfnav::solvers::QpSolver> solver;
  try {
    solver = cbfnav::solvers::MakeQpSolver(backend, ParseOptions(option_pairs));
  } catch (const std::invalid_argument& e) {
    std::cerr << "cbfnav-qp: " << e.what() << "\n";
    return kUsageError;
  }

  cbfnav::solvers::QpProblem problem;
  cbfnav::solvers::QpResult result;
  nlohmann::ordered_json id;
  std::string line;
  for (long line_number = 1; std::getline(std::cin, line); ++line_number) {
    if (IsBlank(line)) continue;
    const std::string where = "line " + std::to_string(line_number) + ": ";
    nlohmann::ordered_json output;
    if (const std::string why = cbfnav::qp_json::ParseProblemLine(line, &problem, &id); !why.empty()) {
      output = cbfnav::qp_json::InvalidInputLine(where + why, id);
    } else {
      solver->Solve(problem, &result);
      if (result.status == cbfnav::solvers::QpStatus::kInvalidInput) {
        result.message = where + result.message;
      }
      output = cbfnav::qp_json::ResultLine(result, id);
    }
    std::cout << output.dump() << std::endl;  // flushed: callers may wait for each answer
  }
  return 0;
}
