// The IMU-like sensor and the ideal relative-pose sensor.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "cbfnav/sim/sensors/ideal_pose_sensor.h"
#include "cbfnav/sim/sensors/imu_sensor.h"

namespace cbfnav::sim {
namespace {

Eigen::Quaterniond Yaw(double a) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()));
}

PlantState DroneAt(const Eigen::Vector3d& p_W_D, double yaw_rad) {
  PlantState s;
  s.p_W_D = p_W_D;
  s.q_W_D = Yaw(yaw_rad);
  return s;
}

TEST(TrueRelativePose, MatchesTheGeometryByHand) {
  // The drone 1 m above the base top at x = 0.5, nose along +Y_W (yaw 90 degrees): its right
  // (Y_D) is -X_W, so the base origin (0.5 m behind along X_W) is at +0.5 along Y_D, 1 m below.
  const World world;  // T at [1.1, -0.1, -0.07], R_W^T = Rz(-90 deg)
  const core::RelativePoseMeasurement m =
      TrueRelativePose(DroneAt({0.5, 0.0, -1.0}, std::numbers::pi / 2), world, 2.0);
  EXPECT_EQ(m.stamp_s, 2.0);
  EXPECT_TRUE(m.base.p_D_F.isApprox(Eigen::Vector3d(0.0, 0.5, 1.0), 1e-12));
  EXPECT_TRUE(m.base.R_D_F().isApprox(Yaw(-std::numbers::pi / 2).matrix(), 1e-12));
  // p_D^T = Rz(-90) (p_W^T - p_W^D) = Rz(-90) [0.6, -0.1, 0.93] = [-0.1, -0.6, 0.93],
  // R_D^T = Rz(-90) Rz(-90) = Rz(180).
  EXPECT_TRUE(m.target.p_D_F.isApprox(Eigen::Vector3d(-0.1, -0.6, 0.93), 1e-12));
  EXPECT_TRUE(m.target.R_D_F().isApprox(Yaw(std::numbers::pi).matrix(), 1e-12));
  // FramePose::p_F_D() gives the drone back in each frame.
  EXPECT_TRUE(m.base.p_F_D().isApprox(Eigen::Vector3d(0.5, 0.0, -1.0), 1e-12));
  EXPECT_TRUE(m.target.p_F_D().isApprox(world.ToTarget({0.5, 0.0, -1.0}), 1e-12));
}

TEST(IdealPoseSensor, SamplesAtItsRateAndDeliversAfterItsLatency) {
  const World world;
  IdealPoseSensorParams p;  // 30 Hz, 30 ms
  p.position_noise_m = 0.0;
  p.rotation_noise_rad = 0.0;
  IdealPoseSensor sensor(p, world);
  int delivered = 0;
  for (int k = 0; k <= 1000; ++k) {  // 1 s polled at 1 kHz
    const double t = k * 0.001;
    // Flying along X_W at 1 m/s: the measurement must show the drone where it was at stamp_s.
    const std::optional<core::RelativePoseMeasurement> m =
        sensor.Poll(t, DroneAt({t, 0.0, -1.0}, 0.0));
    if (!m) continue;
    ++delivered;
    EXPECT_NEAR(t - m->stamp_s, 0.03, 0.0011);
    EXPECT_NEAR(m->base.p_F_D().x(), m->stamp_s, 1e-12);
    EXPECT_TRUE(m->base.valid && m->target.valid);
  }
  // Samples at 0, 1/30, ..., 29/30 s arrive 30 ms later, by 0.9967 s; the one at 1.0 s is late.
  EXPECT_EQ(delivered, 30);
}

TEST(IdealPoseSensor, NoiseHasTheConfiguredSpreadAndCovariance) {
  const World world;
  IdealPoseSensorParams p;
  p.latency_s = 0.0;
  p.rate_hz = 1000.0;
  IdealPoseSensor sensor(p, world);
  const PlantState truth = DroneAt({0.2, 0.1, -1.5}, 0.3);
  const core::RelativePoseMeasurement exact = TrueRelativePose(truth, world, 0.0);
  double sum_p2 = 0.0;
  double sum_r2 = 0.0;
  const int n = 4000;
  for (int k = 0; k < n; ++k) {
    const auto m = sensor.Poll(k * 0.001, truth);
    ASSERT_TRUE(m);
    sum_p2 += (m->target.p_D_F - exact.target.p_D_F).squaredNorm();
    const double angle =
        Eigen::AngleAxisd(m->target.q_D_F * exact.target.q_D_F.conjugate()).angle();
    sum_r2 += angle * angle;
    if (k == 0) {
      EXPECT_NEAR(m->target.covariance(0, 0), 0.005 * 0.005, 1e-18);
    }
  }
  EXPECT_NEAR(std::sqrt(sum_p2 / (3 * n)), 0.005, 0.0003);
  EXPECT_NEAR(std::sqrt(sum_r2 / (3 * n)), 0.005, 0.0003);
}

TEST(IdealPoseSensor, SeesOnlyWithinItsCone) {
  const World world;
  IdealPoseSensorParams p;
  p.latency_s = 0.0;
  p.visibility_half_angle_rad = 30.0 * std::numbers::pi / 180.0;
  IdealPoseSensor sensor(p, world);
  // Straight above the base: seen. The target is 1.1 m away horizontally, 0.93 m down: 50 deg.
  auto m = sensor.Poll(0.0, DroneAt({0.0, 0.0, -1.0}, 0.0));
  ASSERT_TRUE(m);
  EXPECT_TRUE(m->base.valid);
  EXPECT_FALSE(m->target.valid);
}

TEST(ImuSensor, AddsItsBiasAndNoise) {
  ImuParams p;
  p.rate_hz = 250.0;
  p.velocity_bias_mps = {0.02, -0.01, 0.0};
  p.attitude_noise_rad = 0.0;
  p.attitude_bias_rad = {0.1, 0.0, 0.0};
  ImuSensor imu(p);
  PlantState truth = DroneAt({0, 0, -1}, 0.4);
  truth.v_W = {1.0, 0.0, 0.0};
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum2 = Eigen::Vector3d::Zero();
  int n = 0;
  for (int k = 0; k < 20000; ++k) {  // 20 s at 1 kHz: 5000 samples at 250 Hz
    const auto m = imu.Poll(k * 0.001, truth);
    if (!m) continue;
    ++n;
    const Eigen::Vector3d dv = m->v_i - truth.v_W;
    sum += dv;
    sum2 += dv.cwiseAbs2();
    // Attitude bias is a body-frame rotation: R_meas = R_true Rx(0.1).
    ASSERT_TRUE(m->q_i_D.isApprox(truth.q_W_D * Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()),
                                  1e-12));
  }
  EXPECT_EQ(n, 5000);
  const Eigen::Vector3d mean = sum / n;
  // Mean within 4 standard errors (0.01 / sqrt(5000) = 1.4e-4) of the bias; spread 0.01.
  EXPECT_TRUE((mean - p.velocity_bias_mps).cwiseAbs().maxCoeff() < 6e-4);
  const Eigen::Vector3d sigma = (sum2 / n - mean.cwiseAbs2()).cwiseSqrt();
  EXPECT_NEAR(sigma.x(), 0.01, 0.0005);
  EXPECT_NEAR(sigma.z(), 0.01, 0.0005);
}

TEST(ImuSensor, IsSeeded) {
  ImuSensor a;
  ImuSensor b;
  const PlantState truth;
  const auto ma = a.Poll(0.0, truth);
  const auto mb = b.Poll(0.0, truth);
  ASSERT_TRUE(ma && mb);
  EXPECT_EQ(ma->v_i, mb->v_i);
  EXPECT_NE(ma->v_i, truth.v_W);
}

}  // namespace
}  // namespace cbfnav::sim
