#pragma once

#include <string>

#include "cbfnav/sim/campaign/campaign.h"

namespace cbfnav::app {

/// The sha256 of a file's content, in hex. Throws std::invalid_argument when it cannot be read.
std::string Sha256OfFile(const std::string& path);

/// The identity of shard `shard` of `shards` of the campaign file `campaign_file` as loaded
/// (with the command line's overrides) into `config`.
sim::ShardIdentity IdentityOf(const std::string& campaign_file, const sim::CampaignConfig& config,
                              int shard, int shards);

/// shard.json: the identity, as JSON text.
std::string ShardManifestJson(const sim::ShardIdentity& identity);

/// Reads folder/shard.json. Throws std::invalid_argument naming the file and what is wrong.
sim::ShardIdentity ReadShardManifest(const std::string& folder);

}  // namespace cbfnav::app
