// Fuzz target: a campaign file given to LoadCampaignConfig. It takes a path, so each input is
// written to a per-process folder beside links to everything in configs/, where its `mission:`
// and the mission's own files resolve as they would in configs/.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <yaml-cpp/exceptions.h>

#include "cbfnav/sim/campaign/campaign.h"
#include "fuzz_contract.h"

namespace {

namespace fs = std::filesystem;

// Removes the folder (the links, not what they point to) when the process ends.
struct Workspace {
  fs::path dir;
  fs::path input;
  Workspace() {
    dir = fs::temp_directory_path() / ("cbfnav_fuzz_campaign_" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    for (const auto& entry : fs::directory_iterator(CBFNAV_CONFIGS_DIR)) {
      fs::create_symlink(entry.path(), dir / entry.path().filename());
    }
    input = dir / "fuzz_campaign.yaml";
  }
  ~Workspace() {
    std::error_code ignored;
    fs::remove_all(dir, ignored);
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Workspace workspace;
  std::ofstream(workspace.input, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  cbfnav::fuzz::AcceptsOrRejectsCleanly([&] {
    try {
      cbfnav::sim::LoadCampaignConfig(workspace.input.string());
    } catch (const YAML::Exception& e) {
      cbfnav::fuzz::Violation("a yaml-cpp exception escaped", e.what());
    }
  });
  return 0;
}
