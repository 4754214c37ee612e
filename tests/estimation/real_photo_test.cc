// A real photograph: OpenCV's ArUco tutorial photo (tests/data/README.md) with the tutorial's
// published calibration, through the same calls the cbfnav-estimate command makes.

#include <gtest/gtest.h>

#include <numeric>
#include <opencv2/imgcodecs.hpp>
#include <set>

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

// OpenCV's ChArUco tutorial photo with its published calibration: every one of the board's 17
// markers, and one pose of the board through all 68 corners, with its corners fitted more
// tightly than OpenCV's unrefined ones fit the same pose.
TEST(RealPhoto, ChArUcoBoardGivesAllMarkersAndASubPixelFit) {
  const cv::Mat image =
      cv::imread(testing::Config("tests/data/charuco_tutorial_original.jpg"), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(image.empty());
  const CameraModel camera = LoadCameraYaml(testing::Config("tests/data/charuco_tutorial_camera.yml"));
  const MarkerLayout board =
      LoadLayoutYaml(testing::Config("tests/data/charuco_tutorial_board_layout.yaml"));
  const auto ours = MarkerDetector().Detect(image, board.dictionary);
  std::vector<int> ids;
  for (const auto& d : ours) ids.push_back(d.id);
  std::sort(ids.begin(), ids.end());
  std::vector<int> all(17);
  std::iota(all.begin(), all.end(), 0);
  EXPECT_EQ(ids, all);
  const LayoutPoseEstimate e = EstimateLayoutPose(ours, board, camera);
  ASSERT_TRUE(e.valid()) << ToString(e.status);
  EXPECT_EQ(e.corners_used, 68);
  EXPECT_EQ(e.corners_rejected, 0);
  EXPECT_LT(e.rms_refined_px, 0.6);
  // OpenCV's stock corners (no refinement) fit the same board worse.
  const auto stock = MarkerDetector(DetectorOptions::OpenCvDefaults()).Detect(image, board.dictionary);
  const LayoutPoseEstimate s = EstimateLayoutPose(stock, board, camera);
  ASSERT_TRUE(s.valid());
  EXPECT_GT(s.rms_refined_px, 1.5 * e.rms_refined_px);
  // About 0.3-0.5 m from the camera (0.2 x 0.28 m board filling most of a 54 degree view).
  EXPECT_GT(e.p_Copt_F.z(), 0.2);
  EXPECT_LT(e.p_Copt_F.z(), 0.6);
}

// The tutorial's annotated copies (OpenCV's drawings burnt into the photo): cbfnav finds at least
// the markers stock detectMarkers finds, and nothing that is not on the board.
TEST(RealPhoto, AnnotatedChArUcoPhotosGiveAtLeastOpenCvsMarkersAndNoFalseOnes) {
  for (const char* name : {"charuco_tutorial_occlusion_annotated.jpg",
                           "charuco_tutorial_axis_annotated.jpg",
                           "charuco_tutorial_corners_annotated.jpg"}) {
    const cv::Mat image =
        cv::imread(testing::Config(std::string("tests/data/") + name), cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(image.empty()) << name;
    std::set<int> ours, stock;
    for (const auto& d : MarkerDetector().Detect(image, "DICT_6X6_250")) ours.insert(d.id);
    for (const auto& d :
         MarkerDetector(DetectorOptions::OpenCvDefaults()).Detect(image, "DICT_6X6_250")) {
      stock.insert(d.id);
    }
    EXPECT_TRUE(std::includes(ours.begin(), ours.end(), stock.begin(), stock.end())) << name;
    EXPECT_GE(ours.size(), 3u) << name;
    for (int id : ours) EXPECT_LT(id, 17) << name;
  }
}

}  // namespace
}  // namespace cbfnav::estimation
