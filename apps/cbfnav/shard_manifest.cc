#include "shard_manifest.h"

#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <openssl/evp.h>

namespace cbfnav::app {
namespace {

constexpr const char* kFormat = "cbfnav campaign shard 1";

}  // namespace

std::string Sha256OfFile(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream content;
  if (!(file && content << file.rdbuf())) {
    throw std::invalid_argument(path + ": cannot read it to hash its content");
  }
  const std::string data = content.str();
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int size = 0;
  if (EVP_Digest(data.data(), data.size(), digest, &size, EVP_sha256(), nullptr) != 1) {
    throw std::invalid_argument(path + ": sha256 failed");
  }
  std::ostringstream hex;
  for (unsigned int k = 0; k < size; ++k) {
    hex << std::hex << std::setw(2) << std::setfill('0') << static_cast<int>(digest[k]);
  }
  return hex.str();
}

sim::ShardIdentity IdentityOf(const std::string& campaign_file, const sim::CampaignConfig& config,
                              int shard, int shards) {
  sim::ShardIdentity id;
  id.campaign_file = campaign_file;
  id.campaign_sha256 = Sha256OfFile(campaign_file);
  id.mission_sha256 = Sha256OfFile(config.mission_path);
  id.seed = config.spec.seed;
  id.runs = config.spec.runs;
  id.sensing = std::string(sim::ToString(config.base.sensing));
  id.filter = config.base.filter;
  id.robust_lock = config.base.autopilot.mission.robust_margin.enabled;
  id.backend = config.base.filter_options.backend;
  id.fallback_backend = config.base.filter_options.fallback_backend;
  id.ascending_barrier = config.base.autopilot.mission.ascending_barrier;
  id.descending_barrier = config.base.autopilot.mission.descending_barrier;
  id.shard = shard;
  id.shards = shards;
  return id;
}

std::string ShardManifestJson(const sim::ShardIdentity& id) {
  const nlohmann::json j = {{"format", kFormat},
                            {"campaign_file", id.campaign_file},
                            {"campaign_sha256", id.campaign_sha256},
                            {"mission_sha256", id.mission_sha256},
                            {"seed", id.seed},
                            {"runs", id.runs},
                            {"sensing", id.sensing},
                            {"filter", id.filter},
                            {"robust_lock", id.robust_lock},
                            {"backend", id.backend},
                            {"fallback_backend", id.fallback_backend},
                            {"ascending_barrier", id.ascending_barrier},
                            {"descending_barrier", id.descending_barrier},
                            {"shard", id.shard},
                            {"shards", id.shards}};
  return j.dump(2) + "\n";
}

sim::ShardIdentity ReadShardManifest(const std::string& folder) {
  const std::string path = folder + "/shard.json";
  std::ifstream file(path);
  if (!file) {
    throw std::invalid_argument(path + ": cannot open it (not a campaign folder, or one written "
                                "before shard manifests: fly it again)");
  }
  sim::ShardIdentity id;
  try {
    const nlohmann::json j = nlohmann::json::parse(file);
    if (j.at("format") != kFormat) {
      throw std::invalid_argument("format: expected '" + std::string(kFormat) + "'");
    }
    j.at("campaign_file").get_to(id.campaign_file);
    j.at("campaign_sha256").get_to(id.campaign_sha256);
    j.at("mission_sha256").get_to(id.mission_sha256);
    j.at("seed").get_to(id.seed);
    j.at("runs").get_to(id.runs);
    j.at("sensing").get_to(id.sensing);
    j.at("filter").get_to(id.filter);
    j.at("robust_lock").get_to(id.robust_lock);
    j.at("backend").get_to(id.backend);
    j.at("fallback_backend").get_to(id.fallback_backend);
    // Manifests written before barriers were named flew the paper's.
    id.ascending_barrier = j.value("ascending_barrier", std::string("visual_locking"));
    id.descending_barrier = j.value("descending_barrier", std::string("descending"));
    j.at("shard").get_to(id.shard);
    j.at("shards").get_to(id.shards);
  } catch (const std::exception& e) {
    throw std::invalid_argument(path + ": not a shard manifest: " + e.what());
  }
  if (id.shards < 1 || id.runs < 1) {
    throw std::invalid_argument(path + ": shards and runs must be at least 1");
  }
  return id;
}

}  // namespace cbfnav::app
