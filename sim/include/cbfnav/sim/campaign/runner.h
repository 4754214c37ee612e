#pragma once

#include <functional>
#include <vector>

#include "cbfnav/sim/campaign/campaign_spec.h"
#include "cbfnav/sim/campaign/run_outcome.h"

namespace cbfnav::sim {

/// Whether runs of this scenario may fly on concurrent threads: its filter's backend and fallback
/// backend are thread-safe (solvers::IsQpSolverThreadSafe; Debian's Ipopt is not). Throws
/// std::invalid_argument for an unknown backend.
bool IsThreadSafe(const MissionScenario& scenario);

/// Samples and flies one run; an exception becomes outcome and cause "error", with its text in
/// RunOutcome::error. When `result` is given it
/// receives the whole MissionResult (trajectory rows included), e.g. to re-fly a worst run.
RunOutcome FlyRun(const MissionScenario& base, const CampaignSpec& spec, int run_index,
                  MissionResult* result = nullptr);

/// The `count` worst runs' indices, worst first: failures before successes, then the largest
/// landing error, then the lower index (the order of the worst-runs figure).
std::vector<int> WorstRuns(const std::vector<RunOutcome>& runs, int count);

/// The run indices of shard `shard` of `shards`: index % shards == shard.
std::vector<int> ShardIndices(int runs, int shard, int shards);

/// Flies `indices` on `jobs` threads (each run builds its own MissionSimulation), or on one when
/// the scenario is not IsThreadSafe (the cbfnav app flies those in worker processes). `progress`
/// (done, total), called after each run under a lock, may be empty. Returns runs by index.
/// `results`, when given, receives each run's whole MissionResult in the same order (meant for
/// a few runs, e.g. re-flying the worst: a result holds the trajectory).
std::vector<RunOutcome> RunCampaign(const MissionScenario& base, const CampaignSpec& spec,
                                    const std::vector<int>& indices, int jobs,
                                    const std::function<void(int, int)>& progress = {},
                                    std::vector<MissionResult>* results = nullptr);

}  // namespace cbfnav::sim
