// The fuzz targets without libFuzzer: runs LLVMFuzzerTestOneInput once on every file under the
// given folders (the seed corpus and the regressions), so that each ctest run replays them with
// any compiler. A bad input aborts (fuzz_contract.h), which fails the test; the last "input:"
// line printed names it. As libFuzzer's -malloc_limit_mb would, the runner caps the memory an
// input may take (not under AddressSanitizer, which reserves terabytes of address space).

#include <sys/resource.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CBFNAV_FUZZ_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(CBFNAV_FUZZ_ASAN)
void LimitMemory() {}
#else
void LimitMemory() {
  constexpr rlim_t kLimitBytes = rlim_t{2} << 30;  // 2 GB, libFuzzer's default -rss_limit_mb
  const rlimit limit{kLimitBytes, kLimitBytes};
  setrlimit(RLIMIT_AS, &limit);
}
#endif

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s FOLDER...\n", argv[0]);
    return 2;
  }
  LimitMemory();
  int total = 0;
  for (int a = 1; a < argc; ++a) {
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(argv[a])) {
      if (entry.is_regular_file()) files.push_back(entry.path());
    }
    if (files.empty()) {
      std::fprintf(stderr, "%s: no inputs (a missing corpus would pass silently)\n", argv[a]);
      return 1;
    }
    std::sort(files.begin(), files.end());
    for (const auto& file : files) {
      std::fprintf(stderr, "input: %s\n", file.c_str());
      std::ifstream in(file, std::ios::binary);
      const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                    std::istreambuf_iterator<char>());
      LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    }
    total += static_cast<int>(files.size());
  }
  std::printf("%d inputs ran cleanly\n", total);
  return 0;
}
