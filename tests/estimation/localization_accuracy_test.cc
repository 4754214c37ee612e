// Rendered images -> MarkerLocalizer -> pose error against truth, at many seeded poses
// (altitudes 0.35 to 2.5 m, tilts up to 20 degrees, layouts partly out of view), with the
// bound asserted per distance, the detection range, and the hand-checkable straight-down case.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <random>

#include "cbfnav/estimation/marker_localizer.h"
#include "cbfnav/sim/camera/marker_scene_renderer.h"
#include "test_scene.h"

namespace cbfnav::estimation {
namespace {

using sim::MarkerSceneRenderer;
using testing::BodyPoseWithCameraAt;
using testing::Deg;

struct Scene {
  CameraModel camera = testing::DefaultCamera();
  MarkerLayout base = testing::BaseLayout();
  MarkerLayout target = testing::TargetLayout();
  Eigen::Isometry3d T_W_T = testing::T_W_T1();
  MarkerSceneRenderer renderer{camera, {{base, Eigen::Isometry3d::Identity()}, {target, T_W_T}}};
  MarkerLocalizer localizer{camera, {base, target}};
};

// Rendered hand check: camera 1 m straight above W's origin, level, facing x_W, so
// p_D_W = (-0.1, 0, 1.1) (see LayoutPose.CameraStraightAboveTheBaseAtOneMetre).
TEST(Localization, RenderedStraightDownViewGivesTheHandComputedPose) {
  Scene s;
  const Eigen::Isometry3d T_W_D = BodyPoseWithCameraAt({0.0, 0.0, -1.0}, 0.0);
  const frames::RelativePoseMeasurement m = s.localizer.Measure(s.renderer.Render(T_W_D), 12.5);
  EXPECT_EQ(m.stamp_s, 12.5);
  ASSERT_TRUE(m.base.valid);
  EXPECT_LT((m.base.p_D_F - Eigen::Vector3d(-0.1, 0.0, 1.1)).norm(), 0.5e-3);
  EXPECT_LT(m.base.q_D_F.angularDistance(Eigen::Quaterniond::Identity()), Deg(0.2));
  EXPECT_FALSE(m.target.valid);  // 1.2 m away at the image's edge: not in view
}

// Bounds per distance (camera to the markers used), mm, on the median and on the 90th
// percentile, with ~2-3x margin over what this 640x400 camera gives with 2 DN noise, 0.5 px
// blur and tilted, partly visible views (docs/estimation.md has the measured table). They hold
// the targets: the array ~1 mm up to 1 m and 5 mm at 2 m, one marker ~5 mm at 0.5 m
// and 1 % of range at 1 m.
struct Bound {
  double max_range_m, median_mm, p90_mm;
};
constexpr Bound kArrayBounds[] = {
    {0.75, 0.3, 0.6}, {1.25, 0.4, 1.0}, {1.75, 0.6, 2.0}, {2.25, 1.5, 3.0}, {3.2, 4.0, 8.0}};
constexpr Bound kMarkerBounds[] = {
    {0.75, 0.6, 2.0}, {1.25, 1.0, 5.0}, {1.75, 1.5, 6.0}, {2.25, 3.0, 15.0}, {3.2, 10.0, 25.0}};

double Percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * v.size()))];
}

TEST(Localization, PositionErrorAgainstTruthIsWithinTheBoundPerDistance) {
  Scene s;
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::map<std::pair<int, int>, std::vector<double>> errors_mm;  // (layout, bin) -> errors
  int partial_array_views = 0, samples = 0;
  for (int i = 0; i < 240; ++i) {
    const int aim = i % 2;  // 0: the base array, 1: the target marker
    const Eigen::Isometry3d T_W_F = aim == 0 ? Eigen::Isometry3d::Identity() : s.T_W_T;
    const Eigen::Vector3d centre =
        aim == 0 ? Eigen::Vector3d(-0.1, 0.0, 0.0)
                 : Eigen::Vector3d(T_W_F * Eigen::Vector3d(-0.07, -0.06, 0.0));
    const double h = 0.35 + 2.15 * (0.5 + 0.5 * u(rng));
    // Lateral offsets up to 0.4 h: the array is often cut by the image border.
    const Eigen::Isometry3d T_W_D =
        BodyPoseWithCameraAt(centre + Eigen::Vector3d(0.4 * h * u(rng), 0.4 * h * u(rng), -h),
                             Deg(180) * u(rng), Deg(20) * std::abs(u(rng)), Deg(180) * u(rng));
    const LocalizationFrame frame = s.localizer.Localize(s.renderer.Render(T_W_D));
    ++samples;
    for (int l = 0; l < 2; ++l) {
      const LayoutPoseEstimate& e = frame.layouts[l];
      const Eigen::Isometry3d T_W_L = l == 0 ? Eigen::Isometry3d::Identity() : s.T_W_T;
      const Eigen::Isometry3d T_D_L = T_W_D.inverse() * T_W_L;
      if (!e.valid()) {
        EXPECT_NE(e.status, PoseStatus::kReprojectionTooLarge) << "sample " << i;
        continue;
      }
      EXPECT_LE(e.rms_refined_px, e.rms_pnp_px + 1e-9);
      if (l == 0 && e.markers.size() < 9) ++partial_array_views;
      // Distance from the camera to the centroid of the markers used.
      const MarkerLayout& layout = l == 0 ? s.base : s.target;
      Eigen::Vector3d centroid_F = Eigen::Vector3d::Zero();
      for (const auto& m : e.markers) centroid_F += layout.T_F_A(*layout.Find(m.id)).translation();
      centroid_F /= static_cast<double>(e.markers.size());
      const Eigen::Vector3d p_C = s.camera.mount().T_D_Copt().inverse() * (T_D_L * centroid_F);
      const double range = p_C.norm();
      const Bound* bounds = l == 0 ? kArrayBounds : kMarkerBounds;
      int bin = 0;
      while (bin < 4 && range > bounds[bin].max_range_m) ++bin;
      errors_mm[{l, bin}].push_back(1e3 * (e.p_D_F - T_D_L.translation()).norm());
    }
  }
  EXPECT_GT(partial_array_views, 10);
  for (const auto& [key, errors] : errors_mm) {
    const Bound& b = (key.first == 0 ? kArrayBounds : kMarkerBounds)[key.second];
    const double median = Percentile(errors, 0.5), p90 = Percentile(errors, 0.9);
    std::printf("%s range <= %.2f m: n %3zu median %6.2f mm p90 %6.2f mm max %7.2f mm\n",
                key.first == 0 ? "array " : "marker", b.max_range_m, errors.size(), median, p90,
                Percentile(errors, 1.0));
    if (errors.size() < 5) continue;
    EXPECT_LT(median, b.median_mm)
        << (key.first == 0 ? "array" : "marker") << " bin " << key.second;
    EXPECT_LT(p90, b.p90_mm) << (key.first == 0 ? "array" : "marker") << " bin " << key.second;
  }
  EXPECT_EQ(samples, 240);
}

// The paper found its target marker reliable from 0.35 to 1.75 m altitude (its K3 values).
// Geometry of its landing phase: the body straight above T's origin with its yaw aligned to T's
// (within 5 degrees), altitude = the body's height above the target's top surface (-z_T^D, as
// in the DCBF). "Reliable" = a valid pose within 2 % of the range in at least 4 of 5 noisy
// frames, each jittered by 1 cm and 5 degrees.
TEST(Localization, TargetDetectionRangeCoversThePapersRange) {
  Scene s;
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double yaw_T = std::atan2(s.T_W_T.linear()(1, 0), s.T_W_T.linear()(0, 0));
  // Frames (of 5) with a valid pose, and with one within 2 % of the altitude.
  auto count = [&](double altitude_m) {
    std::pair<int, int> valid_accurate{0, 0};
    for (int k = 0; k < 5; ++k) {
      Eigen::Isometry3d T_W_D = Eigen::Isometry3d::Identity();
      T_W_D.linear() =
          Eigen::AngleAxisd(yaw_T + Deg(5) * u(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
      T_W_D.translation() = s.T_W_T * Eigen::Vector3d(0.01 * u(rng), 0.01 * u(rng), -altitude_m);
      const LocalizationFrame f = s.localizer.Localize(s.renderer.Render(T_W_D));
      const Eigen::Vector3d truth = (T_W_D.inverse() * s.T_W_T).translation();
      valid_accurate.first += f.layouts[1].valid();
      valid_accurate.second +=
          f.layouts[1].valid() && (f.layouts[1].p_D_F - truth).norm() < 0.02 * altitude_m;
    }
    return valid_accurate;
  };
  double lowest = 1.0, highest = 1.0, highest_detected = 1.0;
  for (double a = 1.0; a >= 0.12; a -= 0.02) {
    if (count(a).second < 4) break;
    lowest = a;
  }
  bool accurate = true;
  for (double a = 1.0; a <= 5.0; a += 0.1) {
    const auto [valid, good] = count(a);
    if (valid < 4) break;
    highest_detected = a;
    accurate = accurate && good >= 4;
    if (accurate) highest = a;
  }
  std::printf(
      "target marker: pose within 2 %% from %.2f m to %.2f m altitude, detected up to "
      "%.2f m (640x400, 2 DN noise, 0.5 px blur)\n",
      lowest, highest, highest_detected);
  ::testing::Test::RecordProperty("target_range_low_m", std::to_string(lowest));
  ::testing::Test::RecordProperty("target_range_high_m", std::to_string(highest));
  ::testing::Test::RecordProperty("target_detected_up_to_m", std::to_string(highest_detected));
  EXPECT_LE(lowest, 0.35);
  EXPECT_GE(highest, 1.75);
  // Physics: the camera hangs 0.1 m below the body, so at 0.2 m altitude it is 0.1 m above a
  // marker that then spans 208 px of the 400 px image, half of it off-centre: out of view.
  // The far end is where a cell shrinks to ~2.5 px.
  EXPECT_GT(lowest, 0.15);
  EXPECT_LT(highest_detected, 5.0);
}

}  // namespace
}  // namespace cbfnav::estimation
