#include "backend_configs.h"

namespace cbfnav::solvers::testing {

std::vector<BackendConfig> DefaultBackends() {
  std::vector<BackendConfig> configs;
  for (const std::string& id : KnownQpSolverIds()) {
    BackendConfig config;
    config.label = id;
    config.id = id;
    config.certifies_joint_infeasibility = id != "nlopt";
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
    config.options = {{"algorithm", algorithm}};  // local_algorithm: LD_TNEWTON by default
    config.certifies_joint_infeasibility = false;
    configs.push_back(config);
  }
  // The CCSA family converges slowly near the optimum (about 1e-5 here) and is given a
  // feasible start, which the backend builds only for m <= 1.
  for (const char* algorithm : {"LD_MMA", "LD_CCSAQ"}) {
    BackendConfig config;
    config.label = std::string("nlopt_") + algorithm;
    config.id = "nlopt";
    config.options = {{"algorithm", algorithm}, {"max_iterations", "5000"}};
    config.tolerance = 1e-4;
    config.handles_multiple_rows = false;
    config.certifies_joint_infeasibility = false;
    configs.push_back(config);
  }
  return configs;
}

}  // namespace cbfnav::solvers::testing
