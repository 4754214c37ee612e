// Bad input never crashes: every case returns "no pose, because ...".

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "cbfnav/estimation/marker_localizer.h"
#include "cbfnav/sim/camera/marker_scene_renderer.h"
#include "test_scene.h"

namespace cbfnav::estimation {
namespace {

using testing::BodyPoseWithCameraAt;

MarkerLocalizer Localizer() {
  return MarkerLocalizer(testing::DefaultCamera(),
                         {testing::BaseLayout(), testing::TargetLayout()});
}

void ExpectNoPose(const LocalizationFrame& f, PoseStatus why) {
  ASSERT_EQ(f.layouts.size(), 2u);
  for (const auto& e : f.layouts) {
    EXPECT_EQ(e.status, why) << e.layout << ": " << ToString(e.status);
    EXPECT_FALSE(e.ToFramePose().valid);
  }
  const frames::RelativePoseMeasurement m = ToRelativePoseMeasurement(f);
  EXPECT_FALSE(m.base.valid);
  EXPECT_FALSE(m.target.valid);
}

TEST(BadInput, EmptyWrongTypeOrWrongSizeImage) {
  const MarkerLocalizer localizer = Localizer();
  for (const cv::Mat& image : {cv::Mat(), cv::Mat(400, 640, CV_32FC1, cv::Scalar(0.5)),
                               cv::Mat(400, 640, CV_8UC4, cv::Scalar(1, 2, 3, 4)),
                               cv::Mat(400, 640, CV_16UC1, cv::Scalar(1000)),
                               cv::Mat(480, 640, CV_8UC1, cv::Scalar(128))}) {
    const LocalizationFrame f = localizer.Localize(image);
    EXPECT_FALSE(f.image_error.empty());
    ExpectNoPose(f, PoseStatus::kInvalidImage);
  }
  EXPECT_NE(localizer.Localize(cv::Mat(480, 640, CV_8UC1)).image_error.find("640x480"),
            std::string::npos);
}

TEST(BadInput, ImageWithoutMarkers) {
  const MarkerLocalizer localizer = Localizer();
  cv::Mat noise(400, 640, CV_8UC1);
  cv::randu(noise, 0, 255);
  ExpectNoPose(localizer.Localize(noise), PoseStatus::kNoMarkers);
  ExpectNoPose(localizer.Localize(cv::Mat(400, 640, CV_8UC1, cv::Scalar(255))),
               PoseStatus::kNoMarkers);
}

TEST(BadInput, BgrImageIsAccepted) {
  const CameraModel camera = testing::DefaultCamera();
  sim::MarkerSceneRenderer renderer(camera,
                                    {{testing::BaseLayout(), Eigen::Isometry3d::Identity()}});
  cv::Mat bgr;
  cv::cvtColor(renderer.Render(BodyPoseWithCameraAt({-0.1, 0.0, -0.8}, 0.3)), bgr,
               cv::COLOR_GRAY2BGR);
  EXPECT_TRUE(Localizer().Localize(bgr).layouts[0].valid());
}

// The base array rendered, but the localizer only knows a 5x5 layout with the same ids.
TEST(BadInput, MarkersOfAnotherDictionaryAreNotOurs) {
  const CameraModel camera = testing::DefaultCamera();
  sim::MarkerSceneRenderer renderer(camera,
                                    {{testing::BaseLayout(), Eigen::Isometry3d::Identity()}});
  MarkerLayout other = testing::BaseLayout();
  other.dictionary = "DICT_5X5_250";
  const MarkerLocalizer localizer(camera, {other});
  const LocalizationFrame f =
      localizer.Localize(renderer.Render(BodyPoseWithCameraAt({-0.1, 0.0, -0.8}, 0.0)));
  EXPECT_EQ(f.layouts[0].status, PoseStatus::kNoMarkers);
}

// The target marker half out of the image: ArUco may still decode it, but a clipped marker's
// corners are fitted to the image border, so it must not make a pose.
TEST(BadInput, MarkerCutByTheImageBorderGivesNoPose) {
  const CameraModel camera = testing::DefaultCamera();
  const Eigen::Isometry3d T_W_T = testing::T_W_T1();
  sim::MarkerSceneRenderer renderer(camera, {{testing::TargetLayout(), T_W_T}});
  const MarkerLocalizer localizer(camera, {testing::TargetLayout()});
  // Camera 0.3 m above a point 0.2 m beside the marker: one corner leaves the image.
  const Eigen::Vector3d marker_W = T_W_T * Eigen::Vector3d(-0.07, -0.06, 0.0);
  int rejected = 0;
  for (double shift = 0.10; shift <= 0.30; shift += 0.01) {
    const Eigen::Isometry3d T_W_D =
        BodyPoseWithCameraAt(marker_W + Eigen::Vector3d(0.0, shift, -0.3), 0.0);
    const auto visible = renderer.VisibleMarkers(T_W_D);
    const LocalizationFrame f = localizer.Localize(renderer.Render(T_W_D));
    if (visible.empty()) {  // some corner outside the image
      EXPECT_FALSE(f.layouts[0].valid()) << "shift " << shift;
      ++rejected;
    }
  }
  EXPECT_GT(rejected, 5);
}

TEST(BadInput, MovedLocalizerStillWorks) {
  MarkerLocalizer a = Localizer();
  const MarkerLocalizer b = std::move(a);
  EXPECT_EQ(b.Localize(cv::Mat()).layouts[0].status, PoseStatus::kInvalidImage);
  EXPECT_EQ(b.layouts().size(), 2u);
}

TEST(BadInput, LocalizerRefusesAmbiguousSetup) {
  EXPECT_THROW(MarkerLocalizer(testing::DefaultCamera(), {}), std::invalid_argument);
  EXPECT_THROW(
      MarkerLocalizer(testing::DefaultCamera(), {testing::BaseLayout(), testing::BaseLayout()}),
      std::invalid_argument);
}

}  // namespace
}  // namespace cbfnav::estimation
