// The IMU (a BMI088 and the flight controller's attitude estimate) and the ideal relative-pose
// sensor.
#include <cmath>
#include <numbers>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cbfnav/sim/sensors/ideal_pose_sensor.h"
#include "cbfnav/core/navigation/relative_navigator.h"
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

TEST(IdealPoseSensor, WithAHalfWidthSeesTheImagesRectangle) {
  const World world;
  IdealPoseSensorParams cone;
  cone.latency_s = 0.0;
  cone.visibility_half_angle_rad = 32.0 * std::numbers::pi / 180.0;
  IdealPoseSensorParams rectangle = cone;
  rectangle.visibility_half_width_rad = 45.0 * std::numbers::pi / 180.0;
  // 1.3 m up over the base, the target (1.1 m along x_W, -0.1 m along y_W, 1.23 m down) is 41.8
  // degrees off the vertical along x_W. Nose on x_W: off along the body's x, outside 32 degrees.
  // Nose on -y_W: off along the body's y (0.1 m along its x), inside 45 degrees.
  for (const double yaw_rad : {0.0, -std::numbers::pi / 2.0}) {
    const PlantState drone = DroneAt({0.0, 0.0, -1.3}, yaw_rad);
    IdealPoseSensor by_cone(cone, world);
    IdealPoseSensor by_rectangle(rectangle, world);
    const auto seen_by_cone = by_cone.Poll(0.0, drone);
    const auto seen_by_rectangle = by_rectangle.Poll(0.0, drone);
    ASSERT_TRUE(seen_by_cone && seen_by_rectangle);
    EXPECT_TRUE(seen_by_cone->base.valid && seen_by_rectangle->base.valid);
    EXPECT_FALSE(seen_by_cone->target.valid) << yaw_rad;
    EXPECT_EQ(seen_by_rectangle->target.valid, yaw_rad != 0.0) << yaw_rad;
  }
  // Behind the camera is never in the rectangle.
  IdealPoseSensor by_rectangle(rectangle, world);
  const auto under = by_rectangle.Poll(0.0, DroneAt({0.0, 0.0, 0.5}, 0.0));
  ASSERT_TRUE(under);
  EXPECT_FALSE(under->base.valid);
}

// A drone standing on the base at `yaw_rad`, settled on its feet (motors off).
class RestingPlant {
 public:
  explicit RestingPlant(double yaw_rad) : plant_(QuadrotorParams{}, world_) {
    plant_.Reset(plant_.RestingState(0.0, 0.0, 0.0, yaw_rad));
    for (int k = 0; k < 2000; ++k) Step();
  }
  void Step() { plant_.Step(Eigen::Vector4d::Zero(), Eigen::Vector3d::Zero()); }
  const QuadrotorPlant& plant() const { return plant_; }

 private:
  World world_;
  QuadrotorPlant plant_;
};

// Only the white noise: no biases, scale errors, misalignments or heading offset.
ImuParams NoiseOnly() {
  ImuParams p;
  p.accel.turn_on_bias_sigma = p.accel.bias_random_walk = 0.0;
  p.accel.scale_error_sigma = p.accel.misalignment_sigma_rad = 0.0;
  p.gyro.turn_on_bias_sigma = p.gyro.bias_random_walk = 0.0;
  p.gyro.scale_error_sigma = p.gyro.misalignment_sigma_rad = 0.0;
  p.attitude.heading_offset_rad = p.attitude.heading_random_walk = 0.0;
  return p;
}

TEST(ImuSensor, MeasuresSpecificForceAndRateWithTheDataSheetsNoiseDensity) {
  // GIVEN the drone at rest: its accelerometer reads 1 g up (z-down: -9.81 along Z_D), its gyro 0
  RestingPlant rest(0.3);
  ASSERT_NEAR((rest.plant().specific_force_D() - Eigen::Vector3d(0, 0, -9.81)).norm(), 0.0, 1e-3);
  ImuSensor imu(NoiseOnly());
  Eigen::Vector3d sum_f = Eigen::Vector3d::Zero(), sum_f2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_w2 = Eigen::Vector3d::Zero();
  int n = 0;
  for (int k = 0; k < 10000; ++k) {
    const auto m = imu.Poll(k * 0.001, rest.plant());
    ASSERT_TRUE(m);
    const Eigen::Vector3d df = m->specific_force_D - rest.plant().specific_force_D();
    sum_f += df;
    sum_f2 += df.cwiseAbs2();
    sum_w2 += m->omega_D.cwiseAbs2();
    ++n;
  }
  // THEN the noise per sample is the density times sqrt(rate): 175 ug/sqrt(Hz) -> 0.054 m/s^2,
  // 0.014 dps/sqrt(Hz) -> 0.0077 rad/s at 1 kHz (within 3 %: 10,000 samples)
  const ImuParams& p = imu.params();
  const double sigma_f = p.accel.noise_density * std::sqrt(1000.0);
  const double sigma_w = p.gyro.noise_density * std::sqrt(1000.0);
  EXPECT_NEAR(sigma_f, 0.054, 0.001);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(std::sqrt(sum_f2[i] / n), sigma_f, 0.03 * sigma_f) << i;
    EXPECT_NEAR(std::sqrt(sum_w2[i] / n), sigma_w, 0.03 * sigma_w) << i;
    EXPECT_LT(std::abs(sum_f[i] / n), 4.0 * sigma_f / std::sqrt(n)) << i;  // no bias
  }
}

TEST(ImuSensor, DrawsTheTurnOnBiasPerRunFromItsSeed) {
  ImuParams p;
  std::vector<double> biases;
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    p.seed = seed;
    const ImuSensor imu(p);
    biases.push_back(imu.accel_bias_D().x());
    if (seed == 1) {
      EXPECT_EQ(ImuSensor(p).accel_bias_D(), imu.accel_bias_D());  // reproducible
    }
  }
  double sum2 = 0.0;
  for (double b : biases) sum2 += b * b;
  EXPECT_NEAR(std::sqrt(sum2 / biases.size()), p.accel.turn_on_bias_sigma,
              0.1 * p.accel.turn_on_bias_sigma);
  EXPECT_NE(biases[0], biases[1]);
}

TEST(ImuSensor, TheBiasesWalkAtTheirDataSheetRateInSteps100HzApart) {
  // GIVEN the drone at rest and only the accelerometer's bias random walk, 300 seeds
  RestingPlant rest(0.0);
  ImuParams p = NoiseOnly();
  p.accel.noise_density = 0.0;
  p.accel.bias_random_walk = 1e-3;  // m/s^2/sqrt(s)
  double sum2 = 0.0;
  int runs = 0, moves = 0;
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    p.seed = seed;
    ImuSensor imu(p);
    Eigen::Vector3d last = imu.accel_bias_D();
    for (int k = 0; k <= 4000; ++k) {
      ASSERT_TRUE(imu.Poll(k * 0.001, rest.plant()));
      if (seed == 1 && imu.accel_bias_D() != last) ++moves;
      last = imu.accel_bias_D();
    }
    sum2 += imu.accel_bias_D().squaredNorm() / 3.0;
    ++runs;
  }
  // THEN after 4 s each axis has spread by 1e-3 sqrt(4) = 2e-3 m/s^2 (within 10 %: 900 axes)
  EXPECT_NEAR(std::sqrt(sum2 / runs), 2e-3, 2e-4);
  // and it moved 400 times in the 4000 samples, every 10 ms
  EXPECT_EQ(moves, 400);
}

TEST(ImuSensor, TheFlightControllerLevelsItsAttitudeToItsAccelerometer) {
  // GIVEN the BMI088's errors (its bias and misalignment tilt the gravity it measures), at rest
  RestingPlant rest(0.0);
  ImuParams p;
  p.attitude.heading_random_walk = 0.0;
  ImuSensor imu(p);
  core::ImuSample m;
  Eigen::Vector3d f_N = Eigen::Vector3d::Zero();  // over the last second (the noise averaged)
  for (int k = 0; k < 20000; ++k) {
    m = *imu.Poll(k * 0.001, rest.plant());
    if (k >= 19000) f_N += m.q_N_D * m.specific_force_D / 1000.0;
  }
  // THEN its attitude puts the measured specific force straight up, so the drone at rest does
  // not seem to accelerate horizontally (a flight controller's estimator does the same) ...
  EXPECT_LT(f_N.head<2>().norm(), 0.01);
  // ... which tilts it from the truth: by under 2 degrees for 0.03 m/s^2 of bias and 0.5 %
  // misalignment, and by more than the white noise alone would
  const Eigen::Quaterniond q_N_D_true(Eigen::Quaterniond(imu.R_N_W()) *
                                      rest.plant().state().q_W_D);
  const double tilt = Eigen::AngleAxisd(q_N_D_true.conjugate() * m.q_N_D).angle();
  EXPECT_GT(tilt, 1e-3);
  EXPECT_LT(tilt, 0.035);
  // and its heading is its own: 20 degrees from the base's (the default heading offset)
  EXPECT_NEAR(core::HeadingOf(m.q_N_D.toRotationMatrix()), p.attitude.heading_offset_rad, 0.02);
}

TEST(ImuSensor, TheIdealVelocityModelAddsTheVelocityInN) {
  ImuParams p = NoiseOnly();
  p.model = ImuModel::kIdealVelocity;
  p.rate_hz = 250.0;
  p.velocity_bias_mps = {0.02, -0.01, 0.0};
  ImuSensor imu(p);
  RestingPlant rest(0.4);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum2 = Eigen::Vector3d::Zero();
  int n = 0;
  for (int k = 0; k < 20000; ++k) {  // 20 s at 1 kHz: 5000 samples at 250 Hz
    const auto m = imu.Poll(k * 0.001, rest.plant());
    if (!m) continue;
    ASSERT_TRUE(m->v_N.has_value());
    const Eigen::Vector3d dv = *m->v_N - rest.plant().state().v_W;  // at rest, in any axes
    sum += dv;
    sum2 += dv.cwiseAbs2();
    ++n;
  }
  EXPECT_EQ(n, 5000);
  const Eigen::Vector3d mean = sum / n;
  // Mean within 4 standard errors (0.01 / sqrt(5000) = 1.4e-4) of the bias; spread 0.01.
  EXPECT_LT((mean - p.velocity_bias_mps).cwiseAbs().maxCoeff(), 6e-4);
  const Eigen::Vector3d sigma = (sum2 / n - mean.cwiseAbs2()).cwiseSqrt();
  EXPECT_NEAR(sigma.x(), 0.01, 0.0005);
  EXPECT_NEAR(sigma.z(), 0.01, 0.0005);
  // The MEMS model has no velocity to give
  EXPECT_FALSE(ImuSensor().Poll(0.0, rest.plant())->v_N.has_value());
}

TEST(ImuSensor, TheBarometerReadsTheHeightAboveBootAtItsRateWithItsNoise) {
  // GIVEN the barometer on (50 Hz, 0.1 m), without its drift, the drone resting on the ground
  ImuParams p;
  p.barometer.enabled = true;
  p.barometer.bias_random_walk = 0.0;
  ImuSensor imu(p);
  RestingPlant rest(0.2);
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  for (int k = 0; k < 20000; ++k) {  // 20 s at 1 kHz: 1000 barometer samples
    const auto m = imu.Poll(k * 0.001, rest.plant());
    ASSERT_TRUE(m);
    if (!m->baro_altitude_m) continue;
    sum += *m->baro_altitude_m;
    sum2 += *m->baro_altitude_m * *m->baro_altitude_m;
    EXPECT_EQ(m->baro_sigma_m, 0.1);
    ++n;
  }
  // THEN it reads 0 (the boot height) within 4 standard errors (0.1 / sqrt(1000) = 0.003 m),
  // with the configured spread
  EXPECT_EQ(n, 1000);
  EXPECT_LT(std::abs(sum / n), 0.013);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.1, 0.006);
}

TEST(ImuSensor, TurningTheBarometerOnLeavesTheImuSamplesAsTheyWere) {
  // Its noise has a generator of its own: a run with the barometer flies the same IMU.
  ImuParams without = ImuParams{}, with = ImuParams{};
  without.barometer.enabled = false;
  with.barometer.enabled = true;
  ImuSensor imu(without), imu_baro(with);
  RestingPlant rest(0.1);
  for (int k = 0; k < 3000; ++k) {
    const auto a = imu.Poll(k * 0.001, rest.plant());
    const auto b = imu_baro.Poll(k * 0.001, rest.plant());
    ASSERT_TRUE(a && b);
    ASSERT_EQ(a->specific_force_D, b->specific_force_D) << k;
    ASSERT_EQ(a->omega_D, b->omega_D) << k;
    ASSERT_EQ(a->q_N_D.coeffs(), b->q_N_D.coeffs()) << k;
    EXPECT_FALSE(a->baro_altitude_m.has_value());
  }
  with.barometer.rate_hz = 0.0;
  EXPECT_THAT(with.Validate(), ::testing::HasSubstr("barometer.rate_hz = 0"));
}

}  // namespace
}  // namespace cbfnav::sim
