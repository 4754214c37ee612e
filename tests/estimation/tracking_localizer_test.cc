// TrackingLocalizer: tracked frames search only the predicted regions and give the full-frame
// pose; a full-frame search every N frames, and at once when a tracked layout is lost.

#include "cbfnav/estimation/tracking_localizer.h"

#include <gtest/gtest.h>

#include <array>

#include "cbfnav/sim/camera/marker_scene_renderer.h"
#include "test_scene.h"

namespace cbfnav::estimation {
namespace {

struct Scene {
  CameraModel camera = testing::DefaultCamera();
  sim::MarkerSceneRenderer renderer{camera,
                                    {{testing::BaseLayout(), Eigen::Isometry3d::Identity()},
                                     {testing::TargetLayout(), testing::T_W_T1()}}};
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
  TrackingLocalizer tracker(s.camera, {testing::BaseLayout(), testing::TargetLayout()}, {},
                            options);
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

// What a simulated camera does with PlanSearch: render only the planned regions (grown by
// kRegionReadMarginPx), search them, and render the whole frame only when the search asks for it.
// The detector then sees what it would see in the whole image, so every pose is the same bit for
// bit. The motion is wrong at frame 5, so that a tracked layout is lost and the whole is needed.
TEST(TrackingLocalizer, SearchingImagesRenderedOnlyWherePlannedGivesTheSamePoses) {
  Scene whole, regions;
  TrackingOptions options;
  options.full_frame_every = 4;
  const std::vector<MarkerLayout> layouts = {testing::BaseLayout(), testing::TargetLayout()};
  TrackingLocalizer a(whole.camera, layouts, {}, options), b(regions.camera, layouts, {}, options);
  int tracked = 0, whole_asked = 0;
  for (int k = 0; k < 9; ++k) {
    std::optional<BodyMotion> motion;
    if (k > 0) motion = MotionBetween(Pose(k - 1), Pose(k));
    if (k == 5) motion->p_Dprev_D = Eigen::Vector3d(0.0, 0.5, 0.0);
    const LocalizationFrame fa = a.Localize(whole.renderer.Render(Pose(k)), 0.0, motion);
    const SearchPlan plan = b.PlanSearch(motion);
    std::vector<cv::Rect> rects;
    for (const auto& r : plan.regions) {
      if (r) rects.push_back(TrackingLocalizer::PixelsRead(*r));
    }
    const cv::Mat image = plan.full ? regions.renderer.Render(Pose(k))
                                    : regions.renderer.RenderRegions(Pose(k), {}, rects);
    const LocalizationFrame fb = b.Localize(image, 0.0, plan, [&] {
      ++whole_asked;
      return regions.renderer.RenderLastFrameWhole();
    });
    tracked += !plan.full;
    EXPECT_EQ(fa.full_frame, fb.full_frame) << "frame " << k;
    ASSERT_EQ(fa.layouts.size(), fb.layouts.size());
    for (std::size_t i = 0; i < fa.layouts.size(); ++i) {
      ASSERT_EQ(fa.layouts[i].valid(), fb.layouts[i].valid()) << "frame " << k << " layout " << i;
      if (!fa.layouts[i].valid()) continue;
      EXPECT_EQ(fa.layouts[i].p_D_F, fb.layouts[i].p_D_F) << "frame " << k;
      EXPECT_EQ(fa.layouts[i].q_D_F.coeffs(), fb.layouts[i].q_D_F.coeffs()) << "frame " << k;
    }
  }
  EXPECT_GE(tracked, 5) << "most frames rendered only in regions";
  EXPECT_EQ(whole_asked, 1) << "the whole frame only when the base was lost (frame 5)";
}

// Over the base, with the target out of view: the target, sought, makes every
// search_untracked_every-th frame a full one; not sought, only every full_frame_every-th. Away
// from both robots (nothing to track): every frame for blind_search_frames, then the same, by
// what is sought, the frames in between searching nothing. A base lost after being tracked is
// searched whole every frame for reacquire_frames.
TEST(TrackingLocalizer, OnlySoughtLayoutsMakeFramesFullMoreOften) {
  Scene s;
  TrackingOptions options;
  options.full_frame_every = 6;
  options.search_untracked_every = 2;
  options.reacquire_frames = 3;
  options.blind_search_frames = 2;
  const std::vector<MarkerLayout> layouts = {testing::BaseLayout(), testing::TargetLayout()};
  const Eigen::Isometry3d away = testing::BodyPoseWithCameraAt({6.0, 6.0, -1.0}, 0.0);
  const auto full_frames = [&](std::array<bool, 2> sought,
                               const std::vector<Eigen::Isometry3d>& poses) {
    TrackingLocalizer tracker(s.camera, layouts, {}, options);
    tracker.SetSought(sought);
    std::vector<bool> full;
    for (std::size_t k = 0; k < poses.size(); ++k) {
      std::optional<BodyMotion> motion;
      if (k > 0) motion = MotionBetween(poses[k - 1], poses[k]);
      full.push_back(tracker.Localize(s.renderer.Render(poses[k]), 0.0, motion).full_frame);
    }
    return full;
  };
  std::vector<Eigen::Isometry3d> over_base, nowhere(7, away), leaving;
  for (int k = 0; k < 7; ++k) over_base.push_back(Pose(k));
  for (int k = 0; k < 8; ++k) leaving.push_back(k < 2 ? Pose(k) : away);
  using Frames = std::vector<bool>;
  EXPECT_EQ(full_frames({true, true}, over_base), (Frames{1, 0, 1, 0, 1, 0, 1}));
  EXPECT_EQ(full_frames({true, false}, over_base), (Frames{1, 0, 0, 0, 0, 0, 1}));
  EXPECT_EQ(full_frames({true, false}, nowhere), (Frames{1, 1, 1, 0, 1, 0, 1}));
  EXPECT_EQ(full_frames({false, false}, nowhere), (Frames{1, 0, 0, 0, 0, 0, 1}));
  // Lost at frame 2 (predicted out of view: searched whole), then whole for 3 frames more.
  EXPECT_EQ(full_frames({true, false}, leaving), (Frames{1, 0, 1, 1, 1, 1, 0, 1}));
  TrackingLocalizer tracker(s.camera, layouts);
  const std::array<bool, 1> one{true};
  EXPECT_THROW(tracker.SetSought(one), std::invalid_argument);
}

TEST(TrackingLocalizer, BadOptionsAreRejectedWithTheField) {
  Scene s;
  TrackingOptions bad;
  bad.full_frame_every = 0;
  EXPECT_THROW(TrackingLocalizer(s.camera, {testing::BaseLayout()}, {}, bad),
               std::invalid_argument);
  bad = {};
  bad.search_untracked_every = bad.full_frame_every + 1;
  EXPECT_NE(bad.Validate().find("search_untracked_every"), std::string::npos);
  bad = {};
  bad.blind_search_frames = -1;
  EXPECT_NE(bad.Validate().find("blind_search_frames"), std::string::npos);
}

}  // namespace
}  // namespace cbfnav::estimation
