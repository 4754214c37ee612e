#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "cbfnav/sim/campaign/run_outcome.h"

namespace cbfnav::sim {

/// What a campaign folder's runs are (its shard.json, docs/montecarlo.md): which campaign, with
/// which overrides, and which shard of it.
struct ShardIdentity {
  std::string campaign_file;    ///< as it was given (for messages; not compared)
  std::string campaign_sha256;  ///< of the campaign file's content
  std::string mission_sha256;   ///< of the content of the mission file it names
  std::uint64_t seed = 0;
  int runs = 0;
  std::string sensing, filter, backend, fallback_backend;
  bool robust_lock = false;  ///< mission.robust_margin.enabled
  std::string ascending_barrier, descending_barrier;  ///< the mission's, by registered name
  int shard = 0, shards = 1;  ///< shard i of n: the runs whose index % n == i
};

/// A shard read back: the folder it came from, its identity and its runs.
struct ShardFolder {
  std::string folder;
  ShardIdentity identity;
  std::vector<RunOutcome> runs;
};

/// Empty when `shards` are exactly the shards 0..n-1 of one campaign: the same n, campaign and
/// mission file contents, seed, run count, sensing, filter, backends and barriers, each shard once, each
/// holding exactly its runs (ShardIndices), none missing or doubled. Otherwise a message that
/// names what is missing, doubled or mixed, and in which folder.
std::string CheckShards(const std::vector<ShardFolder>& shards);

}  // namespace cbfnav::sim
