#pragma once

// `cbfnav-estimate --video SOURCE`: one JSON line per frame of a video stream.

#include <string>
#include <vector>

#include "cbfnav/estimation/marker_localizer.h"

namespace cbfnav::app {

struct VideoOptions {
  /// A video file, a device index ("0": /dev/video0 through V4L2), or a GStreamer pipeline
  /// (any text with '!', ending in appsink), opened with OpenCV's VideoCapture.
  std::string source;
  std::string camera_path;
  std::vector<estimation::MarkerLayout> layouts;
  estimation::LocalizerOptions localizer;
  int max_frames = 0;     ///< 0: until the stream ends
  bool tracking = false;  ///< ROI tracking between frames (no IMU: wider regions)
  bool full = false;      ///< corners and covariances in every line
};

/// Reads the stream to its end (or max_frames) and prints, per frame, {"frame", "stamp_s",
/// "search", "timing_us", "markers", "layouts": [pose or status]} on stdout, then a summary on
/// stderr. Exit status: 0 every frame posed every layout, 1 some did not, 2 the source could
/// not be opened or the calibration not read.
int RunVideo(const VideoOptions& options);

}  // namespace cbfnav::app
