#pragma once

// JSON of what cbfnav-estimate found: the markers, each layout's pose (or why there is none),
// and timings. Insertion order, so the output reads top-down.

#include <nlohmann/json.hpp>

#include "cbfnav/estimation/marker_localizer.h"

namespace cbfnav::app {

using json = nlohmann::ordered_json;

/// One layout's estimate: status (the reason when there is no pose), markers and corners used,
/// RMS, the pose of its frame F in Copt and D, the covariance and the step timings.
json LayoutJson(const estimation::LayoutPoseEstimate& e, bool with_covariance = true);

/// The detected markers: dictionary, id, corners in pixels.
json MarkersJson(const estimation::LocalizationFrame& frame);

/// Step timings of one frame, microseconds: detect, and PnP, refine and covariance summed over
/// the layouts.
json FrameTimingJson(const estimation::LocalizationFrame& frame);

}  // namespace cbfnav::app
