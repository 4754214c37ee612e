// The renderer against its own earlier output: tests/data/renderer_reference/*.png were rendered
// (read noise off) by the renderer of commit 2836163, before it was made three times faster
// (issue 15). The same views must give the same images to within the read noise, and the same
// detected corners.

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "cbfnav/estimation/marker_detector.h"
#include "cbfnav/sim/camera/marker_scene_renderer.h"
#include "test_scene.h"

namespace cbfnav::estimation {
namespace {

using testing::Config;

// The views of the reference files, in order (camera pose as body pose, z-down).
Eigen::Isometry3d ReferenceView(int k) {
  struct V {
    double x, y, h, yaw, tilt, axis;
  };
  constexpr V kViews[] = {{-0.1, 0, 1.1, 0, 0, 0},        {0.2, -0.1, 2.1, 0.6, 0.25, 0.3},
                          {1.05, -0.06, 0.6, 1.5, 0.05, 1.0}, {0.6, 0.0, 1.6, -0.4, 0.3, 2.0},
                          {0.3, 0.3, 0.45, 2.5, 0.15, -1.0}};
  const V& v = kViews[k];
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d axis(std::cos(v.axis), std::sin(v.axis), 0);
  T.linear() = (Eigen::AngleAxisd(v.tilt, axis) * Eigen::AngleAxisd(v.yaw, Eigen::Vector3d::UnitZ()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(v.x, v.y, -v.h);
  return T;
}

struct Case {
  int view;
  const char* camera;
  const char* file;
};

class RendererReference : public ::testing::TestWithParam<Case> {};

TEST_P(RendererReference, SameImageWithinTheReadNoiseAndSameCorners) {
  const Case c = GetParam();
  const cv::Mat reference = cv::imread(Config(std::string("tests/data/renderer_reference/") + c.file),
                                       cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(reference.empty()) << c.file;
  sim::CameraRenderOptions options;
  options.noise_sigma_dn = 0.0;
  sim::MarkerSceneRenderer renderer(
      LoadCameraYaml(Config(c.camera)),
      {{testing::BaseLayout(), Eigen::Isometry3d::Identity()}, {testing::TargetLayout(), testing::T_W_T1()}},
      options);
  sim::RenderEffects effects;
  if (c.view == 3) {  // the motion-blurred view
    Eigen::Isometry3d start = ReferenceView(3);
    start.translation() += Eigen::Vector3d(0.02, 0.01, 0.0);
    effects.T_W_D_exposure_start = start;
  }
  const cv::Mat image = renderer.Render(ReferenceView(c.view), effects);
  ASSERT_EQ(image.size(), reference.size());

  cv::Mat diff;
  cv::absdiff(image, reference, diff);
  const double mean_dn = cv::mean(diff)[0];
  const double beyond_2dn = cv::countNonZero(diff > 2) / static_cast<double>(diff.total());
  // The read noise is 2 DN (1 sigma): the new image is the old one to well within it.
  EXPECT_LT(mean_dn, 0.25) << c.file;
  EXPECT_LT(beyond_2dn, 0.002) << c.file;

  const MarkerDetector detector;
  const std::vector<std::string> dictionaries = {"DICT_6X6_250", "DICT_4X4_250"};
  const auto old_markers = detector.Detect(reference, dictionaries);
  const auto new_markers = detector.Detect(image, dictionaries);
  ASSERT_EQ(old_markers.size(), new_markers.size()) << c.file;
  double sq = 0.0;
  for (std::size_t i = 0; i < old_markers.size(); ++i) {
    ASSERT_EQ(old_markers[i].id, new_markers[i].id);
    for (int k = 0; k < 4; ++k) {
      sq += (old_markers[i].corners_px[k] - new_markers[i].corners_px[k]).squaredNorm();
    }
  }
  if (!old_markers.empty()) {
    EXPECT_LT(std::sqrt(sq / (4.0 * old_markers.size())), 0.02) << c.file;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Views, RendererReference,
    ::testing::Values(Case{0, "configs/camera/d455_640x400.yaml", "view0_640x400.png"},
                      Case{1, "configs/camera/d455_640x400.yaml", "view1_640x400.png"},
                      Case{2, "configs/camera/d455_640x400.yaml", "view2_640x400.png"},
                      Case{3, "configs/camera/d455_640x400.yaml", "view3_640x400.png"},
                      Case{4, "configs/camera/d455_640x400.yaml", "view4_640x400.png"},
                      Case{0, "configs/camera/d455_1280x800.yaml", "view0_1280x800.png"}));

}  // namespace
}  // namespace cbfnav::estimation
