#pragma once

// `cbfnav-estimate --repeat N`: warm passes over one image, the median and p90 of each step.

#include <opencv2/core/mat.hpp>

#include "cbfnav/estimation/marker_localizer.h"
#include "estimate_json.h"

namespace cbfnav::app {

/// Localizes `image` once to warm up, then `passes` times, timing each step (detect, PnP,
/// refine, covariance: wall clock, as the localizer reports them) and the whole Localize
/// ("total": the thread's CPU time, so that other load on the machine does not count). With compare_opencv, also times OpenCV's stock
/// detectMarkers (default parameters, once per dictionary of the layouts) on the same image in
/// the same run, interleaved with cbfnav's passes (CPU time too). JSON: {"passes", "threads", "<step>_ms": {"median", "p90"}, ...}.
json RepeatTiming(const estimation::MarkerLocalizer& localizer, const cv::Mat& image, int passes,
                  bool compare_opencv);

/// One line for a person: the medians and p90s of RepeatTiming's JSON.
std::string RepeatSummary(const json& timing);

}  // namespace cbfnav::app
