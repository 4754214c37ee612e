// The registry and each backend's options: unknown ids and keys, bad values and ranges are
// programmer or configuration errors, reported by std::invalid_argument with a precise message.

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "cbfnav/solvers/analytic_qp_solver.h"
#include "cbfnav/solvers/ipopt_qp_solver.h"
#include "cbfnav/solvers/nlopt_qp_solver.h"
#include "cbfnav/solvers/qp_solver_registry.h"

namespace cbfnav::solvers {
namespace {

// The message of the std::invalid_argument that MakeQpSolver throws, or "" if none.
std::string MakeError(std::string_view id, const SolverOptionMap& options) {
  try {
    MakeQpSolver(id, options);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(QpSolverRegistry, KnowsTheThreeBackendsInRegistrationOrder) {
  EXPECT_EQ(KnownQpSolverIds(), (std::vector<std::string>{"analytic", "ipopt", "nlopt"}));
  for (const std::string& id : KnownQpSolverIds()) EXPECT_EQ(MakeQpSolver(id)->id(), id);
}

// Debian's Ipopt 3.11.9 with the sequential MUMPS corrupts the heap when two solves run at once;
// the campaign runner reads this flag to fly such a backend in worker processes instead.
TEST(QpSolverRegistry, KnowsWhichBackendsAreThreadSafe) {
  EXPECT_TRUE(IsQpSolverThreadSafe("analytic"));
  EXPECT_FALSE(IsQpSolverThreadSafe("ipopt"));
  EXPECT_TRUE(IsQpSolverThreadSafe("nlopt"));
  EXPECT_THROW(IsQpSolverThreadSafe("bogus"), std::invalid_argument);
}

TEST(QpSolverRegistry, UnknownIdListsTheKnownOnes) {
  EXPECT_EQ(MakeError("bogus", {}), "unknown QP backend 'bogus'; known: analytic, ipopt, nlopt");
}

TEST(QpSolverRegistry, UnknownOptionKeyNamesItAndTheKnownKeys) {
  const std::string message = MakeError("nlopt", {{"max_time", "0.1"}});
  EXPECT_NE(message.find("nlopt has no option 'max_time'"), std::string::npos) << message;
  EXPECT_NE(message.find("max_time_s"), std::string::npos) << message;
}

struct BadOption {
  const char* id;
  const char* key;
  const char* value;
  const char* expected_message;
};

class BadOptionTest : public ::testing::TestWithParam<BadOption> {};

TEST_P(BadOptionTest, NamesTheKeyTheValueAndWhatIsExpected) {
  const BadOption& bad = GetParam();
  const std::string message = MakeError(bad.id, {{bad.key, bad.value}});
  EXPECT_NE(message.find(bad.expected_message), std::string::npos) << message;
}

INSTANTIATE_TEST_SUITE_P(
    EveryBackend, BadOptionTest,
    ::testing::Values(
        BadOption{"analytic", "max_steps", "many",
                  "analytic option max_steps = 'many': expected an integer"},
        BadOption{"analytic", "max_steps", "0",
                  "analytic option max_steps = 0: expected an integer in [1, 1000000]"},
        BadOption{"analytic", "feasibility_tolerance", "0.5",
                  "analytic option feasibility_tolerance = 0.5: expected a value in [0, 1e-07]"},
        BadOption{"ipopt", "tolerance", "-1", "ipopt option tolerance = -1: expected > 0"},
        BadOption{"ipopt", "max_time_s", "1s",
                  "ipopt option max_time_s = '1s': expected a finite number"},
        BadOption{"ipopt", "mu_strategy", "fast",
                  "ipopt option mu_strategy = 'fast': expected monotone or adaptive"},
        BadOption{"ipopt", "warm_start", "maybe",
                  "ipopt option warm_start = 'maybe': expected true or false"},
        BadOption{"nlopt", "algorithm", "LD_FASTEST",
                  "nlopt option algorithm = 'LD_FASTEST': expected an NLopt algorithm name"},
        BadOption{"nlopt", "algorithm", "LD_LBFGS",
                  "nlopt option algorithm = 'LD_LBFGS': this algorithm does not handle "
                  "inequality constraints"},
        BadOption{"nlopt", "max_iterations", "0",
                  "nlopt option max_iterations = 0: expected an integer >= 1"},
        BadOption{"nlopt", "max_time_s", "nan",
                  "nlopt option max_time_s = 'nan': expected a "
                  "finite number"},
        BadOption{"nlopt", "optimality_tolerance", "0",
                  "nlopt option optimality_tolerance = 0: expected a value in [1e-12, 1]"},
        BadOption{"ipopt", "optimality_tolerance", "2",
                  "ipopt option optimality_tolerance = 2: expected a value in [1e-12, 1]"}),
    [](const ::testing::TestParamInfo<BadOption>& info) {
      return std::string(info.param.id) + "_" + info.param.key + "_" + std::to_string(info.index);
    });

TEST(BackendOptions, FromMapParsesEveryKey) {
  const auto nlopt = NloptQpSolver::Options::FromMap({{"algorithm", "LD_MMA"},
                                                      {"local_algorithm", "LD_SLSQP"},
                                                      {"tolerance", "1e-8"},
                                                      {"relative_objective_tolerance", "0"},
                                                      {"constraint_tolerance", "1e-9"},
                                                      {"max_iterations", "50"},
                                                      {"max_time_s", "0.5"},
                                                      {"warm_start", "true"},
                                                      {"optimality_tolerance", "1e-4"}});
  EXPECT_EQ(nlopt.algorithm, "LD_MMA");
  EXPECT_EQ(nlopt.local_algorithm, "LD_SLSQP");
  EXPECT_EQ(nlopt.tolerance, 1e-8);
  EXPECT_EQ(nlopt.relative_objective_tolerance, 0.0);
  EXPECT_EQ(nlopt.constraint_tolerance, 1e-9);
  EXPECT_EQ(nlopt.max_iterations, 50);
  EXPECT_EQ(nlopt.max_time_s, 0.5);
  EXPECT_TRUE(nlopt.warm_start);
  EXPECT_EQ(nlopt.optimality_tolerance, 1e-4);

  const auto ipopt = IpoptQpSolver::Options::FromMap({{"tolerance", "1e-7"},
                                                      {"max_iterations", "30"},
                                                      {"max_time_s", "0.25"},
                                                      {"mu_strategy", "adaptive"},
                                                      {"mu_init", "0.1"},
                                                      {"warm_start", "no"},
                                                      {"optimality_tolerance", "1e-5"}});
  EXPECT_EQ(ipopt.tolerance, 1e-7);
  EXPECT_EQ(ipopt.max_iterations, 30);
  EXPECT_EQ(ipopt.max_time_s, 0.25);
  EXPECT_EQ(ipopt.mu_strategy, "adaptive");
  EXPECT_EQ(ipopt.mu_init, 0.1);
  EXPECT_FALSE(ipopt.warm_start);
  EXPECT_EQ(ipopt.optimality_tolerance, 1e-5);

  const auto analytic = AnalyticQpSolver::Options::FromMap(
      {{"feasibility_tolerance", "0"}, {"max_steps", "1000"}});
  EXPECT_EQ(analytic.feasibility_tolerance, 0.0);
  EXPECT_EQ(analytic.max_steps, 1000);
}

TEST(BackendOptions, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(AnalyticQpSolver::Options{}.IsValid(&why)) << why;
  EXPECT_TRUE(IpoptQpSolver::Options{}.IsValid(&why)) << why;
  EXPECT_TRUE(NloptQpSolver::Options{}.IsValid(&why)) << why;
}

TEST(BackendOptions, ConstructorsRejectInvalidOptions) {
  NloptQpSolver::Options nlopt;
  nlopt.tolerance = 0.0;
  EXPECT_THROW(NloptQpSolver{nlopt}, std::invalid_argument);
  IpoptQpSolver::Options ipopt;
  ipopt.max_iterations = -3;
  EXPECT_THROW(IpoptQpSolver{ipopt}, std::invalid_argument);
  AnalyticQpSolver::Options analytic;
  analytic.max_steps = -1;
  EXPECT_THROW(AnalyticQpSolver{analytic}, std::invalid_argument);
}

}  // namespace
}  // namespace cbfnav::solvers
