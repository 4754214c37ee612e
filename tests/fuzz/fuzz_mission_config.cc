// Fuzz target: a mission file (the text LoadMissionScenario reads), with configs/ as its folder so
// that the seeds' plant, camera and layout files resolve.

#include <cstddef>
#include <cstdint>
#include <string>

#include <yaml-cpp/exceptions.h>

#include "cbfnav/sim/mission/mission_config.h"
#include "fuzz_contract.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  cbfnav::fuzz::AcceptsOrRejectsCleanly([&] {
    try {
      cbfnav::sim::ParseMissionScenario(text, "fuzz.yaml", CBFNAV_CONFIGS_DIR);
    } catch (const YAML::Exception& e) {
      // A std::runtime_error, but the loader promises std::invalid_argument naming the key.
      cbfnav::fuzz::Violation("a yaml-cpp exception escaped", e.what());
    }
  });
  return 0;
}
