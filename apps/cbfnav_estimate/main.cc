// cbfnav-estimate --image FILE | --video SOURCE --camera CAMERA.yaml --layout LAYOUT.yaml [...]
// Image: prints, as JSON, every detected marker and each layout's refined pose (RMS,
// covariance); --repeat N times N warm passes. Video: one JSON line per frame.
// Exit status: 0 when every layout has a pose (in every frame), 1 when some has none, 2 for bad
// input.

#include <CLI/CLI.hpp>
#include <iostream>
#include <map>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "cbfnav/estimation/config_error.h"
#include "cbfnav/estimation/marker_localizer.h"
#include "estimate_json.h"
#include "repeat_timing.h"
#include "video_mode.h"

namespace {

using cbfnav::app::json;
using cbfnav::estimation::CornerRefinement;

struct Options {
  std::string image_path, video_source, camera_path, annotated_path;
  std::vector<std::string> layout_paths;
  std::string refinement = "edge-fit";
  bool aruco3 = false;
  double max_rms_px = 2.0;
  int repeat = 0;
  bool compare_opencv = false;
  int threads = 1;
  int max_frames = 0;
  bool tracking = false;
  bool full = false;
};

int RunImage(const Options& o, const std::vector<cbfnav::estimation::MarkerLayout>& layouts,
             const cbfnav::estimation::LocalizerOptions& options) {
  const cv::Mat image = cv::imread(o.image_path, cv::IMREAD_GRAYSCALE);
  if (image.empty()) {
    std::cerr << "cbfnav-estimate: " << o.image_path << ": cannot read the image\n";
    return 2;
  }
  const auto camera =
      cbfnav::estimation::LoadCameraYaml(o.camera_path, std::array<int, 2>{image.cols, image.rows});
  const cbfnav::estimation::MarkerLocalizer localizer(camera, layouts, options);
  const cbfnav::estimation::LocalizationFrame frame = localizer.Localize(image);

  json out{{"image", o.image_path},
           {"image_size_px", {image.cols, image.rows}},
           {"detect_us", frame.detect_us}};
  if (!frame.image_error.empty()) out["image_error"] = frame.image_error;
  out["markers"] = cbfnav::app::MarkersJson(frame);
  out["layouts"] = json::array();
  bool all_valid = true;
  for (const auto& e : frame.layouts) {
    out["layouts"].push_back(cbfnav::app::LayoutJson(e));
    all_valid = all_valid && e.valid();
  }
  if (o.repeat > 0) {
    out["repeat"] = cbfnav::app::RepeatTiming(localizer, image, o.repeat, o.compare_opencv);
    std::cerr << "cbfnav-estimate: " << cbfnav::app::RepeatSummary(out["repeat"]) << "\n";
  }
  std::cout << out.dump(2) << "\n";

  if (!o.annotated_path.empty()) {
    const double axis_m = layouts.front().marker_size_m;
    const cv::Mat annotated = cbfnav::estimation::Annotate(image, frame, camera, axis_m);
    if (!cv::imwrite(o.annotated_path, annotated)) {
      std::cerr << "cbfnav-estimate: cannot write " << o.annotated_path << "\n";
      return 2;
    }
  }
  return all_valid ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Detects ArUco markers in an image or a video and estimates each layout's pose "
               "(JSON)."};
  Options o;
  auto* image = app.add_option("--image", o.image_path, "image file (any format OpenCV reads)");
  auto* video = app.add_option("--video", o.video_source,
                               "video file, device index (0 = /dev/video0) or GStreamer pipeline "
                               "(with '!', ending in appsink): one JSON line per frame");
  image->excludes(video);
  app.add_option("--camera", o.camera_path,
                 "camera calibration YAML (ROS camera_info or OpenCV FileStorage)")
      ->required();
  app.add_option("--layout", o.layout_paths, "marker layout YAML (repeat for several)")
      ->required();
  app.add_option("--save-annotated", o.annotated_path, "write the image with detections and axes")
      ->needs(image);
  const std::map<std::string, CornerRefinement> refinements{
      {"none", CornerRefinement::kNone},
      {"subpix", CornerRefinement::kSubpix},
      {"contour", CornerRefinement::kContour},
      {"apriltag", CornerRefinement::kAprilTag},
      {"adaptive-subpix", CornerRefinement::kAdaptiveSubpix},
      {"edge-fit", CornerRefinement::kEdgeFit}};
  app.add_option("--corner-refinement", o.refinement, "corner refinement")
      ->check(
          CLI::IsMember({"none", "subpix", "contour", "apriltag", "adaptive-subpix", "edge-fit"}));
  app.add_flag("--aruco3", o.aruco3, "use OpenCV's faster ArUco3 detection");
  app.add_option("--max-rms-px", o.max_rms_px, "largest refined RMS that still counts as a pose")
      ->check(CLI::PositiveNumber);
  app.add_option("--repeat", o.repeat,
                 "time N warm passes over the image: median and p90 of each step (JSON "
                 "\"repeat\", and a line on stderr)")
      ->check(CLI::Range(1, 100000))
      ->needs(image);
  app.add_flag("--compare-opencv", o.compare_opencv,
               "with --repeat: also time OpenCV's stock detectMarkers (default parameters)");
  app.add_option("--threads", o.threads, "OpenCV threads (the timings are meant for 1)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  app.add_option("--max-frames", o.max_frames, "with --video: stop after N frames (0: all)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--tracking", o.tracking,
               "with --video: region-of-interest tracking between frames (full frame every 10)");
  app.add_flag("--full", o.full, "with --video: corners and covariances in every line");
  CLI11_PARSE(app, argc, argv);
  if (o.image_path.empty() && o.video_source.empty()) {
    std::cerr << "cbfnav-estimate: give --image FILE or --video SOURCE\n";
    return 2;
  }
  cv::setNumThreads(o.threads);

  try {
    std::vector<cbfnav::estimation::MarkerLayout> layouts;
    for (const std::string& path : o.layout_paths) {
      layouts.push_back(cbfnav::estimation::LoadLayoutYaml(path));
    }
    cbfnav::estimation::LocalizerOptions options;
    options.detector.corner_refinement = refinements.at(o.refinement);
    options.detector.use_aruco3 = o.aruco3;
    options.pose.max_rms_px = o.max_rms_px;
    if (!o.video_source.empty()) {
      cbfnav::app::VideoOptions v{o.video_source, o.camera_path, layouts, options,
                                  o.max_frames,   o.tracking,    o.full};
      return cbfnav::app::RunVideo(v);
    }
    return RunImage(o, layouts, options);
  } catch (const std::exception& e) {
    std::cerr << "cbfnav-estimate: " << e.what() << "\n";
    return 2;
  }
}
