// The synthetic camera (sim/src/camera): geometry against the camera model, determinism,
// noise, exposure, motion blur, frame output.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cbfnav/estimation/marker_detector.h"
#include "cbfnav/sim/camera/frame_recorder.h"
#include "cbfnav/sim/camera/marker_scene_renderer.h"
#include "test_scene.h"

namespace cbfnav::sim {
namespace {

using estimation::testing::BodyPoseWithCameraAt;
using estimation::testing::Deg;

MarkerSceneRenderer PaperScene(
    double noise_dn, const estimation::CameraModel& camera = estimation::testing::DefaultCamera()) {
  CameraRenderOptions options;
  options.noise_sigma_dn = noise_dn;
  return MarkerSceneRenderer(camera,
                             {{estimation::testing::BaseLayout(), Eigen::Isometry3d::Identity()},
                              {estimation::testing::TargetLayout(), estimation::testing::T_W_T1()}},
                             options);
}

// Sub-pixel position where a row crosses the mid level between white and black, scanning from
// `from` toward `to`.
double EdgeCrossing(const cv::Mat& image, int row, int from, int to, double mid) {
  const int step = to > from ? 1 : -1;
  for (int u = from; u != to; u += step) {
    const double a = image.at<uchar>(row, u), b = image.at<uchar>(row, u + step);
    if ((a - mid) * (b - mid) <= 0.0 && a != b) return u + step * (a - mid) / (a - b);
  }
  return -1.0;
}

// A person can check this one: looking straight down at the target marker with an ideal
// pinhole, its left and right edges must land where the pinhole puts them.
TEST(MarkerSceneRenderer, MarkerEdgesLandWhereThePinholePutsThem) {
  estimation::CameraIntrinsics k;  // 640x400, f = 320, no distortion
  const estimation::CameraModel camera(k, {});
  estimation::MarkerLayout marker = estimation::testing::TargetLayout();
  marker.T_L_F = Eigen::Isometry3d::Identity();
  CameraRenderOptions options;
  options.noise_sigma_dn = 0.0;
  MarkerSceneRenderer renderer(camera, {{marker, Eigen::Isometry3d::Identity()}}, options);
  for (double h : {0.3, 0.6, 1.2}) {
    const cv::Mat image = renderer.Render(BodyPoseWithCameraAt({0.0011, 0.0017, -h}, 0.0));
    // The marker spans x_Copt = y_W in [-0.065, 0.065] m: u = cx + f (y_W - 0.0017) / h.
    const double left_truth = 319.5 + 320.0 * (-0.065 - 0.0017) / h;
    const double right_truth = 319.5 + 320.0 * (0.065 - 0.0017) / h;
    const double mid = 0.5 * 255.0 * (options.white_albedo + options.black_albedo);
    // The row through x_W = 0.060 (5 mm inside the top edge) crosses only the black border;
    // scan from the marker's middle outward to its first black-to-white edge.
    const int row = static_cast<int>(199.5 + 320.0 * (0.0011 - 0.060) / h);
    const int middle = static_cast<int>(319.5 - 320.0 * 0.0017 / h);
    // 0.2 px: the linear interpolation of a ~2 px ramp; a half-texel or half-pixel convention
    // error would show as >= 0.5 px.
    EXPECT_NEAR(EdgeCrossing(image, row, middle, 0, mid), left_truth, 0.2) << "h " << h;
    EXPECT_NEAR(EdgeCrossing(image, row, middle, 639, mid), right_truth, 0.2) << "h " << h;
  }
}

// With distortion, OpenCV's detector on the rendered image finds the corners that
// cv::projectPoints predicts: the renderer's lens is the calibration's.
TEST(MarkerSceneRenderer, DetectedCornersMatchProjectedTruthWithDistortion) {
  MarkerSceneRenderer renderer = PaperScene(0.0);
  const estimation::MarkerDetector detector;
  for (double h : {0.5, 1.0, 1.8}) {
    const Eigen::Isometry3d T_W_D =
        BodyPoseWithCameraAt({-0.25, 0.2, -h}, Deg(35), Deg(12), Deg(60));
    const auto truth = renderer.VisibleMarkers(T_W_D);
    const auto found = detector.Detect(renderer.Render(T_W_D), "DICT_6X6_250");
    ASSERT_GE(found.size(), 4u) << "h " << h;
    double sum_sq = 0.0;
    int n = 0;
    for (const auto& f : found) {
      for (const auto& t : truth) {
        if (t.id != f.id || t.dictionary != f.dictionary) continue;
        for (int c = 0; c < 4; ++c) {
          const double e = (f.corners_px[c] - t.corners_px[c]).norm();
          EXPECT_LT(e, 0.3) << "h " << h << " id " << f.id << " corner " << c;
          sum_sq += e * e;
          ++n;
        }
      }
    }
    EXPECT_EQ(n, 4 * static_cast<int>(found.size()));  // every detection is a visible marker
    EXPECT_LT(std::sqrt(sum_sq / n), 0.12) << "h " << h;
  }
}

TEST(MarkerSceneRenderer, ImageTopIsForward) {
  MarkerSceneRenderer renderer = PaperScene(0.0);
  // Drone 0.6 m behind the base array's centre (x_W = -0.1), facing +x_W: the array is ahead,
  // so it appears in the upper half of the image.
  const Eigen::Isometry3d T_W_D = BodyPoseWithCameraAt({-0.7, 0.0, -1.0}, 0.0);
  const auto visible = renderer.VisibleMarkers(T_W_D);
  ASSERT_FALSE(visible.empty());
  for (const auto& m : visible) EXPECT_LT(m.corners_px[0].y(), 200.0);
}

TEST(MarkerSceneRenderer, SameSeedSameImageAndNoiseHasTheConfiguredSigma) {
  const Eigen::Isometry3d T_W_D = BodyPoseWithCameraAt({-0.1, 0.0, -0.6}, 0.0);
  MarkerSceneRenderer a = PaperScene(3.0), b = PaperScene(3.0), clean = PaperScene(0.0);
  const cv::Mat ia = a.Render(T_W_D), ib = b.Render(T_W_D), ic = clean.Render(T_W_D);
  EXPECT_EQ(cv::norm(ia, ib, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(ia, a.Render(T_W_D), cv::NORM_INF), 0.0);  // next frame, new noise
  cv::Mat diff;
  cv::subtract(ia, ic, diff, cv::noArray(), CV_32F);
  cv::Scalar mean, stddev;
  cv::meanStdDev(diff, mean, stddev);
  EXPECT_NEAR(stddev[0], 3.0, 0.3);  // rounding to 8 bits adds 1/12 DN^2
  EXPECT_NEAR(mean[0], 0.0, 0.1);
}

TEST(MarkerSceneRenderer, ExposureGainScalesBrightness) {
  MarkerSceneRenderer renderer = PaperScene(0.0);
  const Eigen::Isometry3d T_W_D = BodyPoseWithCameraAt({-0.1, 0.0, -0.8}, 0.0);
  RenderEffects dark;
  dark.exposure_gain = 0.5;
  const double full = cv::mean(renderer.Render(T_W_D))[0];
  const double half = cv::mean(renderer.Render(T_W_D, dark))[0];
  EXPECT_NEAR(half / full, 0.5, 0.01);
}

// The streak stands for the exposure's integral: it must be much closer to the average of
// images rendered along the path (start .. mid .. end) than the sharp mid-exposure image is.
TEST(MarkerSceneRenderer, MotionBlurApproximatesTheIntegratedExposure) {
  MarkerSceneRenderer renderer = PaperScene(0.0);
  const Eigen::Vector3d mid(-0.1, 0.0, -0.8), start(-0.1, -0.008, -0.8);  // 8 mm sideways
  RenderEffects blur;
  blur.T_W_D_exposure_start = BodyPoseWithCameraAt(start, 0.0);
  const cv::Mat sharp = renderer.Render(BodyPoseWithCameraAt(mid, 0.0));
  const cv::Mat smeared = renderer.Render(BodyPoseWithCameraAt(mid, 0.0), blur);
  cv::Mat integral = cv::Mat::zeros(sharp.size(), CV_32F);
  constexpr int kSteps = 17;
  for (int i = 0; i < kSteps; ++i) {
    const double t = static_cast<double>(i) / (kSteps - 1);  // start .. end = 2 mid - start
    cv::Mat sub;
    renderer.Render(BodyPoseWithCameraAt(start + 2.0 * t * (mid - start), 0.0))
        .convertTo(sub, CV_32F);
    integral += sub / kSteps;
  }
  cv::Mat sharp_f, smeared_f;
  sharp.convertTo(sharp_f, CV_32F);
  smeared.convertTo(smeared_f, CV_32F);
  const double smeared_error = cv::norm(smeared_f, integral, cv::NORM_L1);
  const double sharp_error = cv::norm(sharp_f, integral, cv::NORM_L1);
  EXPECT_LT(smeared_error, 0.25 * sharp_error);
}

// Regions are rendered as the whole image has them, bit for bit, noise, optics blur and motion
// blur included, and the random stream goes on as after a whole frame: frame 0 in regions on one
// renderer and whole on its twin, then frame 1 whole on both.
TEST(MarkerSceneRenderer, RegionsHoldTheWholeImagesPixelsBitForBit) {
  MarkerSceneRenderer whole = PaperScene(2.0), regions = PaperScene(2.0);
  const Eigen::Isometry3d T_W_D = BodyPoseWithCameraAt({0.05, -0.02, -0.9}, Deg(7.0));
  RenderEffects blur;  // a short streak: 3 mm sideways in half the exposure at 0.9 m, ~5 px
  blur.T_W_D_exposure_start = BodyPoseWithCameraAt({0.05, -0.023, -0.9}, Deg(7.0));
  for (const RenderEffects& effects : {RenderEffects{}, blur}) {
    // Two that overlap, one across the image's border, one wholly outside.
    const std::vector<cv::Rect> rects = {
        {100, 80, 120, 90}, {180, 120, 100, 100}, {560, 350, 200, 100}, {700, 10, 20, 20}};
    const cv::Mat a = whole.Render(T_W_D, effects);
    const cv::Mat b = regions.RenderRegions(T_W_D, effects, rects);
    cv::Mat inside = cv::Mat::zeros(a.size(), CV_8U);
    for (const cv::Rect& r : rects) inside(r & cv::Rect(0, 0, a.cols, a.rows)).setTo(255);
    cv::Mat differ;
    cv::compare(a, b, differ, cv::CMP_NE);
    EXPECT_EQ(cv::countNonZero(differ & inside), 0) << "a region's pixel differs";
    EXPECT_EQ(cv::countNonZero(b & ~inside), 0) << "a pixel outside the regions was rendered";
    EXPECT_GT(cv::countNonZero(b & inside), 0.9 * cv::countNonZero(inside));
    // The same frame whole, and then the next frame, are the twin's.
    EXPECT_EQ(cv::norm(regions.RenderLastFrameWhole(), a, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(regions.Render(T_W_D, effects), whole.Render(T_W_D, effects), cv::NORM_INF),
              0.0);
  }
  EXPECT_EQ(cv::countNonZero(regions.RenderRegions(T_W_D, {}, {})), 0) << "no region, no pixel";
  whole.Render(T_W_D);  // the twin's stream kept in step
  // A long streak (3 cm, ~50 px): filtered whole, as documented.
  RenderEffects long_blur;
  long_blur.T_W_D_exposure_start = BodyPoseWithCameraAt({0.05, -0.05, -0.9}, Deg(7.0));
  const std::vector<cv::Rect> one = {{100, 80, 120, 90}};
  EXPECT_EQ(cv::norm(regions.RenderRegions(T_W_D, long_blur, one), whole.Render(T_W_D, long_blur),
                     cv::NORM_INF),
            0.0);
}

TEST(MarkerSceneRenderer, RefusesALayoutThatIsNotFlat) {
  estimation::MarkerLayout bent = estimation::testing::BaseLayout();
  bent.markers[2].T_L_A.translation().z() = 0.05;
  EXPECT_THROW(MarkerSceneRenderer(estimation::testing::DefaultCamera(),
                                   {{bent, Eigen::Isometry3d::Identity()}}),
               std::invalid_argument);
}

TEST(FrameRecorder, WritesAPngSequenceThatReadsBackExactly) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("cbfnav_frames_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  FrameRecorder recorder((dir / "frame_%03d.png").string());
  const cv::Mat frame(40, 60, CV_8UC1, cv::Scalar(77));
  ASSERT_TRUE(recorder.Write(frame));
  ASSERT_TRUE(recorder.Write(frame));
  EXPECT_EQ(recorder.frames_written(), 2);
  const cv::Mat back = cv::imread((dir / "frame_001.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(back.empty());
  EXPECT_EQ(cv::norm(back, frame, cv::NORM_INF), 0.0);
  EXPECT_FALSE(recorder.Write(cv::Mat()));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cbfnav::sim
