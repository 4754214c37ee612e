// The rectangular field-of-view barrier in the paper's setting 1 (issue 13, docs/rect_fov.md):
// its defaults are the default camera's image and the base array's outer corners, and the
// mission flown with it, with and without the robust margin, lands.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "cbfnav/core/barriers/rect_fov_cbf.h"
#include "cbfnav/core/mission/mission_barriers.h"
#include "cbfnav/sim/mission/marker_visibility.h"
#include "mission_config_error.h"

namespace cbfnav::sim {
namespace {

// The flight landed on the target within 2 cm, and `phase` was flown filtered (the rows were in
// force) for more than a second.
void ExpectLandedFiltering(const MissionResult& result, core::MissionPhase phase) {
  EXPECT_EQ(result.outcome, "landed");
  EXPECT_LT(result.landing_error_m, 0.02);
  int filtered_steps = 0;
  for (const TrajectoryRow& row : result.rows) {
    if (row.phase == phase && row.pose_trusted) ++filtered_steps;
  }
  EXPECT_GT(filtered_steps, 100) << core::ToString(phase);
}

// Setting 1 on `seed` with the mission lines `common`, then with `common` and `added`.
std::pair<MissionResult, MissionResult> FlownWithoutAndWith(const std::string& common,
                                                            const std::string& added,
                                                            std::uint64_t seed) {
  MissionScenario without = Setting1With(common);
  MissionScenario with = Setting1With(common + added);
  without.seed = with.seed = seed;
  return {MissionSimulation(without).Run(), MissionSimulation(with).Run()};
}

// The bounding box of a layout's marker corners in its own frame.
std::pair<Eigen::Vector3d, Eigen::Vector3d> CornerBox(const estimation::MarkerLayout& layout) {
  const std::vector<Eigen::Vector3d> corners =
      MarkerCornersInW(layout, Eigen::Isometry3d::Identity());
  EXPECT_FALSE(corners.empty());
  Eigen::Vector3d lo = corners.at(0), hi = corners.at(0);
  for (const Eigen::Vector3d& c : corners) {
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  }
  return {lo, hi};
}

// The barrier protects exactly the box [lo, hi] (in x and y).
void ExpectRectangleIs(const core::RectFovCbfParams& p, const Eigen::Vector3d& lo,
                       const Eigen::Vector3d& hi) {
  EXPECT_NEAR(p.x_min_m, lo.x(), 1e-9);
  EXPECT_NEAR(p.x_max_m, hi.x(), 1e-9);
  EXPECT_NEAR(p.y_min_m, lo.y(), 1e-9);
  EXPECT_NEAR(p.y_max_m, hi.y(), 1e-9);
}

TEST(RectFovFlight, ItsDefaultsAreTheDefaultCameraAndTheBaseArraysCorners) {
  const MissionScenario s = Setting1With("  ascending_barrier: rect_fov\n");
  const auto barrier = core::MakeAscendingBarrier(s.autopilot.mission);
  const auto& fov = dynamic_cast<const core::RectFovCbf&>(*barrier);
  // The base array's marker corners in W: their bounding box is the protected rectangle.
  const auto [lo, hi] = CornerBox(s.camera.base_layout);
  ExpectRectangleIs(fov.params(), lo, hi);
  EXPECT_NEAR(lo.z(), 0.0, 1e-12);
  EXPECT_NEAR(hi.z(), 0.0, 1e-12);
  // The calibrated camera's half-angles through the principal point: the mount puts the
  // image's width along the body's y (x_Copt = y_D) and its height along x (y_Copt = -x_D).
  const estimation::CameraModel& camera = s.camera.camera;
  ASSERT_TRUE(camera.mount().R_D_Copt.isApprox(
      (Eigen::Matrix3d() << 0, -1, 0, 1, 0, 0, 0, 0, 1).finished()));
  EXPECT_NEAR(fov.params().half_angle_x_rad, camera.VerticalFovRad() / 2.0, 1e-9);
  EXPECT_NEAR(fov.params().half_angle_y_rad, camera.HorizontalFovRad() / 2.0, 1e-9);
  EXPECT_TRUE(fov.params().p_D_C.isApprox(s.autopilot.mission.vcbf.p_D_C));
}

TEST(RectFovFlight, TheDescendingRowsProtectTheTargetMarkersCorners) {
  const MissionScenario s = Setting1With("  descending_fov_rows: true\n");
  const auto barrier = core::MakeDescendingFovBarrier(s.autopilot.mission);
  ASSERT_NE(barrier, nullptr);
  const auto& fov = dynamic_cast<const core::RectFovCbf&>(*barrier);
  const auto [lo, hi] = CornerBox(s.camera.target_layout);
  ExpectRectangleIs(fov.params(), lo, hi);
  EXPECT_EQ(core::MakeDescendingFovBarrier(Setting1With("").autopilot.mission), nullptr);
}

TEST(RectFovFlight, WithTheTargetsRowsBesideTheDcbfItLands) {
  const std::string robust_rect_fov =
      "  ascending_barrier: rect_fov\n  robust_margin: {enabled: true}\n";
  const MissionResult without = MissionSimulation(Setting1With(robust_rect_fov)).Run();
  const MissionScenario s = Setting1With(robust_rect_fov + "  descending_fov_rows: true\n");
  const MissionResult result = MissionSimulation(s).Run();
  ExpectLandedFiltering(result, core::MissionPhase::kApproaching);
  // While landing the rows must not add to the time the target is out of the real image. At
  // the approach's start they cannot help: the tilt swing that takes the marker out there is
  // not in their (non-robust) condition (docs/rect_fov.md, "The approach's start"; in this
  // flight 0.09 s with the rows, 0.03 s without), so approaching is only required to exist.
  ASSERT_TRUE(result.target_markers_out_s.contains("approaching"));
  ASSERT_TRUE(result.target_markers_out_s.contains("landing"));
  ASSERT_TRUE(without.target_markers_out_s.contains("landing"));
  EXPECT_LE(result.target_markers_out_s.at("landing"), without.target_markers_out_s.at("landing"));
}

TEST(RectFovFlight, TheLevelSwitchAndTheTiltPredictionKeepTheTargetInViewWhileApproaching) {
  // Without them the switch takes a target that the braking tilt flatters, and the approach's
  // first acceleration tilts it out of the real image (docs/rect_fov.md, "The approach's start").
  // Setting 1 on eight seeds: measured, 5 of 8 lose the marker without the keys, none with them.
  const std::string robust_rect_fov =
      "  ascending_barrier: rect_fov\n  robust_margin: {enabled: true}\n";
  int lost_before = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const auto [without, with] = FlownWithoutAndWith(robust_rect_fov,
                                                     "  switch_off_axis_from: vertical\n"
                                                     "  tilt_prediction: {enabled: true}\n",
                                                     seed);
    ExpectLandedFiltering(with, core::MissionPhase::kApproaching);
    ASSERT_TRUE(without.target_markers_out_s.contains("approaching")) << "seed " << seed;
    ASSERT_TRUE(with.target_markers_out_s.contains("approaching")) << "seed " << seed;
    lost_before += without.target_markers_out_s.at("approaching") > 0.0;
    EXPECT_EQ(with.target_markers_out_s.at("approaching"), 0.0) << "seed " << seed;
  }
  EXPECT_GE(lost_before, 3);
}

TEST(RectFovFlight, AscendingAlongTheImagesWidthKeepsTheViewsAndShortensTheMission) {
  // Along the image's 45 degree half-width instead of its 32 degree half-height, the base's
  // array recedes and the target comes in with room to spare (docs/rect_fov.md, "Ascending
  // along the image's width"). The rows in the smoothed frame, without the rate term: in
  // setting 1's turbulence the measured rate makes them ask 1-2.6 m/s, 10-25 times the box.
  // Setting 1, seeds 1-4 (ideal sensing): measured, the wide heading's missions 4.8-8.9 s shorter.
  const std::string forward =
      "  ascending_barrier: rect_fov\n  robust_margin: {enabled: true}\n"
      "  ascending_barrier_params: {true_attitude: 0, body_rate: 0}\n";
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const auto [height, width] =
        FlownWithoutAndWith(forward, "  ascending_heading: wide_image_axis\n", seed);
    ExpectLandedFiltering(width, core::MissionPhase::kAscending);
    ASSERT_TRUE(width.base_markers_out_s.contains("ascending")) << "seed " << seed;
    ASSERT_TRUE(width.target_markers_out_s.contains("approaching")) << "seed " << seed;
    EXPECT_EQ(width.base_markers_out_s.at("ascending"), 0.0) << "seed " << seed;
    EXPECT_EQ(width.target_markers_out_s.at("approaching"), 0.0) << "seed " << seed;
    EXPECT_LT(width.mission_time_s, height.mission_time_s - 2.0) << "seed " << seed;
  }
}

class RectFovSetting1 : public ::testing::TestWithParam<bool> {};

TEST_P(RectFovSetting1, LandsWithTheBaseArrayInViewWhileAscending) {
  const bool robust = GetParam();
  const MissionScenario s = Setting1With(std::string("  ascending_barrier: rect_fov\n") +
                                         (robust ? "  robust_margin: {enabled: true}\n" : ""));
  const MissionResult result = MissionSimulation(s).Run();
  ExpectLandedFiltering(result, core::MissionPhase::kAscending);
  ASSERT_TRUE(result.min_h_v.contains("ascending"));
  ASSERT_TRUE(result.base_markers_out_s.contains("ascending"));
  if (robust) {
    // The true value (m inside the nearest edge plane) while ascending, and the real camera's
    // view of the array's marker corners: the robust margin keeps them in (docs/rect_fov.md;
    // without it the tilt takes them out, as it does the cone's, and only the landing is asked).
    EXPECT_GT(result.min_h_v.at("ascending"), -0.02);
    EXPECT_LT(result.base_markers_out_s.at("ascending"), 0.1);
  }
}

INSTANTIATE_TEST_SUITE_P(WithAndWithoutTheRobustMargin, RectFovSetting1, ::testing::Bool());

}  // namespace
}  // namespace cbfnav::sim
