// TrackingLocalizer: tracked frames search only the predicted regions and give the full-frame
// pose; a full-frame search every N frames, and at once when a tracked layout is lost.

#include <gtest/gtest.h>

#include "cbfnav/estimation/tracking_localizer.h"
#include "cbfnav/sim/camera/marker_scene_renderer.h"
#include "test_scene.h"

namespace cbfnav::estimation {
namespace {

struct Scene {
  CameraModel camera = testing::DefaultCamera();
  sim::MarkerSceneRenderer renderer{
      camera,
      {{testing::BaseLayout(), Eigen::Isometry3d::Identity()}, {testing::TargetLayout(), testing::T_W_T1()}}};
};

// 1 m above the base, drifting 3 cm and turning 1 degree per frame.
Eigen::Isometry3d Pose(int k) {
  return testing::BodyPoseWithCameraAt(Eigen::Vector3d(-0.1 + 0.03 * k, 0.0, -1.0),
                                       testing::Deg(1.0) * k);
}

BodyMotion MotionBetween(const Eigen::Isometry3d& T_W_Dprev, const Eigen::Isometry3d& T_W_D) {
  const Eigen::Isometry3d T_Dprev_D = T_W_Dprev.inverse() * T_W_D;
  return {Eigen::Quaterniond(T_Dprev_D.linear()), T_Dprev_D.translation()};
}

TEST(TrackingLocalizer, TrackedFramesSearchRegionsAndGiveTheFullFramePose) {
  Scene s;
  TrackingOptions options;
  options.full_frame_every = 4;
  options.search_untracked_every = 4;
  TrackingLocalizer tracker(s.camera, {testing::BaseLayout(), testing::TargetLayout()}, {}, options);
  std::vector<bool> full;
  for (int k = 0; k < 9; ++k) {
    const cv::Mat image = s.renderer.Render(Pose(k));
    const std::optional<BodyMotion> motion =
        k == 0 ? std::nullopt : std::optional(MotionBetween(Pose(k - 1), Pose(k)));
    const LocalizationFrame tracked = tracker.Localize(image, 0.0, motion);
    const LocalizationFrame whole = tracker.localizer().Localize(image);
    full.push_back(tracked.full_frame);
    ASSERT_TRUE(whole.layouts[0].valid()) << "frame " << k;
    ASSERT_TRUE(tracked.layouts[0].valid()) << "frame " << k;
    // The same markers, so the same pose: the region's own threshold window gives slightly other
    // starting corners to the edge fit, a few micrometres here (the pose error against truth at
    // 1 m is ~0.1 mm).
    EXPECT_EQ(tracked.layouts[0].markers.size(), whole.layouts[0].markers.size()) << k;
    EXPECT_LT((tracked.layouts[0].p_D_F - whole.layouts[0].p_D_F).norm(), 2e-5) << k;
    if (!tracked.full_frame) {
      ASSERT_EQ(tracked.regions.size(), 1u);  // the base only: the target is not in view
      const SearchRegion& r = tracked.regions[0];
      EXPECT_LT(r.width_px * r.height_px, 0.6 * 640 * 400) << "a region, not the frame";
      EXPECT_EQ(tracked.layouts[1].status, PoseStatus::kNotSearched);
    }
  }
  // Full at 0 (nothing tracked), then every 4th frame; tracked between.
  EXPECT_EQ(full, (std::vector<bool>{true, false, false, false, true, false, false, false, true}));
}

TEST(TrackingLocalizer, ALayoutLostInItsRegionIsSearchedOnTheWholeFrameAtOnce) {
  Scene s;
  TrackingLocalizer tracker(s.camera, {testing::BaseLayout(), testing::TargetLayout()});
  ASSERT_TRUE(tracker.Localize(s.renderer.Render(Pose(0)), 0.0).layouts[0].valid());
  // A wrong motion (the camera "moved" 0.5 m sideways): the predicted region misses the base,
  // so the frame falls back to a full-frame search and still finds it.
  BodyMotion wrong;
  wrong.p_Dprev_D = Eigen::Vector3d(0.0, 0.5, 0.0);
  const LocalizationFrame f = tracker.Localize(s.renderer.Render(Pose(1)), 0.0, wrong);
  EXPECT_TRUE(f.full_frame);
  EXPECT_TRUE(f.layouts[0].valid());
}

TEST(TrackingLocalizer, BadOptionsAreRejectedWithTheField) {
  Scene s;
  TrackingOptions bad;
  bad.full_frame_every = 0;
  EXPECT_THROW(TrackingLocalizer(s.camera, {testing::BaseLayout()}, {}, bad), std::invalid_argument);
  bad = {};
  bad.search_untracked_every = bad.full_frame_every + 1;
  EXPECT_NE(bad.Validate().find("search_untracked_every"), std::string::npos);
}

}  // namespace
}  // namespace cbfnav::estimation
