#include "repeat_timing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>
#include <opencv2/core/utility.hpp>
#include <string>
#include <vector>

namespace cbfnav::app {
namespace {

// Nearest-rank percentile of `samples` (not empty), q in [0, 1].
double Percentile(std::vector<double> samples, double q) {
  std::sort(samples.begin(), samples.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(samples.size())));
  return samples[std::clamp<std::size_t>(rank, 1, samples.size()) - 1];
}

json Stats(const std::vector<double>& samples_us) {
  return {{"median", Percentile(samples_us, 0.5) / 1000.0},
          {"p90", Percentile(samples_us, 0.9) / 1000.0}};
}

// The calling thread's CPU time, us: on a loaded machine the wall clock also counts the time
// other processes held the core.
double ThreadCpuUs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e6 * static_cast<double>(t.tv_sec) + 1e-3 * static_cast<double>(t.tv_nsec);
}

}  // namespace

json RepeatTiming(const estimation::MarkerLocalizer& localizer, const cv::Mat& image, int passes,
                  bool compare_opencv) {
  std::vector<std::string> dictionaries;
  for (const auto& layout : localizer.layouts()) {
    if (std::find(dictionaries.begin(), dictionaries.end(), layout.dictionary) ==
        dictionaries.end()) {
      dictionaries.push_back(layout.dictionary);
    }
  }
  const estimation::MarkerDetector stock(estimation::DetectorOptions::OpenCvDefaults());
  // Warm-up: caches, the dictionaries, Ceres' first allocations.
  localizer.Localize(image);
  std::size_t stock_found = compare_opencv ? stock.Detect(image, dictionaries).size() : 0;
  std::map<std::string, std::vector<double>> us;
  for (int pass = 0; pass < passes; ++pass) {
    double start = ThreadCpuUs();
    const estimation::LocalizationFrame frame = localizer.Localize(image);
    us["total"].push_back(ThreadCpuUs() - start);
    const json steps = FrameTimingJson(frame);
    for (const auto& [step, value] : steps.items()) us[step].push_back(value.get<double>());
    if (compare_opencv) {  // interleaved, so that a change of load hits both alike
      start = ThreadCpuUs();
      stock_found = stock.Detect(image, dictionaries).size();
      us["opencv"].push_back(ThreadCpuUs() - start);
    }
  }
  json out{{"passes", passes}, {"threads", cv::getNumThreads()}};
  for (const char* step : {"detect", "pnp", "refine", "covariance", "total"}) {
    out[std::string(step) + "_ms"] = Stats(us[step]);
  }
  if (compare_opencv) {
    out["opencv_detect_markers_ms"] = Stats(us["opencv"]);
    out["opencv_markers_found"] = stock_found;
    out["total_over_opencv_detect"] =
        Percentile(us["total"], 0.5) / std::max(Percentile(us["opencv"], 0.5), 1e-9);
  }
  return out;
}

std::string RepeatSummary(const json& t) {
  std::string s = std::to_string(t["passes"].get<int>()) + " warm passes, " +
                  std::to_string(t["threads"].get<int>()) + " OpenCV thread(s), median / p90 ms:";
  char buffer[96];
  for (const char* step : {"detect", "pnp", "refine", "covariance", "total"}) {
    const json& x = t[std::string(step) + "_ms"];
    std::snprintf(buffer, sizeof buffer, " %s %.3f / %.3f", step, x["median"].get<double>(),
                  x["p90"].get<double>());
    s += buffer;
  }
  if (t.contains("opencv_detect_markers_ms")) {
    const json& x = t["opencv_detect_markers_ms"];
    std::snprintf(buffer, sizeof buffer, "; OpenCV detectMarkers (defaults) %.3f / %.3f: ratio %.2f",
                  x["median"].get<double>(), x["p90"].get<double>(),
                  t["total_over_opencv_detect"].get<double>());
    s += buffer;
  }
  return s;
}

}  // namespace cbfnav::app
