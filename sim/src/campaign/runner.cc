#include "cbfnav/sim/campaign/runner.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <string>
#include <thread>

#include "cbfnav/sim/campaign/judge.h"
#include "cbfnav/sim/campaign/sampling.h"
#include "cbfnav/sim/mission/mission_reach.h"
#include "cbfnav/solvers/qp_solver_registry.h"

namespace cbfnav::sim {
namespace {

RunOutcome Errored(int run_index, const SampledInputs& inputs, std::string what) {
  RunOutcome r;
  r.index = run_index;
  r.inputs = inputs;
  r.outcome = "error";
  r.cause = "error";
  r.error = what.empty() ? "(no message)" : std::move(what);
  return r;
}

}  // namespace

bool IsThreadSafe(const MissionScenario& scenario) {
  const core::SafetyFilterOptions& o = scenario.filter_options;
  return solvers::IsQpSolverThreadSafe(o.backend) &&
         (o.fallback_backend.empty() || solvers::IsQpSolverThreadSafe(o.fallback_backend));
}

RunOutcome FlyRun(const MissionScenario& base, const CampaignSpec& spec, int run_index,
                  MissionResult* result_out) {
  SampledInputs inputs;
  try {
    const MissionScenario scenario = SampleScenario(base, spec, run_index, &inputs);
    MissionSimulation simulation(scenario);
    MissionResult result = simulation.Run();
    // The judge accepts a return to the base only for a target out of reach.
    result.target_reachable = TargetWithinReach(scenario);
    RunOutcome outcome =
        JudgeRun(run_index, inputs, result, spec, AltitudeCapOverBase(scenario));
    if (result_out) *result_out = std::move(result);
    return outcome;
  } catch (const std::exception& e) {
    return Errored(run_index, inputs, e.what());
  } catch (...) {
    return Errored(run_index, inputs, "an exception not derived from std::exception");
  }
}

std::vector<int> WorstRuns(const std::vector<RunOutcome>& runs, int count) {
  std::vector<const RunOutcome*> order;
  for (const RunOutcome& r : runs) order.push_back(&r);
  const auto worse = [](const RunOutcome* a, const RunOutcome* b) {
    if (a->success != b->success) return !a->success;
    if (a->landing_error_m != b->landing_error_m) return a->landing_error_m > b->landing_error_m;
    return a->index < b->index;
  };
  std::sort(order.begin(), order.end(), worse);
  std::vector<int> worst;
  for (std::size_t k = 0; k < order.size() && static_cast<int>(k) < count; ++k) {
    worst.push_back(order[k]->index);
  }
  return worst;
}

std::vector<int> ShardIndices(int runs, int shard, int shards) {
  std::vector<int> indices;
  for (int i = shard; i < runs; i += shards) indices.push_back(i);
  return indices;
}

std::vector<RunOutcome> RunCampaign(const MissionScenario& base, const CampaignSpec& spec,
                                    const std::vector<int>& indices, int jobs,
                                    const std::function<void(int, int)>& progress,
                                    std::vector<MissionResult>* results) {
  std::vector<RunOutcome> runs(indices.size());
  if (results) results->assign(indices.size(), MissionResult{});
  std::atomic<std::size_t> next{0};
  std::mutex progress_mutex;
  int done = 0;
  const auto worker = [&] {
    for (std::size_t k = next++; k < indices.size(); k = next++) {
      runs[k] = FlyRun(base, spec, indices[k], results ? &(*results)[k] : nullptr);
      std::lock_guard lock(progress_mutex);
      ++done;
      if (progress) progress(done, static_cast<int>(indices.size()));
    }
  };
  std::vector<std::jthread> threads;
  const int threads_wanted = IsThreadSafe(base) ? std::max(1, jobs) : 1;
  for (int j = 0; j < threads_wanted; ++j) threads.emplace_back(worker);
  threads.clear();  // joins
  // By index, the results permuted alike.
  std::vector<std::size_t> order(indices.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return indices[a] < indices[b]; });
  std::vector<RunOutcome> sorted;
  std::vector<MissionResult> sorted_results;
  for (const std::size_t k : order) {
    sorted.push_back(std::move(runs[k]));
    if (results) sorted_results.push_back(std::move((*results)[k]));
  }
  if (results) *results = std::move(sorted_results);
  return sorted;
}

}  // namespace cbfnav::sim
