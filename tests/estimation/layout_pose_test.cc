// EstimateLayoutPose on exact and noisy synthetic corners (no rendering): PnP + Ceres, the
// ambiguity pick, the covariance's consistency (NEES) and every "no pose" reason.

#include "cbfnav/estimation/layout_pose.h"

#include <gtest/gtest.h>

#include <random>

#include "test_scene.h"

namespace cbfnav::estimation {
namespace {

using testing::BodyPoseWithCameraAt;
using testing::Deg;

// The corners a perfect detector would report for `layout` (frame F at T_W_F) seen from T_W_D.
std::vector<MarkerDetection> IdealCorners(const MarkerLayout& layout,
                                          const Eigen::Isometry3d& T_W_F,
                                          const Eigen::Isometry3d& T_W_D, const CameraModel& camera,
                                          double noise_px = 0.0, std::mt19937* rng = nullptr) {
  const Eigen::Isometry3d T_Copt_F = (T_W_D * camera.mount().T_D_Copt()).inverse() * T_W_F;
  std::normal_distribution<double> noise(0.0, noise_px);
  std::vector<MarkerDetection> detections;
  for (const MarkerPlacement& m : layout.markers) {
    MarkerDetection d{layout.dictionary, m.id, {}};
    bool visible = true;
    const auto corners = layout.CornersInF(m);
    for (int k = 0; k < 4; ++k) {
      const auto uv = camera.Project(T_Copt_F * corners[k]);
      visible = visible && uv.has_value();
      if (uv)
        d.corners_px[k] =
            *uv + (rng ? Eigen::Vector2d(noise(*rng), noise(*rng)) : Eigen::Vector2d::Zero());
    }
    if (visible) detections.push_back(d);
  }
  return detections;
}

Eigen::Vector3d True_p_D_F(const Eigen::Isometry3d& T_W_D, const Eigen::Isometry3d& T_W_F) {
  return (T_W_D.inverse() * T_W_F).translation();
}

// Hand check: camera 1 m straight above W's origin, drone level and facing x_W. Then
// p_W_D = p_W_C - p_D_C = (0.1, 0, -1.1), so p_D_W = (-0.1, 0, 1.1), R_D_W = I, and in the
// optical frame W's origin is straight ahead: p_Copt_W = (0, 0, 1).
TEST(LayoutPose, CameraStraightAboveTheBaseAtOneMetre) {
  const CameraModel camera = testing::DefaultCamera();
  const MarkerLayout base = testing::BaseLayout();
  const Eigen::Isometry3d T_W_D = BodyPoseWithCameraAt({0.0, 0.0, -1.0}, 0.0);
  const LayoutPoseEstimate e = EstimateLayoutPose(
      IdealCorners(base, Eigen::Isometry3d::Identity(), T_W_D, camera), base, camera);
  ASSERT_TRUE(e.valid()) << ToString(e.status);
  EXPECT_EQ(e.corners_used, 36);
  EXPECT_TRUE(e.p_D_F.isApprox(Eigen::Vector3d(-0.1, 0.0, 1.1), 1e-9));
  EXPECT_TRUE(e.p_Copt_F.isApprox(Eigen::Vector3d(0.0, 0.0, 1.0), 1e-9));
  EXPECT_LT(e.q_D_F.angularDistance(Eigen::Quaterniond::Identity()), 1e-9);
  EXPECT_LT(e.rms_refined_px, 1e-6);
  const frames::FramePose pose = e.ToFramePose();
  EXPECT_TRUE(pose.valid);
  EXPECT_TRUE(pose.p_F_D().isApprox(Eigen::Vector3d(0.1, 0.0, -1.1), 1e-9));  // drone in W
}

TEST(LayoutPose, ExactCornersGiveTheExactPoseOfBothRobots) {
  const CameraModel camera = testing::DefaultCamera();
  const MarkerLayout base = testing::BaseLayout(), target = testing::TargetLayout();
  const Eigen::Isometry3d T_W_T = testing::T_W_T1();
  const Eigen::Isometry3d T_W_D =
      BodyPoseWithCameraAt({0.6, -0.05, -1.2}, Deg(30), Deg(12), Deg(40));
  for (const auto& [layout, T_W_F] :
       {std::pair{base, Eigen::Isometry3d::Identity()}, std::pair{target, T_W_T}}) {
    const LayoutPoseEstimate e =
        EstimateLayoutPose(IdealCorners(layout, T_W_F, T_W_D, camera), layout, camera);
    ASSERT_TRUE(e.valid()) << layout.name << ": " << ToString(e.status);
    EXPECT_LT((e.p_D_F - True_p_D_F(T_W_D, T_W_F)).norm(), 1e-7) << layout.name;
    const Eigen::Quaterniond q_true((T_W_D.inverse() * T_W_F).linear());
    EXPECT_LT(e.q_D_F.angularDistance(q_true), 1e-7) << layout.name;
  }
}

// Over many noisy views: the refinement never ends above the PnP RMS (inlier noise, so the
// Huber loss stays quadratic), and the single marker's mirror solution is rejected.
TEST(LayoutPose, CeresRmsNeverAbovePnpRms) {
  const CameraModel camera = testing::DefaultCamera();
  const MarkerLayout base = testing::BaseLayout(), target = testing::TargetLayout();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int valid = 0;
  for (int i = 0; i < 300; ++i) {
    const bool use_target = i % 2 == 1;
    const MarkerLayout& layout = use_target ? target : base;
    const Eigen::Isometry3d T_W_F = use_target ? testing::T_W_T1() : Eigen::Isometry3d::Identity();
    const Eigen::Vector3d above = T_W_F * Eigen::Vector3d(-0.07, -0.06, 0.0);
    const double h = 0.4 + 0.8 * (u(rng) + 1.0);
    const Eigen::Isometry3d T_W_D =
        BodyPoseWithCameraAt(above + Eigen::Vector3d(0.2 * h * u(rng), 0.2 * h * u(rng), -h),
                             Deg(180) * u(rng), Deg(20) * std::abs(u(rng)), Deg(180) * u(rng));
    const LayoutPoseEstimate e =
        EstimateLayoutPose(IdealCorners(layout, T_W_F, T_W_D, camera, 0.3, &rng), layout, camera);
    if (!e.valid()) continue;
    ++valid;
    EXPECT_FALSE(e.robust) << "case " << i;  // 0.3 px noise: no corner is an outlier
    EXPECT_LE(e.rms_refined_px, e.rms_pnp_px + 1e-9) << "case " << i;
  }
  EXPECT_GT(valid, 250);
}

// One corner 15 px off (a bad detection): the refinement switches to the Huber loss and the
// pose stays within a millimetre, where plain least squares is pulled centimetres away.
TEST(LayoutPose, AnOutlierCornerSwitchesToTheRobustLoss) {
  const CameraModel camera = testing::DefaultCamera();
  const MarkerLayout base = testing::BaseLayout();
  const Eigen::Isometry3d T_W_D =
      BodyPoseWithCameraAt({0.1, -0.05, -1.0}, Deg(20), Deg(5), Deg(30));
  std::mt19937 rng(4);
  auto corners = IdealCorners(base, Eigen::Isometry3d::Identity(), T_W_D, camera, 0.1, &rng);
  ASSERT_EQ(corners.size(), 9u);
  corners[4].corners_px[1] += Eigen::Vector2d(15.0, 0.0);
  const Eigen::Vector3d truth = True_p_D_F(T_W_D, Eigen::Isometry3d::Identity());
  const LayoutPoseEstimate robust = EstimateLayoutPose(corners, base, camera);
  ASSERT_TRUE(robust.valid()) << ToString(robust.status);
  EXPECT_TRUE(robust.robust);
  EXPECT_EQ(robust.corners_rejected, 1);
  EXPECT_EQ(robust.corners_used, 35);
  EXPECT_LT(robust.rms_refined_px, 0.3);
  EXPECT_LT((robust.p_D_F - truth).norm(), 1e-3);
  PoseOptions never_robust;
  never_robust.huber_px = 100.0;  // 3 x 100 px: the switch never happens
  never_robust.max_rms_px = 10.0;
  const LayoutPoseEstimate plain = EstimateLayoutPose(corners, base, camera, never_robust);
  EXPECT_FALSE(plain.robust);
  EXPECT_GT((plain.p_D_F - truth).norm(), 2.0 * (robust.p_D_F - truth).norm());
}

// NEES = e' P^-1 e over N noisy samples, e = [p error; rotation-vector error] in D. With the
// true corner noise equal to corner_sigma_px, N * mean(NEES) ~ chi2(6 N): for N = 400 the
// two-sided 99.9 % interval of the mean is 6 +- 3.29 sqrt(12 / 400) = [5.43, 6.57].
double MeanNees(const MarkerLayout& layout, const Eigen::Isometry3d& T_W_F,
                const Eigen::Isometry3d& T_W_D, double sigma_px, int samples, std::uint32_t seed) {
  const CameraModel camera = testing::DefaultCamera();
  PoseOptions options;
  options.corner_sigma_px = sigma_px;
  std::mt19937 rng(seed);
  const Eigen::Isometry3d T_D_F = T_W_D.inverse() * T_W_F;
  double sum = 0.0;
  for (int i = 0; i < samples; ++i) {
    const LayoutPoseEstimate e = EstimateLayoutPose(
        IdealCorners(layout, T_W_F, T_W_D, camera, sigma_px, &rng), layout, camera, options);
    EXPECT_TRUE(e.valid());
    Eigen::Matrix<double, 6, 1> error;
    error.head<3>() = e.p_D_F - T_D_F.translation();
    // Left perturbation: R_est = exp([theta]x) R_true.
    const Eigen::AngleAxisd d(e.q_D_F.toRotationMatrix() * T_D_F.linear().transpose());
    error.tail<3>() = d.angle() * d.axis();
    sum += error.dot(e.covariance_D.ldlt().solve(error));
  }
  return sum / samples;
}

TEST(LayoutPose, CovarianceIsConsistentForTheBaseArray) {
  const Eigen::Isometry3d T_W_D =
      BodyPoseWithCameraAt({0.05, 0.08, -1.0}, Deg(25), Deg(10), Deg(70));
  const double nees =
      MeanNees(testing::BaseLayout(), Eigen::Isometry3d::Identity(), T_W_D, 0.3, 400, 3);
  EXPECT_GT(nees, 5.43);
  EXPECT_LT(nees, 6.57);
}

// A single marker's linearized covariance holds while the corner noise is small against the
// marker's image size (here 0.3 px on a ~140 px marker at 0.3 m, and 0.1 px on ~70 px at 0.6 m).
// With 0.3 px at 0.6 m the mean NEES is ~7 and at 1.2 m ~17: the rotation about the planar
// ambiguity direction is then too uncertain for the linearization (docs/estimation.md).
TEST(LayoutPose, CovarianceIsConsistentForTheTargetMarkerAtShortRange) {
  const Eigen::Isometry3d T_W_T = testing::T_W_T1();
  for (const auto& [height_m, sigma_px] : {std::pair{0.3, 0.3}, std::pair{0.6, 0.1}}) {
    const Eigen::Isometry3d T_W_D = BodyPoseWithCameraAt(
        T_W_T * Eigen::Vector3d(-0.05, -0.04, -height_m), Deg(-40), Deg(8), Deg(10));
    const double nees = MeanNees(testing::TargetLayout(), T_W_T, T_W_D, sigma_px, 400, 5);
    EXPECT_GT(nees, 5.43) << height_m;
    EXPECT_LT(nees, 6.57) << height_m;
  }
}

TEST(LayoutPose, EveryMissingPoseSaysWhy) {
  const CameraModel camera = testing::DefaultCamera();
  const MarkerLayout base = testing::BaseLayout(), target = testing::TargetLayout();
  const Eigen::Isometry3d T_W_D = BodyPoseWithCameraAt({0.0, 0.0, -1.0}, 0.0);
  const auto corners = IdealCorners(base, Eigen::Isometry3d::Identity(), T_W_D, camera);

  EXPECT_EQ(EstimateLayoutPose({}, base, camera).status, PoseStatus::kNoMarkers);
  // Another dictionary's markers with the same ids are not the target's.
  EXPECT_EQ(EstimateLayoutPose(corners, target, camera).status, PoseStatus::kNoMarkers);
  // Ids outside the layout are ignored.
  std::vector<MarkerDetection> foreign = {corners[0]};
  foreign[0].id = 42;
  EXPECT_EQ(EstimateLayoutPose(foreign, base, camera).status, PoseStatus::kNoMarkers);
  // One marker is 4 corners; asking for 8 is "too few".
  PoseOptions eight;
  eight.min_corners = 8;
  EXPECT_EQ(EstimateLayoutPose({corners[0]}, base, camera, eight).status,
            PoseStatus::kTooFewCorners);
  // The same id twice is ambiguous: both copies are dropped, the rest still gives a pose.
  std::vector<MarkerDetection> twice = corners;
  twice.push_back(corners[3]);
  const LayoutPoseEstimate dup = EstimateLayoutPose(twice, base, camera);
  EXPECT_TRUE(dup.valid());
  EXPECT_EQ(dup.corners_used, 32);
  // A non-finite corner is never fed to PnP.
  std::vector<MarkerDetection> nan = {corners[0]};
  nan[0].corners_px[2].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(EstimateLayoutPose(nan, base, camera).status, PoseStatus::kNoMarkers);
  // Corners that fit no rigid pose: 1 px noise on every corner, none an outlier, against a
  // 0.5 px threshold: the reprojection error is too large.
  std::mt19937 rng(8);
  PoseOptions strict;
  strict.max_rms_px = 0.5;
  const LayoutPoseEstimate e = EstimateLayoutPose(
      IdealCorners(base, Eigen::Isometry3d::Identity(), T_W_D, camera, 1.0, &rng), base, camera,
      strict);
  EXPECT_EQ(e.status, PoseStatus::kReprojectionTooLarge);
  EXPECT_FALSE(e.ToFramePose().valid);
  // Four of nine markers shifted by 15 px: no consistent majority, no pose.
  std::vector<MarkerDetection> bent = corners;
  for (int m = 0; m < 4; ++m) {
    for (auto& c : bent[m].corners_px) c += Eigen::Vector2d(12.0, -9.0);
  }
  EXPECT_FALSE(EstimateLayoutPose(bent, base, camera).valid());
  // A degenerate quad (all four corners on one point) gives no pose and does not crash.
  std::vector<MarkerDetection> point = {corners[0]};
  for (auto& c : point[0].corners_px) c = Eigen::Vector2d(100.0, 100.0);
  EXPECT_FALSE(EstimateLayoutPose(point, base, camera).valid());
}

}  // namespace
}  // namespace cbfnav::estimation
