// Fuzz target: one cbfnav-qp input line, handled as the app handles it (parse, solve with the
// analytic backend, write the result line), so the output side is fuzzed too: a result line that
// cannot be serialized would end cbfnav-qp.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "cbfnav/solvers/qp_solver_registry.h"
#include "fuzz_contract.h"
#include "qp_json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::unique_ptr<cbfnav::solvers::QpSolver> solver =
      cbfnav::solvers::MakeQpSolver("analytic", {});
  const std::string line(reinterpret_cast<const char*>(data), size);
  cbfnav::fuzz::AcceptsOrRejectsCleanly([&] {
    cbfnav::solvers::QpProblem problem;
    cbfnav::solvers::QpResult result;
    nlohmann::ordered_json id;
    nlohmann::ordered_json output;
    if (const std::string why = cbfnav::qp_json::ParseProblemLine(line, &problem, &id);
        !why.empty()) {
      output = cbfnav::qp_json::InvalidInputLine(why, id);
    } else {
      solver->Solve(problem, &result);
      output = cbfnav::qp_json::ResultLine(result, id);
    }
    // ParseProblemLine and the result lines promise not to throw: any exception is a bug here.
    try {
      const std::string text = output.dump();
      if (text.empty()) cbfnav::fuzz::Violation("an empty result line", line.c_str());
    } catch (const std::exception& e) {
      cbfnav::fuzz::Violation("the result line cannot be written", e.what());
    }
  });
  return 0;
}
