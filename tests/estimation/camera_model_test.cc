#include "cbfnav/estimation/camera_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <random>

#include "cbfnav/estimation/config_error.h"
#include "test_scene.h"

namespace cbfnav::estimation {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

// Our templated projection against OpenCV's projectPoints: two independent implementations.
TEST(CameraModel, ProjectionMatchesOpenCvProjectPoints) {
  const CameraModel camera = testing::DefaultCamera();
  const CameraIntrinsics& k = camera.intrinsics();
  const cv::Mat K = (cv::Mat_<double>(3, 3) << k.fx_px, 0, k.cx_px, 0, k.fy_px, k.cy_px, 0, 0, 1);
  const cv::Mat D(1, 5, CV_64F, const_cast<double*>(k.distortion.data()));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> lateral(-0.9, 0.9), depth(0.2, 3.0);
  for (int i = 0; i < 500; ++i) {
    const double z = depth(rng);
    const Eigen::Vector3d p(lateral(rng) * z, 0.6 * lateral(rng) * z, z);
    std::vector<cv::Point2d> uv;
    cv::projectPoints(std::vector<cv::Point3d>{{p.x(), p.y(), p.z()}}, cv::Vec3d(0, 0, 0),
                      cv::Vec3d(0, 0, 0), K, D, uv);
    const auto ours = camera.ProjectUnbounded(p);
    ASSERT_TRUE(ours);
    EXPECT_NEAR(ours->x(), uv[0].x, 1e-9);
    EXPECT_NEAR(ours->y(), uv[0].y, 1e-9);
  }
}

TEST(CameraModel, UnprojectInvertsProjectOverTheWholeImage) {
  const CameraModel camera = testing::DefaultCamera();
  for (double u = 0.0; u <= 639.0; u += 63.9) {
    for (double v = 0.0; v <= 399.0; v += 39.9) {
      const Eigen::Vector3d ray = camera.Unproject({u, v});
      const auto uv = camera.Project(2.0 * ray);
      ASSERT_TRUE(uv);
      EXPECT_NEAR(uv->x(), u, 1e-9);
      EXPECT_NEAR(uv->y(), v, 1e-9);
    }
  }
}

TEST(CameraModel, BehindTheCameraOrOutsideTheImageHasNoPixel) {
  const CameraModel camera = testing::DefaultCamera();
  EXPECT_FALSE(camera.Project({0.0, 0.0, -1.0}));
  EXPECT_FALSE(camera.Project({5.0, 0.0, 1.0}));  // 79 degrees off axis: beyond the 45 half-FOV
  EXPECT_TRUE(camera.Project({0.9, 0.0, 1.0}));
}

TEST(CameraModel, D455DefaultHasTheStatedFieldOfView) {
  for (const CameraModel& camera :
       {CameraModel::D455Default(640, 400), CameraModel::D455Default(1280, 800),
        testing::DefaultCamera()}) {
    EXPECT_NEAR(camera.HorizontalFovRad(), testing::Deg(90.0), testing::Deg(0.1));
    EXPECT_NEAR(camera.VerticalFovRad(), 2.0 * std::atan(0.625), testing::Deg(0.1));  // 64 deg
  }
}

// Down-facing, image top = forward: hand-checkable directions through the mount.
TEST(CameraMount, OpticalAxisIsBodyDownAndImageTopIsForward) {
  const CameraMount mount;
  const Eigen::Matrix3d& R = mount.R_D_Copt;
  EXPECT_TRUE(R.col(2).isApprox(Eigen::Vector3d(0, 0, 1)));   // optical axis = z_D (down)
  EXPECT_TRUE(R.col(0).isApprox(Eigen::Vector3d(0, 1, 0)));   // image right = y_D (right)
  EXPECT_TRUE(R.col(1).isApprox(Eigen::Vector3d(-1, 0, 0)));  // image down = -x_D (aft)
  EXPECT_TRUE(mount.p_D_C.isApprox(Eigen::Vector3d(-0.1, 0.0, 0.1)));
  // A point 1 m below and 0.3 m ahead of the camera appears above the image centre.
  const CameraModel camera = testing::DefaultCamera();
  const Eigen::Vector3d p_D = mount.p_D_C + Eigen::Vector3d(0.3, 0.0, 1.0);
  const auto uv = camera.Project(R.transpose() * (p_D - mount.p_D_C));
  ASSERT_TRUE(uv);
  EXPECT_NEAR(uv->x(), camera.intrinsics().cx_px, 3.0);
  EXPECT_LT(uv->y(), camera.intrinsics().cy_px - 80.0);
}

constexpr const char* kRosYaml = R"(
image_width: 640
image_height: 480
camera_name: test
camera_matrix: {rows: 3, cols: 3, data: [600.5, 0, 320.25, 0, 601.5, 240.75, 0, 0, 1]}
distortion_model: plumb_bob
distortion_coefficients: {rows: 1, cols: 5, data: [0.1, -0.2, 0.001, 0.002, 0.05]}
)";

TEST(CameraYaml, ReadsRosCameraInfoValuesExactly) {
  const CameraModel camera = ParseCameraYaml(kRosYaml, "ros.yaml");
  const CameraIntrinsics& k = camera.intrinsics();
  EXPECT_EQ(k.width_px, 640);
  EXPECT_EQ(k.height_px, 480);
  EXPECT_EQ(k.fx_px, 600.5);
  EXPECT_EQ(k.fy_px, 601.5);
  EXPECT_EQ(k.cx_px, 320.25);
  EXPECT_EQ(k.cy_px, 240.75);
  EXPECT_EQ(k.distortion[4], 0.05);
  EXPECT_TRUE(camera.mount().p_D_C.isApprox(Eigen::Vector3d(-0.1, 0, 0.1)));  // default mount
}

TEST(CameraYaml, ReadsOpenCvFileStorageCalibrationWithImageSizeFallback) {
  const std::string path = testing::Config("tests/data/aruco_tutorial_camera_params.yml");
  EXPECT_THROW(LoadCameraYaml(path), ConfigError);  // no image size in that file
  const CameraModel camera = LoadCameraYaml(path, std::array<int, 2>{640, 480});
  EXPECT_DOUBLE_EQ(camera.intrinsics().fx_px, 628.158);
  EXPECT_DOUBLE_EQ(camera.intrinsics().distortion[1], -0.206384);
}

std::string ErrorOf(const std::string& yaml) {
  return testing::ConfigErrorOf([](const std::string& t) { ParseCameraYaml(t, "bad.yaml"); }, yaml);
}

using testing::Replace;

TEST(CameraYaml, BadValuesNameTheKeyTheValueAndTheRange) {
  EXPECT_THAT(
      ErrorOf(Replace(kRosYaml, "600.5", "-3")),
      AllOf(HasSubstr("bad.yaml"), HasSubstr("(fx)"), HasSubstr("-3"), HasSubstr("[1, 1e5]")));
  EXPECT_THAT(ErrorOf(Replace(kRosYaml, "image_width: 640", "image_width: wide")),
              AllOf(HasSubstr("image_width"), HasSubstr("wide"), HasSubstr("number")));
  EXPECT_THAT(ErrorOf(Replace(kRosYaml, "0.05]", "0.05, 0.3]")),
              AllOf(HasSubstr("distortion_coefficients"), HasSubstr("data has 6 numbers")));
  EXPECT_THAT(ErrorOf(Replace(kRosYaml, "image_height: 480\n", "")), HasSubstr("image_height"));
  EXPECT_THAT(ErrorOf(Replace(kRosYaml, "plumb_bob", "equidistant")),
              AllOf(HasSubstr("distortion_model"), HasSubstr("equidistant")));
  EXPECT_THAT(
      ErrorOf(std::string(kRosYaml) + "mount: {R_D_Copt: [[1, 0, 0], [0, 1, 0], [0, 0, 2]]}"),
      AllOf(HasSubstr("mount.R_D_Copt"), HasSubstr("rotation")));
  EXPECT_THAT(ErrorOf("[1, 2"), HasSubstr("not valid YAML"));
  EXPECT_THAT(ErrorOf("just a string"), HasSubstr("expected a camera calibration map"));
  EXPECT_THROW(LoadCameraYaml("/nonexistent/camera.yaml"), ConfigError);
}

}  // namespace
}  // namespace cbfnav::estimation
