// Detectors side by side on the same rendered frames (issue 15): cbfnav's detector on the full
// frame and while tracking (the region predicted from the previous frame's pose and the true
// motion since, as an IMU gives it), OpenCV 4.6's stock detectMarkers with default parameters
// without refinement and with CORNER_REFINE_SUBPIX, and AprilTag 3 (tag36h11 markers of the same
// size at the same poses, its default detector). Per frame: time (detection only, one thread),
// and after the timed loop the recall at 1 m and 2 m (markers wholly in view found with their
// id) and the corner error against the renderer's truth (RMS, px). Report the medians of
// --benchmark_repetitions=5.

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "cbfnav/estimation/tracking_localizer.h"
#include "camera_scene.h"
#include "cbfnav/sim/camera/marker_scene_renderer.h"

namespace {

using namespace cbfnav;
using estimation::MarkerDetection;

using bench::Config;
using bench::T_W_T1;
using bench::View;

constexpr int kViews = 8;
const double kHeights[2] = {1.0, 2.0};

struct Frame {
  double height_m;
  cv::Mat aruco, april;              // the same pose, ArUco and tag36h11 markers
  std::vector<MarkerDetection> truth;  // corners wholly in view (either scene: same poses)
  std::vector<estimation::SearchRegion> regions;  // tracking: one per layout posed before
  std::vector<std::string> region_dictionaries;
};

struct Scene {
  estimation::CameraModel camera;
  std::vector<estimation::MarkerLayout> layouts;
  std::vector<Frame> frames;
};

std::vector<estimation::MarkerLayout> AprilLayouts(std::vector<estimation::MarkerLayout> layouts) {
  for (auto& l : layouts) {
    l.dictionary = "DICT_APRILTAG_36h11";
    if (l.frame == "T") {
      for (auto& m : l.markers) m.id += 100;  // not the base's ids
    }
  }
  return layouts;
}

const Scene& GetScene(int resolution) {
  static std::map<int, std::unique_ptr<Scene>> cache;
  auto& s = cache[resolution];
  if (s) return *s;
  s = std::make_unique<Scene>();
  s->camera = estimation::LoadCameraYaml(Config(
      resolution == 0 ? "configs/camera/d455_640x400.yaml" : "configs/camera/d455_1280x800.yaml"));
  s->layouts = {estimation::LoadLayoutYaml(Config("configs/layouts/base_array.yaml")),
                estimation::LoadLayoutYaml(Config("configs/layouts/target_marker.yaml"))};
  const auto april = AprilLayouts(s->layouts);
  sim::MarkerSceneRenderer aruco_renderer(
      s->camera, {{s->layouts[0], Eigen::Isometry3d::Identity()}, {s->layouts[1], T_W_T1()}});
  sim::MarkerSceneRenderer april_renderer(
      s->camera, {{april[0], Eigen::Isometry3d::Identity()}, {april[1], T_W_T1()}});
  estimation::TrackingLocalizer tracker(s->camera, s->layouts);
  const Eigen::Isometry3d T_D_Copt = s->camera.mount().T_D_Copt();
  for (double h : kHeights) {
    for (int k = 0; k < kViews; ++k) {
      Frame f;
      f.height_m = h;
      f.aruco = aruco_renderer.Render(View(h, k));
      f.april = april_renderer.Render(View(h, k));
      f.truth = aruco_renderer.VisibleMarkers(View(h, k));
      // Tracking: the previous frame's pose, moved by the true motion into this frame.
      const auto previous = tracker.localizer().Localize(aruco_renderer.Render(View(h, k, 1.0)));
      const Eigen::Isometry3d T_Copt_Coptprev =
          (View(h, k) * T_D_Copt).inverse() * (View(h, k, 1.0) * T_D_Copt);
      for (std::size_t i = 0; i < s->layouts.size(); ++i) {
        const auto& e = previous.layouts[i];
        if (!e.valid()) continue;
        Eigen::Isometry3d T_Copt_F = Eigen::Isometry3d::Identity();
        T_Copt_F.linear() = e.q_Copt_F.toRotationMatrix();
        T_Copt_F.translation() = e.p_Copt_F;
        if (auto r = tracker.PredictRegion(s->layouts[i], T_Copt_Coptprev * T_Copt_F,
                                           tracker.tracking().pad_fraction)) {
          f.regions.push_back(*r);
          f.region_dictionaries.push_back(s->layouts[i].dictionary);
        }
      }
      s->frames.push_back(std::move(f));
    }
  }
  return *s;
}

// Recall and corner RMS per height, from each frame's detections (ids matched within the
// dictionary family; corners matched to the nearest true corner, so any corner order counts).
void Score(benchmark::State& state, const Scene& s,
           const std::vector<std::vector<MarkerDetection>>& found, bool april) {
  for (double h : kHeights) {
    int visible = 0, detected = 0, corners = 0;
    double sq = 0.0;
    for (std::size_t i = 0; i < s.frames.size(); ++i) {
      if (s.frames[i].height_m != h) continue;
      for (const MarkerDetection& t : s.frames[i].truth) {
        ++visible;
        const int id = april && t.dictionary == "DICT_4X4_250" ? t.id + 100 : t.id;
        const bool family_6x6 = t.dictionary == "DICT_6X6_250";
        for (const MarkerDetection& d : found[i]) {
          const bool same = april ? d.id == id
                                  : d.id == id && (d.dictionary == "DICT_6X6_250") == family_6x6;
          if (!same) continue;
          ++detected;
          for (const auto& c : d.corners_px) {
            double best = 1e30;
            for (const auto& tc : t.corners_px) best = std::min(best, (c - tc).squaredNorm());
            sq += best;
            ++corners;
          }
          break;
        }
      }
    }
    const std::string at = h == 1.0 ? "_1m" : "_2m";
    state.counters["recall" + at] = visible ? static_cast<double>(detected) / visible : 0.0;
    state.counters["corner_rms_px" + at] = corners ? std::sqrt(sq / corners) : 0.0;
  }
}

const char* Name(int resolution) { return resolution == 0 ? "640x400" : "1280x800"; }

// Arg 0: resolution; arg 1: 0 cbfnav full frame, 1 cbfnav tracking, 2 OpenCV default (no
// refinement), 3 OpenCV CORNER_REFINE_SUBPIX.
void BM_ArucoDetectors(benchmark::State& state) {
  const Scene& s = GetScene(static_cast<int>(state.range(0)));
  const int kind = static_cast<int>(state.range(1));
  estimation::DetectorOptions options;
  if (kind >= 2) options = estimation::DetectorOptions::OpenCvDefaults();
  if (kind == 3) options.corner_refinement = estimation::CornerRefinement::kSubpix;
  const estimation::MarkerDetector detector(options);
  const std::vector<std::string> dictionaries = {"DICT_6X6_250", "DICT_4X4_250"};
  auto detect = [&](const Frame& f) {
    if (kind != 1) return detector.Detect(f.aruco, dictionaries);
    std::vector<MarkerDetection> all;
    for (std::size_t r = 0; r < f.regions.size(); ++r) {
      for (auto& d : detector.DetectInRegion(f.aruco, f.region_dictionaries[r], f.regions[r])) {
        all.push_back(d);
      }
    }
    return all;
  };
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(detect(s.frames[k++ % s.frames.size()]));
  std::vector<std::vector<MarkerDetection>> found;
  for (const Frame& f : s.frames) found.push_back(detect(f));
  Score(state, s, found, false);
  if (state.counters["recall_1m"] == 0.0) state.SkipWithError("nothing detected at 1 m");
  static const char* kNames[] = {"cbfnav full frame", "cbfnav tracking", "OpenCV default",
                                 "OpenCV SUBPIX"};
  state.SetLabel(std::string(Name(static_cast<int>(state.range(0)))) + " " + kNames[kind]);
}
BENCHMARK(BM_ArucoDetectors)
    ->ArgsProduct({{0, 1}, {0, 1, 2, 3}})
    ->Unit(benchmark::kMillisecond);

// AprilTag 3 (libapriltag 3.3), tag36h11, its defaults (quad_decimate 2, refine_edges) on one
// thread. Arg 0: resolution; arg 1: quad_decimate x10 (20: the default; 10: full resolution).
void BM_AprilTag3(benchmark::State& state) {
  const Scene& s = GetScene(static_cast<int>(state.range(0)));
  apriltag_family_t* family = tag36h11_create();
  apriltag_detector_t* detector = apriltag_detector_create();
  apriltag_detector_add_family(detector, family);
  detector->nthreads = 1;
  detector->quad_decimate = static_cast<float>(state.range(1)) / 10.0f;
  auto detect = [&](const Frame& f) {
    image_u8_t image{f.april.cols, f.april.rows, static_cast<int32_t>(f.april.step),
                     f.april.data};
    zarray_t* detections = apriltag_detector_detect(detector, &image);
    std::vector<MarkerDetection> out;
    for (int i = 0; i < zarray_size(detections); ++i) {
      apriltag_detection_t* d = nullptr;
      zarray_get(detections, i, &d);
      MarkerDetection m;
      m.dictionary = "tag36h11";
      m.id = d->id;
      for (int c = 0; c < 4; ++c) m.corners_px[c] = {d->p[c][0] - 0.5, d->p[c][1] - 0.5};
      out.push_back(m);
    }
    apriltag_detections_destroy(detections);
    return out;
  };
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(detect(s.frames[k++ % s.frames.size()]));
  std::vector<std::vector<MarkerDetection>> found;
  for (const Frame& f : s.frames) found.push_back(detect(f));
  Score(state, s, found, true);
  apriltag_detector_destroy(detector);
  tag36h11_destroy(family);
  if (state.counters["recall_1m"] == 0.0) state.SkipWithError("nothing detected at 1 m");
  state.SetLabel(std::string(Name(static_cast<int>(state.range(0)))) + " AprilTag 3 decimate " +
                 std::to_string(state.range(1) / 10.0).substr(0, 3));
}
BENCHMARK(BM_AprilTag3)->ArgsProduct({{0, 1}, {20, 10}})->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  cv::setNumThreads(1);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
