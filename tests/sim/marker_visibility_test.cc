// Whether markers are in the real camera's image (MissionResult::base_markers_out_s): the
// projection convention checked by hand, and what a flown mission records.
#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "cbfnav/core/barriers/rect_fov_cbf.h"
#include "cbfnav/sim/mission/marker_visibility.h"
#include "cbfnav/sim/mission/mission_config.h"
#include "cbfnav/sim/mission/mission_simulation.h"

namespace cbfnav::sim {
namespace {

// The default intrinsics without distortion (640 x 400 px, f = 320 px, principal point at the
// centre 319.5, 199.5) and the paper's mount: p_D^C = (-0.1, 0, 0.1) m, looking down with the
// image's top edge forward (x_Copt = y_D, y_Copt = -x_D, z_Copt = z_D).
estimation::CameraModel PinholeCamera() { return {estimation::CameraIntrinsics{}, {}}; }

// The drone 1 m above W's origin (z-down: z_W = -1), level, turned by `yaw_rad` about z_W.
Eigen::Isometry3d Hover(double yaw_rad = 0.0) {
  Eigen::Isometry3d T_W_D = Eigen::Isometry3d::Identity();
  T_W_D.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T_W_D.translation() = Eigen::Vector3d(0.0, 0.0, -1.0);
  return T_W_D;
}

bool InImage(const Eigen::Vector3d& p_W, double yaw_rad = 0.0) {
  return AllInImage(PinholeCamera(), Hover(yaw_rad), {p_W});
}

TEST(AllInImageTest, TheImageEdgesWhereTheyAreByHand) {
  // A point (x, y, 0) on the base's plane is (x + 0.1, y, 0.9) from the camera in D, so
  // (y, -(x + 0.1), 0.9) in Copt, at pixel u = 320 y / 0.9 + 319.5, v = -320 (x + 0.1) / 0.9
  // + 199.5. The image spans [-0.5, 639.5] x [-0.5, 399.5]:
  // forward (top edge, v = -0.5): x = 0.9 * 200 / 320 - 0.1 = 0.4625 m;
  EXPECT_TRUE(InImage({0.46, 0.0, 0.0}));
  EXPECT_FALSE(InImage({0.47, 0.0, 0.0}));
  // aft (bottom edge, v = 399.5): x = -0.5625 - 0.1 = -0.6625 m;
  EXPECT_TRUE(InImage({-0.66, 0.0, 0.0}));
  EXPECT_FALSE(InImage({-0.67, 0.0, 0.0}));
  // to the right (u = 639.5) and left (u = -0.5): |y| = 0.9 * 320 / 320 = 0.9 m.
  EXPECT_TRUE(InImage({0.0, 0.89, 0.0}));
  EXPECT_FALSE(InImage({0.0, 0.91, 0.0}));
  EXPECT_TRUE(InImage({0.0, -0.89, 0.0}));
  EXPECT_FALSE(InImage({0.0, -0.91, 0.0}));
}

TEST(AllInImageTest, ThePoseTurnsTheFootprintAndAPointAboveIsBehind) {
  // Turned by +90 degrees (body x along y_W), forward is +y_W: the top edge is at y = 0.4625 m.
  const double quarter = std::numbers::pi / 2.0;
  EXPECT_TRUE(InImage({0.0, 0.46, 0.0}, quarter));
  EXPECT_FALSE(InImage({0.0, 0.47, 0.0}, quarter));
  EXPECT_TRUE(InImage({0.85, 0.0, 0.0}, quarter));  // now across the long side
  // A point 0.5 m above the drone is behind the down-looking camera.
  EXPECT_FALSE(InImage({0.0, 0.0, -1.5}));
  // Every point must be in: one out is enough.
  EXPECT_FALSE(AllInImage(PinholeCamera(), Hover(), {{0.0, 0.0, 0.0}, {0.47, 0.0, 0.0}}));
  EXPECT_TRUE(AllInImage(PinholeCamera(), Hover(), {}));
}

TEST(MarkerVisibilityTest, CornersOfTheLayoutsWhereTheWorldPutsThem) {
  const MissionScenario s = LoadMissionScenario(std::string(CBFNAV_SOURCE_DIR) +
                                                "/configs/setting1.yaml");
  const World world(s.sim.world);
  // The target's one 13 cm marker: its four corners 0.13 m apart around T's marker position.
  Eigen::Isometry3d T_W_T = Eigen::Isometry3d::Identity();
  T_W_T.linear() = world.R_W_T();
  T_W_T.translation() = world.p_W_T();
  const std::vector<Eigen::Vector3d> target = MarkerCornersInW(s.camera.target_layout, T_W_T);
  ASSERT_EQ(target.size(), 4u);
  EXPECT_NEAR((target[0] - target[1]).norm(), 0.13, 1e-12);
  EXPECT_NEAR((target[0] - target[2]).norm(), 0.13 * std::sqrt(2.0), 1e-12);
  EXPECT_EQ(MarkerCornersInW(s.camera.base_layout, Eigen::Isometry3d::Identity()).size(),
            4 * s.camera.base_layout.markers.size());

  // 1 m above the target, level: its marker in view, the base (about 1.1 m behind) not whole.
  const MarkerVisibility visibility(PinholeCamera(), s.camera.base_layout, s.camera.target_layout,
                                    world);
  Eigen::Isometry3d T_W_D = Eigen::Isometry3d::Identity();
  T_W_D.translation() = world.p_W_T() + Eigen::Vector3d(0.0, 0.0, -1.0);
  EXPECT_TRUE(visibility.TargetInImage(T_W_D));
  EXPECT_FALSE(visibility.BaseInImage(T_W_D));
  T_W_D.translation() = Eigen::Vector3d(0.0, 0.0, -1.5);  // 1.5 m above the base
  EXPECT_TRUE(visibility.BaseInImage(T_W_D));
}

TEST(MarkerVisibilityTest, TheBaseArraysOuterCornersAreTheRectangleRectFovProtects) {
  // The rectangle bounding the base array's marker corners is the one RectFovCbfParams
  // protects by default, corner for corner in its row order.
  const MissionScenario s = LoadMissionScenario(std::string(CBFNAV_SOURCE_DIR) +
                                                "/configs/setting1.yaml");
  const std::vector<Eigen::Vector3d> outer =
      OuterCornersInW(s.camera.base_layout, Eigen::Isometry3d::Identity());
  const core::RectFovCbf rect_fov;
  ASSERT_EQ(outer.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR((outer[k] - rect_fov.corners_F()[k]).norm(), 0.0, 1e-9) << "corner " << k;
  }
  // Every marker corner lies in that rectangle.
  for (const Eigen::Vector3d& p : MarkerCornersInW(s.camera.base_layout,
                                                   Eigen::Isometry3d::Identity())) {
    EXPECT_GE(p.x(), outer[0].x() - 1e-12);
    EXPECT_LE(p.x(), outer[3].x() + 1e-12);
    EXPECT_GE(p.y(), outer[0].y() - 1e-12);
    EXPECT_LE(p.y(), outer[3].y() + 1e-12);
  }
  EXPECT_TRUE(OuterCornersInW(estimation::MarkerLayout{}, Eigen::Isometry3d::Identity()).empty());
}

TEST(MarkerVisibilityTest, TheOuterCornersImageWhereTheyAreByHand) {
  const MissionScenario s = LoadMissionScenario(std::string(CBFNAV_SOURCE_DIR) +
                                                "/configs/setting1.yaml");
  const World world(s.sim.world);
  const MarkerVisibility visibility(PinholeCamera(), s.camera.base_layout, s.camera.target_layout,
                                    world);
  // 1 m above the base, level, yaw 0: the corner (x, y, 0) images at u = 320 y / 0.9 + 319.5,
  // v = -320 (x + 0.1) / 0.9 + 199.5 (TheImageEdgesWhereTheyAreByHand). The first corner,
  // (-0.33, -0.23): u = 237.72, v = 275.94; the last, (0.13, 0.23): u = 401.28, v = 117.72.
  const ImageCorners uv = visibility.BaseOuterCornersPx(Hover());
  EXPECT_NEAR(uv[0].x(), 320.0 * -0.23 / 0.9 + 319.5, 1e-9);
  EXPECT_NEAR(uv[0].y(), -320.0 * (-0.33 + 0.1) / 0.9 + 199.5, 1e-9);
  EXPECT_NEAR(uv[3].x(), 320.0 * 0.23 / 0.9 + 319.5, 1e-9);
  EXPECT_NEAR(uv[3].y(), -320.0 * (0.13 + 0.1) / 0.9 + 199.5, 1e-9);
  // Not clipped to the image: 0.3 m above the base, the aft corners image below its bottom
  // edge (v = -320 (-0.33 + 0.1) / 0.2 + 199.5 = 567.5 px, the image ends at 399.5).
  Eigen::Isometry3d low = Hover();
  low.translation().z() = -0.3;
  EXPECT_NEAR(visibility.BaseOuterCornersPx(low)[0].y(), 567.5, 1e-9);
  // Far out (more than half an image past the border) and behind the camera: NaN.
  Eigen::Isometry3d lower = Hover();
  lower.translation().z() = -0.15;  // v = -320 (-0.23) / 0.05 + 199.5 = 1671.5 px: far out
  EXPECT_TRUE(std::isnan(visibility.BaseOuterCornersPx(lower)[0].y()));
  Eigen::Isometry3d below = Hover();
  below.translation().z() = 0.5;  // under the base's plane: everything is behind the camera
  for (const Eigen::Vector2d& p : visibility.BaseOuterCornersPx(below)) {
    EXPECT_TRUE(std::isnan(p.x()) && std::isnan(p.y()));
  }
}

TEST(MarkerVisibilityTest, AFlownMissionRecordsItsMarkersAndItsHighestAltitude) {
  MissionScenario s = LoadMissionScenario(std::string(CBFNAV_SOURCE_DIR) +
                                          "/configs/setting1.yaml");
  s.sensing = Sensing::kIdeal;
  const MissionResult r = MissionSimulation(s).Run();
  ASSERT_EQ(r.outcome, "landed");
  // The highest true altitude is taken every plant step: at least every logged row's, and the
  // rows (every position step) miss at most a few millimetres of it.
  double highest_row = -1e9;
  for (const TrajectoryRow& row : r.rows) highest_row = std::max(highest_row, -row.p_W_D_true.z());
  EXPECT_GE(r.max_altitude_m, highest_row);
  EXPECT_LT(r.max_altitude_m - highest_row, 0.005);
  EXPECT_LT(r.max_altitude_m, s.autopilot.mission.max_altitude_m);
  // One entry per phase entered, never longer than the phase; the target's only while it is
  // flown on. Resting on the base at the start, the camera sees only part of the 3 x 3 array.
  for (const auto& [phase, out_s] : r.base_markers_out_s) {
    ASSERT_TRUE(r.phase_time_s.count(phase)) << phase;
    EXPECT_GE(out_s, 0.0) << phase;
    EXPECT_LE(out_s, r.phase_time_s.at(phase) + 1e-9) << phase;
  }
  EXPECT_GT(r.base_markers_out_s.at("takeoff"), 0.0);
  EXPECT_EQ(r.base_markers_out_s.size(), r.phase_time_s.size());
  EXPECT_EQ(r.target_markers_out_s.count("takeoff"), 0u);
  EXPECT_LE(r.target_markers_out_s.at("landing"), r.phase_time_s.at("landing"));
  // Every row carries where its phase's protected layout images: the base's array while
  // ascending, the target's marker while landing (whose 13 cm marker, seen from above, spans
  // at least 20 px), nothing once landed.
  int ascending = 0, landing = 0, landed = 0;
  for (const TrajectoryRow& row : r.rows) {
    const ImageCorners& uv = row.protected_corners_px;
    const bool finite = std::all_of(uv.begin(), uv.end(), [](const Eigen::Vector2d& p) {
      return p.allFinite();
    });
    if (row.phase == core::MissionPhase::kAscending) ascending += finite;
    if (row.phase == core::MissionPhase::kLanding) {
      landing += finite;
      EXPECT_GT((uv[3] - uv[0]).norm(), 20.0) << "t = " << row.t_s;
    }
    if (row.phase == core::MissionPhase::kLanded) landed += uv[0].array().isNaN().all();
  }
  EXPECT_GT(ascending, 100);
  EXPECT_GT(landing, 100);
  EXPECT_GT(landed, 10);
}

}  // namespace
}  // namespace cbfnav::sim
