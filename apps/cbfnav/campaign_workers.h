#pragma once

#include <functional>
#include <string>
#include <vector>

#include "cbfnav/sim/campaign/campaign.h"

namespace cbfnav::app {

/// The file descriptor a worker writes its runs.csv rows to (its stdout goes to stderr, so that
/// nothing a library prints can mix into the rows).
inline constexpr int kWorkerRowsFd = 3;

/// Worker k of J of a shard's runs: runs indices[k], indices[k + J], ... .
std::vector<int> WorkerIndices(const std::vector<int>& indices, int worker, int workers);

/// Flies `indices` in `workers` child processes: this executable re-run as
/// `<argv0> montecarlo <campaign_args> --worker k/J`, each worker flying WorkerIndices(k, J) on
/// one thread and streaming runs.csv through a pipe on kWorkerRowsFd. For backends that are not
/// thread-safe (sim::IsThreadSafe): each process has its own solver library state. `progress`
/// (done, total) after each row. Returns the runs by index, bit for bit what one process would
/// fly (runs.csv reads back exactly). Throws std::runtime_error when a worker cannot start,
/// fails, dies, or returns other runs than it was given.
std::vector<sim::RunOutcome> FlyInWorkers(const std::vector<std::string>& campaign_args,
                                          const std::vector<int>& indices, int workers,
                                          const std::function<void(int, int)>& progress);

/// The worker's side: flies `indices` one after another and writes the header and each run's
/// row to kWorkerRowsFd. Returns 0, or 3 when a write failed (the message on stderr).
int RunWorker(const sim::CampaignConfig& config, const std::vector<int>& indices);

}  // namespace cbfnav::app
