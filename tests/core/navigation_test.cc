// Relative navigation: heading alignment of the IMU's frame with a robot frame, propagation of a
// late pose with the IMU's velocity, latency-correct attitude lookup, outlier rejection, the
// input checks (stamp order for poses and IMU samples, NaN rejected and counted), and the
// inertial filter's covariance: growth without fixes as its model predicts, bias convergence.
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "cbfnav/core/navigation/relative_navigator.h"

namespace cbfnav::core {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// A level, unaccelerated drone at yaw_N in N whose IMU also measures its velocity v_N exactly
// (as the ideal_velocity model does), so the filter's velocity is v_N.
ImuSample Imu(double t, double yaw_N, const Eigen::Vector3d& v_N) {
  ImuSample s;
  s.stamp_s = t;
  s.q_N_D = Eigen::Quaterniond(YawRotation(yaw_N));
  s.specific_force_D = {0.0, 0.0, -kGravity_mps2};
  s.v_N = v_N;
  s.v_N_sigma_mps = 1e-6;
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
  EXPECT_NEAR((in_T.v_i - Eigen::Vector3d(0.0, 1.0, 0.0)).norm(), 0.0, 1e-6);
  EXPECT_NEAR(HeadingOf(in_T.R_i_D()), 100.0 * kDeg, 1e-12);
  // and where the drone is in T: the pose's position, 1.5 m above the target, by both readings
  const auto target = nav.Frame(RobotFrame::kTarget);
  ASSERT_TRUE(target.has_value());
  EXPECT_NEAR((target->pose.p_F_D() - Eigen::Vector3d(0.5, 0.2, -1.5)).norm(), 0.0, 1e-9);
  const auto p_T_D = nav.PositionInFrame(RobotFrame::kTarget);
  ASSERT_TRUE(p_T_D.has_value());
  EXPECT_EQ(*p_T_D, target->pose.p_F_D());  // the recorder's reading is Frame()'s, bit for bit
  // and the base, never seen, has no offset and the identity alignment
  EXPECT_FALSE(nav.HeadingOffset(RobotFrame::kBase).has_value());
  EXPECT_FALSE(nav.Frame(RobotFrame::kBase).has_value());
  EXPECT_FALSE(nav.PositionInFrame(RobotFrame::kBase).has_value());
}

TEST(RelativeNavigator, AnAssumedFrameIsFlownOnButNotReportedAsSeenUntilAMarkerPose) {
  RelativeNavigator nav;
  FramePose assumed = Seen({0.0, 0.0, -0.2}, 0.3);  // 0.2 m straight above the base
  assumed.covariance.topLeftCorner<3, 3>().diagonal().setConstant(0.05 * 0.05);
  // GIVEN no IMU sample yet THEN nothing can be assumed
  EXPECT_FALSE(nav.AssumeFrame(RobotFrame::kBase, assumed, 0.0));
  nav.AddImu(Imu(0.0, 0.0, Eigen::Vector3d::Zero()));
  nav.AddImu(Imu(0.001, 0.0, Eigen::Vector3d::Zero()));
  // nor from the future
  EXPECT_FALSE(nav.AssumeFrame(RobotFrame::kBase, assumed, 0.002));
  // WHEN the base is assumed at the newest sample
  ASSERT_TRUE(nav.AssumeFrame(RobotFrame::kBase, assumed, 0.001));
  // THEN it is the base's pose, with the assumed uncertainty (0.05 m with the navigator's floor
  // of 5 mm and the tilt's 0.0055 rad times the 0.2 m range), and the tilt's share again on the
  // level axes (the tilt error lasts, PositionCovarianceN), but not from the markers
  const auto base = nav.Frame(RobotFrame::kBase);
  ASSERT_TRUE(base.has_value());
  EXPECT_FALSE(base->from_markers);
  EXPECT_NEAR((base->pose.p_F_D() - Eigen::Vector3d(0.0, 0.0, -0.2)).norm(), 0.0, 1e-9);
  const double tilt_m = 0.0055 * 0.2;
  EXPECT_NEAR(base->position_sigma_m,
              std::sqrt(0.05 * 0.05 + 0.005 * 0.005 + 2.0 * tilt_m * tilt_m), 1e-9);
  const Eigen::Matrix3d P_N = nav.PositionCovarianceN(RobotFrame::kBase);
  EXPECT_NEAR(P_N(2, 2), 0.05 * 0.05 + 0.005 * 0.005 + tilt_m * tilt_m, 1e-12);  // vertical
  EXPECT_NEAR(P_N(0, 1), 0.0, 1e-12);
  EXPECT_NEAR(*nav.HeadingOffset(RobotFrame::kBase), 0.3, 1e-9);  // yaw 0.3 in W, 0 in N
  // and a second assumption does not replace it
  EXPECT_FALSE(nav.AssumeFrame(RobotFrame::kBase, Seen({0.0, 0.0, -0.2}, 0.0), 0.001));
  // WHEN a marker pose of the base is fused
  nav.AddImu(Imu(0.002, 0.0, Eigen::Vector3d::Zero()));
  RelativePoseMeasurement m;
  m.stamp_s = 0.002;
  m.base = Seen({0.02, 0.01, -0.2}, 0.3);
  ASSERT_TRUE(nav.AddPose(m));
  // THEN the frame is seen, and the estimate moved to the marker's (its 5 mm against 50 mm)
  EXPECT_TRUE(nav.Frame(RobotFrame::kBase)->from_markers);
  EXPECT_NEAR(nav.Frame(RobotFrame::kBase)->pose.p_F_D().x(), 0.02, 1e-3);
}

TEST(RelativeNavigator, PropagatesALatePoseWithTheImuVelocity) {
  // A pose taken at t = 0 arrives at t = 0.05 s; meanwhile the drone flew 1 m/s along X_N = X_T.
  RelativeNavigator nav;
  for (int k = 0; k <= 50; ++k) nav.AddImu(Imu(0.001 * k, 0.0, {1.0, 0.0, 0.0}));
  nav.AddPose(TargetSeen(0.0, {0.5, 0.2, -1.5}, 0.0));
  const auto target = nav.Frame(RobotFrame::kTarget);
  ASSERT_TRUE(target.has_value());
  EXPECT_NEAR((target->pose.p_F_D() - Eigen::Vector3d(0.55, 0.2, -1.5)).norm(), 0.0, 1e-6);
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
  RelativeNavigator nav;  // innovation gate: NIS 25 (4 degrees of freedom)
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
  EXPECT_NEAR(target->pose.p_F_D().x(), 0.6, 1e-6);
  // A newer frame is fused as usual (taken at 0.15 s at x = 0.55, propagated to 0.6).
  EXPECT_TRUE(nav.AddPose(TargetSeen(0.15, {0.55, 0.0, -1.5}, 0.0)));
  target = nav.Frame(RobotFrame::kTarget);
  EXPECT_EQ(target->stamp_s, 0.15);
  EXPECT_NEAR(target->pose.p_F_D().x(), 0.6, 1e-6);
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
  // A NaN covariance is an unknown one: the pose itself is used, with the noise floors.
  RelativePoseMeasurement nan_covariance = TargetSeen(0.03, {0.21, 0.0, -1.0}, 0.0);
  nan_covariance.target.covariance(0, 0) = NAN;
  EXPECT_TRUE(nav.AddPose(nan_covariance));
  EXPECT_TRUE(nav.Frame(RobotFrame::kTarget)->pose.covariance.allFinite());
  EXPECT_GT(nav.Frame(RobotFrame::kTarget)->pose.p_F_D().x(), 0.2);
}

TEST(RelativeNavigator, RejectsAndCountsNanAndOutOfOrderImuSamples) {
  RelativeNavigator nav;
  EXPECT_TRUE(nav.AddImu(Imu(0.000, 0.0, {0.1, 0.0, 0.0})));
  EXPECT_TRUE(nav.AddImu(Imu(0.010, 0.0, {0.1, 0.0, 0.0})));
  ImuSample nan_rate = Imu(0.011, 0.0, {5.0, 0.0, 0.0});
  nan_rate.omega_D.x() = NAN;
  ImuSample nan_attitude = Imu(0.012, 0.0, {5.0, 0.0, 0.0});
  nan_attitude.q_N_D.x() = NAN;
  ImuSample nan_force = Imu(0.013, 0.0, {5.0, 0.0, 0.0});
  nan_force.specific_force_D.z() = NAN;
  ImuSample nan_velocity = Imu(0.014, 0.0, {NAN, 0.0, 0.0});
  ImuSample nan_stamp = Imu(NAN, 0.0, {5.0, 0.0, 0.0});
  for (const auto& bad : {nan_rate, nan_attitude, nan_force, nan_velocity, nan_stamp,
                          Imu(0.005, 0.0, {5.0, 0.0, 0.0})}) {
    EXPECT_FALSE(nav.AddImu(bad));
  }
  EXPECT_EQ(nav.rejected_imu_count(), 6);
  // The last good sample stands for the loops ...
  EXPECT_NEAR((nav.StateIn(RobotFrame::kBase).v_i - Eigen::Vector3d(0.1, 0.0, 0.0)).norm(), 0.0,
              1e-6);
  EXPECT_TRUE(nav.StateIn(RobotFrame::kBase).omega_D.allFinite());
  // ... and the dead reckoning integrates only good samples: 0.1 m/s for 0.02 s.
  EXPECT_TRUE(nav.AddImu(Imu(0.020, 0.0, {0.1, 0.0, 0.0})));
  EXPECT_TRUE(nav.AddPose(TargetSeen(0.0, {0.0, 0.0, -1.0}, 0.0)));
  EXPECT_NEAR(nav.Frame(RobotFrame::kTarget)->pose.p_F_D().x(), 0.002, 1e-6);
}

// A hovering drone's IMU without a velocity measurement: level at yaw 0, unaccelerated, its
// accelerometer reading gravity plus `bias_D` and white noise of the filter's own density.
class HoverImu {
 public:
  HoverImu(const Eigen::Vector3d& bias_D, double noise_density, std::uint64_t seed)
      : bias_(bias_D), sigma_(noise_density * std::sqrt(1000.0)), rng_(seed) {}
  ImuSample At(double t) {
    ImuSample s;
    s.stamp_s = t;
    s.specific_force_D = Eigen::Vector3d(0.0, 0.0, -kGravity_mps2) + bias_ +
                         sigma_ * Eigen::Vector3d(normal_(rng_), normal_(rng_), normal_(rng_));
    return s;
  }

 private:
  Eigen::Vector3d bias_;
  double sigma_;
  std::mt19937 rng_;
  std::normal_distribution<double> normal_;
};

TEST(RelativeNavigator, PositionUncertaintyGrowsWithoutFixesAndShrinksWithOne) {
  RelativeNavigator nav;
  HoverImu imu(Eigen::Vector3d::Zero(), nav.filter().params().accel_noise_density, 1);
  for (int k = 0; k <= 2000; ++k) {  // 2 s of fixes at 30 Hz
    nav.AddImu(imu.At(0.001 * k));
    if (k % 33 == 0) nav.AddPose(TargetSeen(0.001 * k, {0.0, 0.0, -1.0}, 0.0));
  }
  const double with_fixes = nav.Frame(RobotFrame::kTarget)->position_sigma_m;
  for (int k = 2001; k <= 5000; ++k) nav.AddImu(imu.At(0.001 * k));  // 3 s without
  const double blind = nav.Frame(RobotFrame::kTarget)->position_sigma_m;
  nav.AddPose(TargetSeen(5.0, {0.0, 0.0, -1.0}, 0.0));
  const double again = nav.Frame(RobotFrame::kTarget)->position_sigma_m;
  EXPECT_LT(with_fixes, 0.012);
  EXPECT_GT(blind, 3.0 * with_fixes);
  EXPECT_LT(again, 0.5 * blind);
}

TEST(RelativeNavigator, LearnsAWrongInitialAccelerometerBiasFromTheMarkers) {
  // GIVEN an accelerometer 0.05 / -0.03 / 0.04 m/s^2 off (5 mg: what the filter starts without)
  const Eigen::Vector3d bias_D(0.05, -0.03, 0.04);
  RelativeNavigator nav;
  HoverImu imu(bias_D, nav.filter().params().accel_noise_density, 2);
  // WHEN it hovers for 20 s, seeing the target at 30 Hz
  for (int k = 0; k <= 20000; ++k) {
    nav.AddImu(imu.At(0.001 * k));
    if (k % 33 == 0) nav.AddPose(TargetSeen(0.001 * k, {0.0, 0.0, -1.0}, 0.0));
  }
  // THEN the filter has learnt the bias and the velocity is zero, within a few mm/s^2 and mm/s
  EXPECT_LT((nav.filter().accel_bias_D() - bias_D).norm(), 0.005)
      << nav.filter().accel_bias_D().transpose();
  EXPECT_LT(nav.filter().v_N().norm(), 0.005);
}

TEST(InertialFilter, DriftsWithoutFixesAsItsCovarianceSays) {
  // Many runs of 3 s without a fix, each with an accelerometer bias drawn from the filter's own
  // prior and white noise of its own density: the spread of the position error over the runs is
  // what the propagated covariance predicts.
  const InertialFilterParams params;
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  constexpr int kRuns = 400;
  double sum_error2 = 0.0, sum_variance = 0.0;
  for (int run = 0; run < kRuns; ++run) {
    InertialFilter filter(params);
    const Eigen::Vector3d bias =
        params.initial_accel_bias_sigma * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    const Eigen::Vector3d v0 =
        params.initial_velocity_sigma_mps * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    filter.StartFrame(0, Eigen::Vector3d::Zero(), 0.0, Eigen::Matrix3d::Zero(), 0.0);
    Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = v0;  // truth, relative to the frame
    const double sigma = params.accel_noise_density * std::sqrt(1000.0);
    for (int k = 0; k < 3000; ++k) {
      const Eigen::Vector3d f =
          Eigen::Vector3d(0.0, 0.0, -kGravity_mps2) + bias +
          sigma * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
      filter.Predict(f, Eigen::Matrix3d::Identity(), 0.001);
      p += v * 0.001;  // the truth does not accelerate; the filter reads the bias as motion
    }
    sum_error2 += (filter.y_N(0) - p).squaredNorm();
    sum_variance += filter.position_covariance(0).trace();
  }
  const double ratio = std::sqrt(sum_error2 / sum_variance);
  EXPECT_GT(ratio, 0.9);
  EXPECT_LT(ratio, 1.1);
}

// A drone hovering at its boot height whose accelerometer reads 0.05 m/s^2 more than the
// filter knows along z, without marker fixes for 20 s: with the barometer, and without.
struct BlindHover {
  double velocity_error_mps, height_error_m, bias_z;
};

BlindHover HoverBlind(bool barometer) {
  InertialFilter filter;
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  constexpr double kUnknownBias = 0.05;  // m/s^2, in D's z
  for (int k = 0; k < 20000; ++k) {
    const Eigen::Vector3d f(0.0, 0.0, -kGravity_mps2 + kUnknownBias);
    filter.Predict(f, Eigen::Matrix3d::Identity(), 0.001);
    if (barometer && k % 20 == 0) filter.UpdateBarometer(0.1 * normal(rng), 0.1);  // 50 Hz
  }
  return {filter.v_N().norm(), std::abs(filter.height_m()), filter.accel_bias_D().z()};
}

TEST(InertialFilter, TheBarometerHoldsTheVerticalWithoutFixes) {
  // Without it the unknown bias integrates: f_z = -g + 0.05 reads as 0.05 m/s^2 downward
  // (z-down), which over 20 s is 1.0 m/s and 0.5 * 0.05 * 20^2 = 10 m of height.
  const BlindHover blind = HoverBlind(false);
  EXPECT_NEAR(blind.velocity_error_mps, 1.0, 0.01);
  EXPECT_NEAR(blind.height_error_m, 10.0, 0.1);
  // With it the filter learns the bias and holds the velocity and the height
  const BlindHover held = HoverBlind(true);
  EXPECT_LT(held.velocity_error_mps, 0.05);
  EXPECT_LT(held.height_error_m, 0.2);
  EXPECT_NEAR(held.bias_z, 0.05, 0.01);
}

// The bias's level variance after turning by `turn_rad` at 0.5 rad/s, then hovering for
// `after_s`, level, from a filter whose other process noise is off.
Eigen::Matrix3d BiasVarianceAfterTurn(double turn_rad, double spread_s, double after_s) {
  InertialFilterParams params;
  params.accel_bias_random_walk = 0.0;
  params.turn_spread_time_s = spread_s;
  InertialFilter filter(params);
  const Eigen::Matrix3d P0 = filter.covariance().block<3, 3>(3, 3);
  const Eigen::Vector3d f(0.0, 0.0, -kGravity_mps2);
  double heading = 0.0;
  filter.Predict(f, YawRotation(heading), 0.001);  // the heading turned from
  const int turn_steps = static_cast<int>(std::round(turn_rad / 0.5 / 0.001));
  for (int k = 0; k < turn_steps + static_cast<int>(after_s / 0.001); ++k) {
    if (k < turn_steps) heading += 0.5 * 0.001;
    filter.Predict(f, YawRotation(heading), 0.001);
  }
  return filter.covariance().block<3, 3>(3, 3) - P0;
}

TEST(InertialFilter, ATurnAddsTheBiasVarianceOfTheTiltItPartsFromTheBody) {
  const double q = InertialFilterParams{}.accel_bias_turn_walk;  // m/s^2/sqrt(rad)
  // GIVEN a level drone that turns by 1 rad, the variance added at once
  const Eigen::Matrix3d at_once = BiasVarianceAfterTurn(1.0, 0.0, 0.0);
  // THEN the bias's level axes gain q^2 per radian, the vertical nothing
  EXPECT_NEAR(at_once(0, 0), q * q, 1e-9);
  EXPECT_NEAR(at_once(1, 1), q * q, 1e-9);
  EXPECT_NEAR(at_once(2, 2), 0.0, 1e-12);
  EXPECT_NEAR(at_once(0, 1), 0.0, 1e-12);
  // and a hover adds nothing (the time random walk off)
  EXPECT_NEAR(BiasVarianceAfterTurn(0.0, 0.0, 10.0).norm(), 0.0, 1e-15);
  // GIVEN the same turn spread over the levelling's 5 s
  const Eigen::Matrix3d right_after = BiasVarianceAfterTurn(1.0, 5.0, 0.0);
  const Eigen::Matrix3d long_after = BiasVarianceAfterTurn(1.0, 5.0, 60.0);
  // THEN after the 2 s turn less than half of it is there (1 - (5/2)(1 - e^(-2/5)) of the
  // rate's ramp: 18 %), and once the low-pass has settled all of it
  EXPECT_NEAR(right_after(0, 0) / (q * q), 1.0 - 2.5 * (1.0 - std::exp(-0.4)), 0.01);
  EXPECT_NEAR(long_after(0, 0), q * q, 1e-3 * q * q);
}

// P after `steps` IMU steps of a turning, rolling, accelerating drone that saw the base at the
// start, propagated every covariance_period_s.
InertialFilter::Covariance CovarianceAfterManoeuvre(InertialFilterParams params, double period_s,
                                                    int steps) {
  params.covariance_period_s = period_s;
  InertialFilter filter(params);
  filter.StartFrame(0, {1.0, 0.0, -1.0}, 0.2, Eigen::Matrix3d::Identity() * 0.01, 0.001);
  for (int k = 0; k < steps; ++k) {
    const double t = 0.001 * k;
    const Eigen::Matrix3d R_N_D =
        YawRotation(0.8 * t) * Eigen::AngleAxisd(0.2 * std::sin(3.0 * t), Eigen::Vector3d::UnitX())
                                   .toRotationMatrix();
    filter.Predict(Eigen::Vector3d(0.5 * std::cos(t), 0.3, -kGravity_mps2), R_N_D, 0.001);
  }
  return filter.covariance();  // mid-period: the read applies what is pending
}

TEST(InertialFilter, ItsCovariancePropagatedEveryTenStepsIsTheOnePropagatedAtEveryStep) {
  // GIVEN no process noise, the transition accumulated over ten steps is the product of the ten
  // (Phi keeps its form), so THEN P is the same to rounding, read 5 ms into a period too
  InertialFilterParams quiet;
  quiet.accel_noise_density = 1e-6;
  quiet.accel_bias_random_walk = 0.0;
  quiet.heading_random_walk = 0.0;
  quiet.baro_bias_random_walk = 0.0;
  quiet.accel_bias_turn_walk = 0.0;
  const InertialFilter::Covariance every = CovarianceAfterManoeuvre(quiet, 0.0, 2995);
  const InertialFilter::Covariance lagged = CovarianceAfterManoeuvre(quiet, 0.01, 2995);
  EXPECT_LT((lagged - every).cwiseAbs().maxCoeff(), 1e-12 * every.cwiseAbs().maxCoeff());
  // and the position's variance grew from the bias's (by hand: b's 0.05 m/s^2 over 3 s,
  // 0.5 b t^2 = 0.225 m, on 0.1 m at the start)
  EXPECT_GT(every(6, 6), 0.01 + 0.5 * 0.225 * 0.225);
  // GIVEN the default noise, the noise of a period is propagated from its middle: THEN within
  // 0.01 % (from its end, 0.2 % short)
  const InertialFilter::Covariance noisy_every = CovarianceAfterManoeuvre({}, 0.0, 2995);
  const InertialFilter::Covariance noisy_lagged = CovarianceAfterManoeuvre({}, 0.01, 2995);
  for (int i = 0; i < InertialFilter::kStates; ++i) {
    EXPECT_NEAR(noisy_lagged(i, i), noisy_every(i, i), 1e-4 * noisy_every(i, i) + 1e-15)
        << "state " << i;
  }
}

}  // namespace
}  // namespace cbfnav::core
