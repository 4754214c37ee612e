// The campaign on threads (issue 10): each thread-safe backend flies the same runs on two threads
// as on one, a backend that is not thread-safe never flies on two, and the safety filters of a
// thread-safe backend filter concurrently. Built under ThreadSanitizer too (scripts/tsan.sh), where
// a data race between the runs fails the test.
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "cbfnav/core/barriers/visual_locking_cbf.h"
#include "cbfnav/core/filters/cbf_qp_filter.h"
#include "cbfnav/sim/campaign/campaign.h"
#include "cbfnav/solvers/qp_solver_registry.h"

namespace cbfnav::sim {
namespace {

// A short campaign: 25 s runs (take-off, ascending, approaching and the start of the landing:
// every barrier the filter enforces), four of them, on the nominal envelope.
CampaignConfig Short(const std::string& backend) {
  CampaignConfig c = LoadCampaignConfig(std::string(CBFNAV_SOURCE_DIR) +
                                        "/configs/campaign_nominal.yaml");
  c.spec.runs = 4;
  c.spec.max_time_s = 25.0;
  c.base.filter_options.backend = backend;
  return c;
}

std::string Csv(const std::vector<RunOutcome>& runs) {
  std::ostringstream out;
  WriteRunsCsv(runs, out);
  return out.str();
}

class CampaignOnThreads : public ::testing::TestWithParam<std::string> {};

TEST_P(CampaignOnThreads, TwoJobsFlyTheRunsOfOne) {
  const CampaignConfig c = Short(GetParam());
  const std::vector<int> indices = ShardIndices(c.spec.runs, 0, 1);
  const std::vector<RunOutcome> one = RunCampaign(c.base, c.spec, indices, 1);
  const std::vector<RunOutcome> two = RunCampaign(c.base, c.spec, indices, 2);
  ASSERT_EQ(one.size(), 4u);
  EXPECT_EQ(Csv(two), Csv(one));
  for (const RunOutcome& r : one) EXPECT_NE(r.outcome, "error") << r.error;
}

// Ipopt's runs take 10 to 50 times longer: its worker processes are checked by the app's test
// (tests/apps/cbfnav_montecarlo_test.cc), here only that it never gets two threads.
// Every backend the registry calls thread-safe.
std::vector<std::string> ThreadSafeBackends() {
  std::vector<std::string> ids;
  for (const std::string& id : solvers::KnownQpSolverIds()) {
    if (solvers::IsQpSolverThreadSafe(id)) ids.push_back(id);
  }
  return ids;
}

INSTANTIATE_TEST_SUITE_P(ThreadSafeBackends, CampaignOnThreads,
                         ::testing::ValuesIn(ThreadSafeBackends()));

TEST(CampaignThreadSafety, TheRegistryDecidesAndTheFallbackCounts) {
  MissionScenario s;
  s.filter_options.backend = "analytic";
  s.filter_options.fallback_backend = "";
  EXPECT_TRUE(IsThreadSafe(s));
  s.filter_options.fallback_backend = "ipopt";
  EXPECT_FALSE(IsThreadSafe(s)) << "the fallback solves on the run's thread too";
  s.filter_options = {};
  s.filter_options.backend = "ipopt";
  EXPECT_FALSE(IsThreadSafe(s));
  s.filter_options.backend = "nope";
  EXPECT_THROW(IsThreadSafe(s), std::invalid_argument);
  for (const std::string& id : solvers::KnownQpSolverIds()) {
    s.filter_options = {};
    s.filter_options.backend = id;
    EXPECT_EQ(IsThreadSafe(s), solvers::IsQpSolverThreadSafe(id)) << id;
  }
}

TEST(CampaignThreadSafety, ABackendThatIsNotThreadSafeFliesOnOneThread) {
  // GIVEN ipopt and two jobs: every run is flown on the same thread (the progress callback runs
  // on the thread that flew the run).
  CampaignConfig c = Short("ipopt");
  c.spec.runs = 3;
  c.spec.max_time_s = 2.0;  // the start of the take-off: about a hundred Ipopt solves a run
  std::set<std::thread::id> threads;
  const auto progress = [&](int, int) { threads.insert(std::this_thread::get_id()); };
  const std::vector<RunOutcome> runs =
      RunCampaign(c.base, c.spec, ShardIndices(3, 0, 1), 2, progress);
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(threads.size(), 1u);
  for (const RunOutcome& r : runs) EXPECT_NE(r.outcome, "error") << r.error;
  EXPECT_EQ(Csv(runs), Csv(RunCampaign(c.base, c.spec, ShardIndices(3, 0, 1), 1)));
}

// Each thread filters with its own filter and backend: the answers of two threads at once are
// those of one (a shared mutable state inside a backend would show here, and under TSan).
class FiltersOnThreads : public ::testing::TestWithParam<std::string> {};

TEST_P(FiltersOnThreads, TwoThreadsFilterAsOne) {
  const core::VisualLockingCbf cone{core::VisualLockingCbfParams{}};
  const auto filter_many = [&](std::vector<Eigen::Vector3d>* out) {
    core::CbfQpFilter filter(solvers::MakeQpSolver(GetParam()));
    core::FilterRequest request;
    request.barrier = &cone;
    request.alpha = 5.0;
    request.u_lo = Eigen::Vector3d::Constant(-0.1);
    request.u_hi = Eigen::Vector3d::Constant(0.1);
    for (int k = 0; k < 400; ++k) {
      // The base below and behind, sweeping across the cone's edge; flying away from it.
      request.p = {-0.2 - 0.004 * k, 0.1 * std::sin(0.05 * k), 1.0};
      request.u_nom = {1.0, 0.2 * std::cos(0.03 * k), 0.0};
      out->push_back(filter.Filter(request).u);
    }
  };
  std::vector<Eigen::Vector3d> alone, first, second;
  filter_many(&alone);
  {
    std::jthread a(filter_many, &first), b(filter_many, &second);
  }
  EXPECT_EQ(first, alone);
  EXPECT_EQ(second, alone);
}

INSTANTIATE_TEST_SUITE_P(ThreadSafeBackends, FiltersOnThreads,
                         ::testing::ValuesIn(ThreadSafeBackends()));

}  // namespace
}  // namespace cbfnav::sim
