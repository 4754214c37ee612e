#include "backend_configs.h"

namespace cbfnav::solvers::testing {

namespace {

// max_time_s is wall time: on a loaded 2-core CI machine a solve can take far longer than it
// needs, and these tests check answers, not speed (rechecks_test.cc checks the limit itself).
constexpr const char* kGenerousTimeLimit_s = "30";

}  // namespace

std::vector<BackendConfig> DefaultBackends() {
  std::vector<BackendConfig> configs;
  for (const std::string& id : KnownQpSolverIds()) {
    BackendConfig config;
    config.label = id;
    config.id = id;
    if (id != "analytic") config.options = {{"max_time_s", kGenerousTimeLimit_s}};
    config.certifies_joint_infeasibility = id != "nlopt";
    config.solves_without_interior = id != "nlopt";
    configs.push_back(config);
  }
  return configs;
}

std::vector<BackendConfig> NloptAlgorithmVariants() {
  std::vector<BackendConfig> configs;
  for (const char* algorithm : {"AUGLAG", "LD_AUGLAG"}) {
    BackendConfig config;
    config.label = std::string("nlopt_") + algorithm;
    config.id = "nlopt";
    // local_algorithm: LD_TNEWTON by default
    config.options = {{"algorithm", algorithm}, {"max_time_s", kGenerousTimeLimit_s}};
    config.certifies_joint_infeasibility = false;
    config.solves_without_interior = false;
    configs.push_back(config);
  }
  // The CCSA family converges slowly near the optimum (about 1e-5 here, so Solve()'s optimality
  // re-check is loosened to match) and is given a feasible start, which the backend builds only
  // for m <= 1.
  for (const char* algorithm : {"LD_MMA", "LD_CCSAQ"}) {
    BackendConfig config;
    config.label = std::string("nlopt_") + algorithm;
    config.id = "nlopt";
    config.options = {{"algorithm", algorithm},
                      {"max_iterations", "5000"},
                      {"max_time_s", kGenerousTimeLimit_s},
                      {"optimality_tolerance", "1e-4"}};
    config.tolerance = 1e-4;
    config.handles_multiple_rows = false;
    config.certifies_joint_infeasibility = false;
    configs.push_back(config);
  }
  return configs;
}

}  // namespace cbfnav::solvers::testing
