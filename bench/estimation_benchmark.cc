// Per camera frame at 640x400 and 1280x800 (the D455's binned and native colour sizes): render
// (whole, and only a tracked frame's regions), detect (default and ArUco3 with markers >= 5 % of
// the image, with the recall at 2 m), PnP, Ceres refinement, covariance.
// One thread (cv::setNumThreads(1)): the targets are on one core. Report the medians
// (--benchmark_repetitions=5 --benchmark_report_aggregates_only=true).

#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "camera_scene.h"
#include "cbfnav/estimation/marker_localizer.h"
#include "cbfnav/estimation/tracking_localizer.h"
#include "cbfnav/sim/camera/marker_scene_renderer.h"

namespace {

using namespace cbfnav;

using bench::Config;
using bench::T_W_T1;
using bench::View;

struct Setup {
  estimation::CameraModel camera;
  estimation::MarkerLayout base, target;
  std::unique_ptr<sim::MarkerSceneRenderer> renderer;
  std::vector<cv::Mat> frames_1m, frames_2m;                         // 8 views each
  std::vector<std::vector<estimation::MarkerDetection>> visible_2m;  // wholly in view at 2 m
};

const Setup& GetSetup(int resolution) {
  static std::map<int, std::unique_ptr<Setup>> cache;
  auto& s = cache[resolution];
  if (s) return *s;
  s = std::make_unique<Setup>();
  s->camera = estimation::LoadCameraYaml(Config(
      resolution == 0 ? "configs/camera/d455_640x400.yaml" : "configs/camera/d455_1280x800.yaml"));
  s->base = estimation::LoadLayoutYaml(Config("configs/layouts/base_array.yaml"));
  s->target = estimation::LoadLayoutYaml(Config("configs/layouts/target_marker.yaml"));
  s->renderer = std::make_unique<sim::MarkerSceneRenderer>(
      s->camera, std::vector<sim::MarkedRobot>{{s->base, Eigen::Isometry3d::Identity()},
                                               {s->target, T_W_T1()}});
  for (int k = 0; k < 8; ++k) {
    s->frames_1m.push_back(s->renderer->Render(View(1.0, k)));
    s->frames_2m.push_back(s->renderer->Render(View(2.0, k)));
    s->visible_2m.push_back(s->renderer->VisibleMarkers(View(2.0, k)));
  }
  return *s;
}

const char* Name(int resolution) { return resolution == 0 ? "640x400" : "1280x800"; }

void BM_Render(benchmark::State& state) {
  const int resolution = static_cast<int>(state.range(0));
  const Setup& s = GetSetup(resolution);
  int k = 0;
  cv::Mat image;
  for (auto _ : state) {
    image = s.renderer->Render(View(1.0, k++ % 8));
    benchmark::DoNotOptimize(image.data);
  }
  if (image.cols != s.camera.intrinsics().width_px) state.SkipWithError("wrong image size");
  state.SetLabel(Name(resolution));
}
BENCHMARK(BM_Render)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// A tracked frame as the camera sensing renders it (camera.render_searched_only): only the
// regions the tracker plans from the last frame's poses (no motion between the frames), grown
// by the detector's read margin. Counter area_fraction: those regions' share of the image.
void BM_RenderTrackedRegions(benchmark::State& state) {
  const int resolution = static_cast<int>(state.range(0));
  const Setup& s = GetSetup(resolution);
  std::vector<std::vector<cv::Rect>> regions(8);
  double area = 0.0;
  for (int k = 0; k < 8; ++k) {
    estimation::TrackingLocalizer tracker(s.camera, {s.base, s.target});
    tracker.Localize(s.frames_1m[k], 0.0);
    const estimation::SearchPlan plan = tracker.PlanSearch(estimation::BodyMotion{});
    if (plan.full) {
      state.SkipWithError("a view would be searched whole, not tracked");
      return;
    }
    for (const auto& r : plan.regions) {
      if (r) regions[k].push_back(estimation::TrackingLocalizer::PixelsRead(*r));
    }
    for (const cv::Rect& r : regions[k]) area += r.area();
  }
  int k = 0;
  cv::Mat image;
  for (auto _ : state) {
    image = s.renderer->RenderRegions(View(1.0, k % 8), {}, regions[k % 8]);
    ++k;
    benchmark::DoNotOptimize(image.data);
  }
  state.counters["area_fraction"] =
      area / (8.0 * s.camera.intrinsics().width_px * s.camera.intrinsics().height_px);
  state.SetLabel(Name(resolution));
}
BENCHMARK(BM_RenderTrackedRegions)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// Both dictionaries in one call (one candidate search), as the localizer does per frame. Arg 1:
// ArUco3. Counter recall_2m: the fraction of the markers wholly in view at 2 m that were detected
// (checked after the loop).
void BM_Detect(benchmark::State& state) {
  const int resolution = static_cast<int>(state.range(0));
  const Setup& s = GetSetup(resolution);
  estimation::DetectorOptions options;
  options.use_aruco3 = state.range(1) != 0;
  if (options.use_aruco3) options.aruco3_min_marker_ratio = 0.05;
  const estimation::MarkerDetector detector(options);
  std::size_t k = 0, found = 0;
  for (auto _ : state) {
    const cv::Mat& image = s.frames_1m[k++ % 8];
    found +=
        detector.Detect(image, std::vector<std::string>{"DICT_6X6_250", "DICT_4X4_250"}).size();
  }
  std::size_t detected_2m = 0, visible_2m = 0;
  for (std::size_t i = 0; i < s.frames_2m.size(); ++i) {
    const auto found_2m =
        detector.Detect(s.frames_2m[i], std::vector<std::string>{"DICT_6X6_250", "DICT_4X4_250"});
    for (const auto& v : s.visible_2m[i]) {
      ++visible_2m;
      for (const auto& d : found_2m) detected_2m += d.id == v.id && d.dictionary == v.dictionary;
    }
  }
  // The default detector must find the array at 1 m; ArUco3's misses are what it reports.
  if (found == 0 && !options.use_aruco3) state.SkipWithError("nothing detected at 1 m");
  state.counters["found_per_frame_1m"] =
      static_cast<double>(found) / static_cast<double>(state.iterations());
  state.counters["recall_2m"] = static_cast<double>(detected_2m) / static_cast<double>(visible_2m);
  state.SetLabel(std::string(Name(resolution)) + (options.use_aruco3 ? " aruco3" : " default"));
}
BENCHMARK(BM_Detect)->Args({0, 0})->Args({0, 1})->Args({1, 0})->Args({1, 1})->Unit(
    benchmark::kMillisecond);

// EstimateLayoutPose on the base array's detected corners (all 36 at 1 m): PnP, Ceres
// refinement (problem build included) and covariance, each timed inside, means as counters.
void BM_BaseArrayPose(benchmark::State& state) {
  const Setup& s = GetSetup(0);
  const estimation::MarkerDetector detector;
  const auto detections = detector.Detect(s.frames_1m[0], "DICT_6X6_250");
  estimation::PoseOptions options;
  options.compute_covariance = state.range(0) != 0;
  double pnp_us = 0.0, refine_us = 0.0, covariance_us = 0.0;
  estimation::LayoutPoseEstimate e;
  for (auto _ : state) {
    e = estimation::EstimateLayoutPose(detections, s.base, s.camera, options);
    pnp_us += e.timing.pnp_us;
    refine_us += e.timing.refine_us;
    covariance_us += e.timing.covariance_us;
  }
  if (!e.valid() || e.corners_used != 36)
    state.SkipWithError("base array pose not valid on 36 corners");
  const double n = static_cast<double>(state.iterations());
  state.counters["pnp_us"] = pnp_us / n;
  state.counters["refine_us"] = refine_us / n;
  state.counters["covariance_us"] = covariance_us / n;
  state.SetLabel(options.compute_covariance ? "with covariance" : "pose only");
}
BENCHMARK(BM_BaseArrayPose)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The whole estimator per frame (both dictionaries, both layouts, covariance).
void BM_Localize(benchmark::State& state) {
  const int resolution = static_cast<int>(state.range(0));
  const Setup& s = GetSetup(resolution);
  estimation::LocalizerOptions options;
  options.detector.use_aruco3 = state.range(1) != 0;
  if (options.detector.use_aruco3) options.detector.aruco3_min_marker_ratio = 0.05;
  const estimation::MarkerLocalizer localizer(s.camera, {s.base, s.target}, options);
  std::size_t k = 0, valid = 0;
  for (auto _ : state) valid += localizer.Localize(s.frames_1m[k++ % 8]).layouts[0].valid();
  if (valid == 0 && !options.detector.use_aruco3) state.SkipWithError("no valid base pose");
  state.counters["base_valid"] =
      static_cast<double>(valid) / static_cast<double>(state.iterations());
  state.SetLabel(std::string(Name(resolution)) +
                 (options.detector.use_aruco3 ? " aruco3" : " default"));
}
BENCHMARK(BM_Localize)
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  cv::setNumThreads(1);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
