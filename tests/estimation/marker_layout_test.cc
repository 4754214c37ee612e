#include "cbfnav/estimation/marker_layout.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cbfnav/estimation/config_error.h"
#include "test_scene.h"

namespace cbfnav::estimation {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

// Hand computation for the base array (configs/layouts/base_array.yaml): p_W = R_L_W^T (p_L -
// p_L_W) with p_L_W = (0.23, 0.33, 0) and R_L_W = [[0,-1,0],[1,0,0],[0,0,1]], so
// p_W = (y_L - 0.33, 0.23 - x_L, 0).
TEST(BaseArrayLayout, MarkerCentresAndCornersInWByHand) {
  const MarkerLayout base = testing::BaseLayout();
  ASSERT_EQ(base.markers.size(), 9u);
  EXPECT_EQ(base.frame, "W");
  // Centre marker 4 at L (0.23, 0.23): W (-0.10, 0, 0), 10 cm behind W's origin.
  EXPECT_TRUE(
      base.T_F_A(*base.Find(4)).translation().isApprox(Eigen::Vector3d(-0.10, 0.0, 0.0), 1e-12));
  // Marker 0 at L (0.065, 0.065): W (-0.265, 0.165, 0).
  EXPECT_TRUE(
      base.T_F_A(*base.Find(0)).translation().isApprox(Eigen::Vector3d(-0.265, 0.165, 0.0), 1e-12));
  // Marker 0's printed top-left corner is the array's corner L (0, 0): W (-0.33, 0.23, 0).
  EXPECT_TRUE(base.CornersInF(*base.Find(0))[0].isApprox(Eigen::Vector3d(-0.33, 0.23, 0.0), 1e-12));
  // Its top-right corner is 0.13 m along x_L = -y_W.
  EXPECT_TRUE(base.CornersInF(*base.Find(0))[1].isApprox(Eigen::Vector3d(-0.33, 0.10, 0.0), 1e-12));
  EXPECT_TRUE(base.IsFlat());
}

// The OpenCV marker frame M has z out of the marker: for a marker lying face up on a z-down
// robot that is up, -z_W; its y (printed top) is -y_A.
TEST(MarkerFrames, OpenCvMarkerFrameIsTheProjectFrameFlipped) {
  const MarkerLayout base = testing::BaseLayout();
  const Eigen::Matrix3d R_W_M = base.T_F_A(*base.Find(0)).linear() * R_A_M();
  EXPECT_TRUE(R_W_M.col(2).isApprox(Eigen::Vector3d(0, 0, -1)));
  EXPECT_TRUE(R_W_M.col(0).isApprox(Eigen::Vector3d(0, -1, 0)));  // x_M = x_A = x_L = -y_W
  EXPECT_NEAR(R_A_M().determinant(), 1.0, 1e-15);
  // Corner 0 in M is OpenCV's IPPE_SQUARE corner 0: (-s/2, +s/2, 0).
  const Eigen::Vector3d c0_M = R_A_M().transpose() * MarkerCornerInA(0, 0.13);
  EXPECT_TRUE(c0_M.isApprox(Eigen::Vector3d(-0.065, 0.065, 0.0)));
}

// Target: p_T = R_L_T^T (p_L - p_L_T), p_L_T = (0.06, -0.07, 0), R_L_T = [[0,1,0],[-1,0,0],[0,0,1]]
// so the marker centre (p_L = 0) is at p_T = (-0.07, -0.06, 0).
TEST(TargetLayout, MarkerCentreInTByHand) {
  const MarkerLayout target = testing::TargetLayout();
  ASSERT_EQ(target.markers.size(), 1u);
  EXPECT_EQ(target.dictionary, "DICT_4X4_250");
  EXPECT_TRUE(target.T_F_A(target.markers[0])
                  .translation()
                  .isApprox(Eigen::Vector3d(-0.07, -0.06, 0.0), 1e-12));
}

constexpr const char* kLayout = R"(
name: pad
frame: T
dictionary: DICT_4X4_250
marker_size_m: 0.1
markers:
  - {id: 3, p_L_A_m: [0, 0, 0]}
  - {id: 7, p_L_A_m: [0.2, 0, 0], yaw_deg: 90}
)";

std::string ErrorOf(const std::string& yaml) {
  return testing::ConfigErrorOf([](const std::string& t) { ParseLayoutYaml(t, "pad.yaml"); }, yaml);
}

using testing::Replace;

TEST(LayoutYaml, YawTurnsTheMarkerAboutZ) {
  const MarkerLayout layout = ParseLayoutYaml(kLayout, "pad.yaml");
  // yaw 90: the printed top edge (x_A) runs along +y_L; corner 1 - corner 0 = +0.1 y_L.
  const auto c = layout.CornersInF(*layout.Find(7));
  EXPECT_TRUE((c[1] - c[0]).isApprox(Eigen::Vector3d(0.0, 0.1, 0.0), 1e-12));
}

TEST(LayoutYaml, BadLayoutsNameTheKeyAndTheValue) {
  EXPECT_THAT(ErrorOf(Replace(kLayout, "DICT_4X4_250", "DICT_9X9_1")),
              AllOf(HasSubstr("pad.yaml: dictionary"), HasSubstr("DICT_9X9_1")));
  EXPECT_THAT(ErrorOf(Replace(kLayout, "id: 7", "id: 250")),
              AllOf(HasSubstr("markers[1].id"), HasSubstr("250"), HasSubstr("[0, 249]")));
  EXPECT_THAT(ErrorOf(Replace(kLayout, "id: 7", "id: 3")), HasSubstr("duplicate"));
  EXPECT_THAT(ErrorOf(Replace(kLayout, "[0.2, 0, 0]", "[0.05, 0, 0]")), HasSubstr("overlap"));
  EXPECT_THAT(ErrorOf(Replace(kLayout, "marker_size_m: 0.1", "marker_size_m: -1")),
              AllOf(HasSubstr("marker_size_m"), HasSubstr("-1")));
  EXPECT_THAT(ErrorOf(Replace(kLayout, "[0.2, 0, 0]", "[0.2, 0]")),
              AllOf(HasSubstr("markers[1].p_L_A_m"), HasSubstr("expected 3")));
  EXPECT_THAT(ErrorOf(Replace(kLayout, "frame: T\n", "")), HasSubstr("frame: missing"));
  EXPECT_THAT(ErrorOf(Replace(kLayout, "yaw_deg: 90", "R_L_A: [1, 0, 0, 0, 1, 0, 0, 0, -1]")),
              HasSubstr("R_L_A"));
}

}  // namespace
}  // namespace cbfnav::estimation
