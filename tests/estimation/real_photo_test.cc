// A real photograph: OpenCV's ArUco tutorial photo (tests/data/README.md) with the tutorial's
// published calibration, through the same calls the cbfnav-estimate command makes.

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "cbfnav/estimation/marker_localizer.h"
#include "test_scene.h"

namespace cbfnav::estimation {
namespace {

struct RealPhoto {
  cv::Mat image = cv::imread(testing::Config("tests/data/aruco_tutorial_singlemarkers.jpg"),
                             cv::IMREAD_GRAYSCALE);
  CameraModel camera = LoadCameraYaml(
      testing::Config("tests/data/aruco_tutorial_camera_params.yml"), std::array<int, 2>{640, 480});
  MarkerLayout sheet =
      LoadLayoutYaml(testing::Config("tests/data/aruco_tutorial_sheet_layout.yaml"));
};

TEST(RealPhoto, DetectsExactlyTheSixPrintedMarkers) {
  RealPhoto p;
  ASSERT_FALSE(p.image.empty());
  const MarkerDetector detector;
  std::vector<int> ids;
  for (const auto& d : detector.Detect(p.image, "DICT_6X6_250")) ids.push_back(d.id);
  std::sort(ids.begin(), ids.end());
  EXPECT_EQ(ids, (std::vector<int>{23, 40, 62, 98, 124, 203}));
}

// Each marker alone (IPPE_SQUARE + Ceres) fits its corners to a fraction of a pixel, and all six
// agree on the sheet: their z axes are parallel within a few degrees and their distances from
// the camera match the whole-sheet fit.
TEST(RealPhoto, EachMarkerAndTheWholeSheetGiveOneConsistentPose) {
  RealPhoto p;
  PoseOptions loose;
  loose.max_rms_px = 3.0;  // the tutorial calibration is not this photo's camera (see README)
  const MarkerDetector detector;
  const auto detections = detector.Detect(p.image, "DICT_6X6_250");
  const LayoutPoseEstimate sheet = EstimateLayoutPose(detections, p.sheet, p.camera, loose);
  ASSERT_TRUE(sheet.valid()) << ToString(sheet.status);
  // The calibration is not this photo's camera: the whole-sheet fit leaves some corners more
  // than 3 px off, which the refinement drops as outliers (tests/data/README.md).
  EXPECT_GE(sheet.corners_used, 16);
  EXPECT_LT(sheet.rms_refined_px, 2.0);
  // Sheet 0.3 .. 0.7 m away, facing the camera (z into the paper points away from the lens).
  EXPECT_GT(sheet.p_Copt_F.z(), 0.3);
  EXPECT_LT(sheet.p_Copt_F.z(), 0.7);
  const Eigen::Vector3d z_sheet = sheet.q_Copt_F * Eigen::Vector3d::UnitZ();
  EXPECT_GT(z_sheet.z(), 0.5);

  for (const MarkerPlacement& m : p.sheet.markers) {
    MarkerLayout one = p.sheet;
    one.markers = {m};
    const LayoutPoseEstimate e = EstimateLayoutPose(detections, one, p.camera);
    ASSERT_TRUE(e.valid()) << "id " << m.id << ": " << ToString(e.status);
    EXPECT_LT(e.rms_refined_px, 0.5) << "id " << m.id;
    EXPECT_LE(e.rms_refined_px, e.rms_pnp_px + 1e-9) << "id " << m.id;
    const Eigen::Vector3d z_marker = e.q_Copt_F * Eigen::Vector3d::UnitZ();
    EXPECT_LT(std::acos(std::clamp(z_marker.dot(z_sheet), -1.0, 1.0)), testing::Deg(8.0))
        << "id " << m.id;
    const Eigen::Vector3d centre_from_sheet =
        sheet.q_Copt_F * m.T_L_A.translation() + sheet.p_Copt_F;
    const Eigen::Vector3d centre_alone = e.q_Copt_F * m.T_L_A.translation() + e.p_Copt_F;
    EXPECT_LT((centre_alone - centre_from_sheet).norm(), 0.05 * centre_from_sheet.norm())
        << "id " << m.id;
  }
}

}  // namespace
}  // namespace cbfnav::estimation
