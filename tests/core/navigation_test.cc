// Relative navigation: heading alignment of the IMU's frame with a robot frame, propagation of a
// late pose with the IMU's velocity, latency-correct attitude lookup, outlier rejection, and the
// input checks: stamp order for poses and IMU samples, NaN rejected and counted.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "cbfnav/core/navigation/relative_navigator.h"

namespace cbfnav::core {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

InertialState Imu(double t, double yaw_N, const Eigen::Vector3d& v_N) {
  InertialState s;
  s.stamp_s = t;
  s.q_i_D = Eigen::Quaterniond(YawRotation(yaw_N));
  s.v_i = v_N;
  return s;
}

// F seen from a level drone at p_F_D with yaw psi_F in F.
FramePose Seen(const Eigen::Vector3d& p_F_D, double psi_F) {
  FramePose f;
  f.valid = true;
  const Eigen::Matrix3d R_F_D = YawRotation(psi_F);
  f.q_D_F = Eigen::Quaterniond(R_F_D.transpose());
  f.p_D_F = -R_F_D.transpose() * p_F_D;
  return f;
}

RelativePoseMeasurement TargetSeen(double stamp, const Eigen::Vector3d& p_T_D, double psi_T) {
  RelativePoseMeasurement m;
  m.stamp_s = stamp;
  m.target = Seen(p_T_D, psi_T);
  return m;
}

TEST(RelativeNavigator, AlignsTheImuFrameWithTheTargetByHeading) {
  // GIVEN an IMU whose frame N says the drone points at yaw 10 deg, while in the target frame it
  // points at yaw 100 deg: R_T^N is a 90 deg yaw.
  RelativeNavigator nav;
  nav.AddImu(Imu(0.0, 10.0 * kDeg, {1.0, 0.0, 0.0}));
  nav.AddPose(TargetSeen(0.0, {0.5, 0.2, -1.5}, 100.0 * kDeg));
  ASSERT_TRUE(nav.HeadingOffset(RobotFrame::kTarget).has_value());
  EXPECT_NEAR(*nav.HeadingOffset(RobotFrame::kTarget), 90.0 * kDeg, 1e-12);
  // THEN the IMU's velocity along X_N is along Y_T, and the attitude is the drone's yaw in T
  const InertialState in_T = nav.StateIn(RobotFrame::kTarget);
  EXPECT_NEAR((in_T.v_i - Eigen::Vector3d(0.0, 1.0, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(HeadingOf(in_T.R_i_D()), 100.0 * kDeg, 1e-12);
  // and the base, never seen, has no offset and the identity alignment
  EXPECT_FALSE(nav.HeadingOffset(RobotFrame::kBase).has_value());
  EXPECT_FALSE(nav.Frame(RobotFrame::kBase).has_value());
}

TEST(RelativeNavigator, PropagatesALatePoseWithTheImuVelocity) {
  // A pose taken at t = 0 arrives at t = 0.05 s; meanwhile the drone flew 1 m/s along X_N = X_T.
  RelativeNavigator nav;
  for (int k = 0; k <= 50; ++k) nav.AddImu(Imu(0.001 * k, 0.0, {1.0, 0.0, 0.0}));
  nav.AddPose(TargetSeen(0.0, {0.5, 0.2, -1.5}, 0.0));
  const auto target = nav.Frame(RobotFrame::kTarget);
  ASSERT_TRUE(target.has_value());
  EXPECT_NEAR((target->pose.p_F_D() - Eigen::Vector3d(0.55, 0.2, -1.5)).norm(), 0.0, 1e-9);
  EXPECT_EQ(target->stamp_s, 0.0);  // the age stays the measurement's
}

TEST(RelativeNavigator, UsesTheAttitudeAtTheImageTimeNotTheArrivalTime) {
  // The drone yaws at 1 rad/s; the image taken at t = 0 (yaw_N = 0, yaw_T = 0) arrives at
  // t = 0.1 s, when the IMU says yaw_N = 0.1. Using the latest attitude would give a 0.1 rad
  // heading error; the navigator must find R_T^N = I.
  RelativeNavigator nav;
  for (int k = 0; k <= 100; ++k) nav.AddImu(Imu(0.001 * k, 0.001 * k, Eigen::Vector3d::Zero()));
  nav.AddPose(TargetSeen(0.0, {0.0, 0.0, -1.0}, 0.0));
  EXPECT_NEAR(*nav.HeadingOffset(RobotFrame::kTarget), 0.0, 1e-9);
  EXPECT_NEAR(YawOfBodyIn(nav.Frame(RobotFrame::kTarget)->pose), 0.1, 1e-9);
}

TEST(RelativeNavigator, RejectsAJumpAndRestartsAfterFiveInARow) {
  RelativeNavigator nav;  // max_innovation_m = 0.25
  nav.AddImu(Imu(0.0, 0.0, Eigen::Vector3d::Zero()));
  EXPECT_TRUE(nav.AddPose(TargetSeen(0.0, {0.0, 0.0, -1.0}, 0.0)));
  // A detection 2 m away from where the drone must be: an outlier
  for (int k = 1; k <= 4; ++k) {
    nav.AddImu(Imu(0.03 * k, 0.0, Eigen::Vector3d::Zero()));
    EXPECT_FALSE(nav.AddPose(TargetSeen(0.03 * k, {2.0, 0.0, -1.0}, 0.0)));
    EXPECT_NEAR(nav.Frame(RobotFrame::kTarget)->pose.p_F_D().x(), 0.0, 1e-12);
  }
  EXPECT_EQ(nav.rejected_count(), 4);
  // The fifth disagreeing pose in a row: the track was wrong, start over from the markers
  nav.AddImu(Imu(0.15, 0.0, Eigen::Vector3d::Zero()));
  EXPECT_TRUE(nav.AddPose(TargetSeen(0.15, {2.0, 0.0, -1.0}, 0.0)));
  EXPECT_NEAR(nav.Frame(RobotFrame::kTarget)->pose.p_F_D().x(), 2.0, 1e-12);
}

TEST(RelativeNavigator, IgnoresBrokenSamples) {
  RelativeNavigator nav;
  nav.AddImu(Imu(0.0, 0.0, {0.1, 0.0, 0.0}));
  nav.AddImu(Imu(0.001, 0.0, {NAN, 0.0, 0.0}));  // a sensor returning NaN
  nav.AddPose(TargetSeen(0.0, {0.0, 0.0, -1.0}, 0.0));
  RelativePoseMeasurement bad = TargetSeen(0.001, {0.0, 0.0, -1.0}, 0.0);
  bad.target.p_D_F.y() = INFINITY;
  nav.AddPose(bad);
  const auto target = nav.Frame(RobotFrame::kTarget);
  ASSERT_TRUE(target.has_value());
  EXPECT_TRUE(target->pose.p_D_F.allFinite());
  EXPECT_TRUE(nav.StateIn(RobotFrame::kTarget).v_i.allFinite());
}

TEST(RelativeNavigator, DropsAFrameOlderThanTheNewestFusedOneAndNeverGoesBackInTime) {
  // The drone flies 1 m/s along X_N = X_T. A pose taken at 0.10 s is fused; a frame taken at
  // 0.05 s (late, out of order) arrives after it and is 0.3 m off: it must not be fused, nor may
  // the estimate's stamp go back. Ground truth at 0.2 s: x = 0.5 + 0.1 * 1 m/s = 0.6 m.
  RelativeNavigator nav;
  for (int k = 0; k <= 200; ++k) nav.AddImu(Imu(0.001 * k, 0.0, {1.0, 0.0, 0.0}));
  EXPECT_TRUE(nav.AddPose(TargetSeen(0.10, {0.5, 0.0, -1.5}, 0.0)));
  EXPECT_FALSE(nav.AddPose(TargetSeen(0.05, {0.8, 0.0, -1.5}, 0.0)));
  EXPECT_FALSE(nav.AddPose(TargetSeen(0.10, {0.8, 0.0, -1.5}, 0.0)));  // a repeated frame
  EXPECT_EQ(nav.out_of_order_count(), 2);
  EXPECT_EQ(nav.rejected_count(), 0);  // not outliers: the gate never saw them
  auto target = nav.Frame(RobotFrame::kTarget);
  ASSERT_TRUE(target.has_value());
  EXPECT_EQ(target->stamp_s, 0.10);
  EXPECT_NEAR(target->pose.p_F_D().x(), 0.6, 1e-9);
  // A newer frame is fused as usual (taken at 0.15 s at x = 0.55, propagated to 0.6).
  EXPECT_TRUE(nav.AddPose(TargetSeen(0.15, {0.55, 0.0, -1.5}, 0.0)));
  target = nav.Frame(RobotFrame::kTarget);
  EXPECT_EQ(target->stamp_s, 0.15);
  EXPECT_NEAR(target->pose.p_F_D().x(), 0.6, 1e-9);
  // The stamp order is per frame: the base, never seen, takes a frame of any age.
  RelativePoseMeasurement base_only;
  base_only.stamp_s = 0.02;
  base_only.base = Seen({0.0, 0.0, -1.0}, 0.0);
  EXPECT_TRUE(nav.AddPose(base_only));
}

TEST(RelativeNavigator, DropsAFrameOlderThanItsImuHistory) {
  RelativeNavigator nav;
  for (int k = 0; k <= 1000; ++k) nav.AddImu(Imu(0.001 * k, 0.0, Eigen::Vector3d::Zero()));
  // 512 samples kept: the oldest is at 0.489 s
  EXPECT_FALSE(nav.AddPose(TargetSeen(0.40, {0.0, 0.0, -1.0}, 0.0)));
  EXPECT_EQ(nav.out_of_order_count(), 1);
  EXPECT_FALSE(nav.Frame(RobotFrame::kTarget).has_value());
  EXPECT_TRUE(nav.AddPose(TargetSeen(0.50, {0.0, 0.0, -1.0}, 0.0)));
}

TEST(RelativeNavigator, RejectsAndCountsNanPosesWithoutTouchingTheEstimate) {
  RelativeNavigator nav;
  nav.AddImu(Imu(0.0, 0.0, Eigen::Vector3d::Zero()));
  EXPECT_TRUE(nav.AddPose(TargetSeen(0.0, {0.2, 0.0, -1.0}, 0.0)));
  nav.AddImu(Imu(0.03, 0.0, Eigen::Vector3d::Zero()));
  RelativePoseMeasurement nan_position = TargetSeen(0.03, {0.2, 0.0, -1.0}, 0.0);
  nan_position.target.p_D_F.z() = NAN;
  RelativePoseMeasurement nan_rotation = TargetSeen(0.03, {0.2, 0.0, -1.0}, 0.0);
  nan_rotation.target.q_D_F.w() = NAN;
  RelativePoseMeasurement nan_stamp = TargetSeen(NAN, {0.2, 0.0, -1.0}, 0.0);
  RelativePoseMeasurement zero_rotation = TargetSeen(0.03, {0.2, 0.0, -1.0}, 0.0);
  zero_rotation.target.q_D_F.coeffs().setZero();
  for (const auto& bad : {nan_position, nan_rotation, nan_stamp, zero_rotation}) {
    EXPECT_FALSE(nav.AddPose(bad));
  }
  EXPECT_EQ(nav.invalid_count(), 4);
  EXPECT_EQ(nav.rejected_count(), 0);
  const auto target = nav.Frame(RobotFrame::kTarget);
  ASSERT_TRUE(target.has_value());
  EXPECT_EQ(target->stamp_s, 0.0);
  EXPECT_NEAR((target->pose.p_F_D() - Eigen::Vector3d(0.2, 0.0, -1.0)).norm(), 0.0, 1e-12);
  // A NaN covariance is an unknown one: the pose itself is used.
  RelativePoseMeasurement nan_covariance = TargetSeen(0.03, {0.21, 0.0, -1.0}, 0.0);
  nan_covariance.target.covariance(0, 0) = NAN;
  EXPECT_TRUE(nav.AddPose(nan_covariance));
  EXPECT_TRUE(nav.Frame(RobotFrame::kTarget)->pose.covariance.isZero(0.0));
}

TEST(RelativeNavigator, RejectsAndCountsNanAndOutOfOrderImuSamples) {
  RelativeNavigator nav;
  EXPECT_TRUE(nav.AddImu(Imu(0.000, 0.0, {0.1, 0.0, 0.0})));
  EXPECT_TRUE(nav.AddImu(Imu(0.010, 0.0, {0.1, 0.0, 0.0})));
  InertialState nan_rate = Imu(0.011, 0.0, {5.0, 0.0, 0.0});
  nan_rate.omega_D.x() = NAN;
  InertialState nan_attitude = Imu(0.012, 0.0, {5.0, 0.0, 0.0});
  nan_attitude.q_i_D.x() = NAN;
  InertialState nan_stamp = Imu(NAN, 0.0, {5.0, 0.0, 0.0});
  for (const auto& bad : {nan_rate, nan_attitude, nan_stamp, Imu(0.005, 0.0, {5.0, 0.0, 0.0})}) {
    EXPECT_FALSE(nav.AddImu(bad));
  }
  EXPECT_EQ(nav.rejected_imu_count(), 4);
  // The last good sample stands for the loops ...
  EXPECT_EQ(nav.StateIn(RobotFrame::kBase).v_i, Eigen::Vector3d(0.1, 0.0, 0.0));
  EXPECT_TRUE(nav.StateIn(RobotFrame::kBase).omega_D.allFinite());
  // ... and the dead reckoning integrates only good samples: 0.1 m/s for 0.02 s.
  EXPECT_TRUE(nav.AddImu(Imu(0.020, 0.0, {0.1, 0.0, 0.0})));
  EXPECT_TRUE(nav.AddPose(TargetSeen(0.0, {0.0, 0.0, -1.0}, 0.0)));
  EXPECT_NEAR(nav.Frame(RobotFrame::kTarget)->pose.p_F_D().x(), 0.002, 1e-12);
}

}  // namespace
}  // namespace cbfnav::core
