#include "video_mode.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "cbfnav/estimation/config_error.h"
#include "cbfnav/estimation/tracking_localizer.h"
#include "estimate_json.h"

namespace cbfnav::app {
namespace {

bool IsDeviceIndex(const std::string& s) {
  return !s.empty() && s.size() < 4 && std::all_of(s.begin(), s.end(), ::isdigit);
}

cv::VideoCapture Open(const std::string& source) {
  cv::VideoCapture capture;
  if (IsDeviceIndex(source)) {
    capture.open(std::stoi(source), cv::CAP_ANY);
  } else if (source.find('!') != std::string::npos) {
    capture.open(source, cv::CAP_GSTREAMER);
  } else {
    capture.open(source, cv::CAP_ANY);
  }
  return capture;
}

}  // namespace

int RunVideo(const VideoOptions& o) {
  cv::VideoCapture capture = Open(o.source);
  cv::Mat image;
  if (!capture.isOpened() || !capture.read(image) || image.empty()) {
    std::cerr << "cbfnav-estimate: --video " << o.source
              << ": cannot open or read (expected a video file, a device index such as 0, or a "
                 "GStreamer pipeline ending in appsink)\n";
    return 2;
  }
  estimation::TrackingOptions tracking;
  if (!o.tracking) tracking.full_frame_every = tracking.search_untracked_every = 1;
  std::optional<estimation::TrackingLocalizer> localizer;
  try {
    const auto camera = estimation::LoadCameraYaml(o.camera_path,
                                                   std::array<int, 2>{image.cols, image.rows});
    localizer.emplace(camera, o.layouts, o.localizer, tracking);
  } catch (const std::exception& e) {
    std::cerr << "cbfnav-estimate: " << e.what() << "\n";
    return 2;
  }

  const double fps = capture.get(cv::CAP_PROP_FPS);
  const auto start = std::chrono::steady_clock::now();
  std::vector<int> posed(o.layouts.size(), 0);
  int frames = 0;
  while (!image.empty() && (o.max_frames == 0 || frames < o.max_frames)) {
    // A file's frames are stamped by their index and rate; a live stream by the wall clock.
    const double stamp_s =
        fps > 0.0 && capture.get(cv::CAP_PROP_FRAME_COUNT) > 0
            ? frames / fps
            : std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const auto t0 = std::chrono::steady_clock::now();
    const estimation::LocalizationFrame frame = localizer->Localize(image, stamp_s);
    const double localize_us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    json timing = FrameTimingJson(frame);
    timing["localize"] = localize_us;
    json line{{"frame", frames},
              {"stamp_s", stamp_s},
              {"image_size_px", {image.cols, image.rows}},
              {"search", frame.full_frame ? "full" : "tracked"},
              {"timing_us", timing}};
    if (!frame.image_error.empty()) line["image_error"] = frame.image_error;
    if (o.full) {
      line["markers"] = MarkersJson(frame);
    } else {
      json ids = json::array();
      for (const auto& d : frame.detections) ids.push_back({{"dictionary", d.dictionary}, {"id", d.id}});
      line["markers"] = ids;
    }
    line["layouts"] = json::array();
    for (std::size_t i = 0; i < frame.layouts.size(); ++i) {
      line["layouts"].push_back(LayoutJson(frame.layouts[i], o.full));
      posed[i] += frame.layouts[i].valid();
    }
    std::cout << line.dump() << std::endl;  // a line per frame, flushed for a live reader
    ++frames;
    if (!capture.read(image)) break;
  }
  std::cerr << "cbfnav-estimate: " << frames << " frames from " << o.source << "; posed:";
  bool all = frames > 0;
  for (std::size_t i = 0; i < posed.size(); ++i) {
    std::cerr << " " << o.layouts[i].name << " " << posed[i] << "/" << frames;
    all = all && posed[i] == frames;
  }
  std::cerr << "\n";
  return all ? 0 : 1;
}

}  // namespace cbfnav::app
