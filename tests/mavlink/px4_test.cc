// PX4's conventions at the edge, each checked on a case worked out by hand.

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "cbfnav/mavlink/px4.h"

namespace cbfnav::mavlink::px4 {
namespace {

constexpr double kPi = std::numbers::pi;

void ExpectNear(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected, double tol = 1e-6) {
  EXPECT_TRUE(actual.isApprox(expected, tol) || (actual - expected).norm() < tol)
      << actual.transpose() << " vs " << expected.transpose();
}

TEST(Px4Modes, CustomModeCarriesMainAndSubModeInTheHighBytes) {
  // PX4's px4_custom_mode: bytes [reserved, reserved, main, sub].
  EXPECT_EQ(CustomMode(MainMode::kOffboard), 0x00060000u);
  EXPECT_EQ(CustomMode(MainMode::kAuto, AutoSubMode::kLand), 0x06040000u);
  EXPECT_EQ(ModeName(0x00060000u), "OFFBOARD");
  EXPECT_EQ(ModeName(0x03040000u), "AUTO.LOITER");
  EXPECT_EQ(ModeName(0x06040000u), "AUTO.LAND");
  const CommandLong set_mode = SetModeCommand(1, 1, MainMode::kOffboard);
  EXPECT_EQ(set_mode.command, 176);
  EXPECT_EQ(set_mode.param[0], 1.0f);  // MAV_MODE_FLAG_CUSTOM_MODE_ENABLED
  EXPECT_EQ(set_mode.param[1], 6.0f);  // PX4_CUSTOM_MAIN_MODE_OFFBOARD
  EXPECT_EQ(ArmCommand(1, 1, true).param[0], 1.0f);
  EXPECT_EQ(ArmCommand(1, 1, false).command, 400);
}

TEST(Px4Frames, TelemetryIsReadAsNedAndFrdWithoutFlips) {
  // GIVEN the vehicle yawed 90 degrees (nose east): q = (cos 45, 0, 0, sin 45), climbing at 1 m/s
  // (NED: vz = -1) while flying east at 2 m/s.
  AttitudeQuaternion a;
  a.q1 = static_cast<float>(std::cos(kPi / 4));
  a.q4 = static_cast<float>(std::sin(kPi / 4));
  a.yawspeed = 0.5f;
  LocalPositionNed p;
  p.vy = 2.0f;
  p.vz = -1.0f;
  const InertialSample s = InertialFromPx4(a, VelocityFromPx4(p), 3.0);
  // THEN the body's forward axis is east in N = NED, its right axis south, down stays down.
  ExpectNear(s.q_N_D * Eigen::Vector3d::UnitX(), {0, 1, 0});
  ExpectNear(s.q_N_D * Eigen::Vector3d::UnitY(), {-1, 0, 0});
  ExpectNear(s.q_N_D * Eigen::Vector3d::UnitZ(), {0, 0, 1});
  ExpectNear(s.v_N, {0, 2, -1});
  ExpectNear(s.omega_D, {0, 0, 0.5});  // yawing clockwise seen from above: +z in FRD
  EXPECT_EQ(s.stamp_s, 3.0);
}

TEST(Px4Frames, AnAccelerometerAtRestReadsMinusGravityAndIntegratesToZero) {
  // Level at rest, an accelerometer reads -g along z (FRD: up is -z).
  HighresImu imu;
  imu.zacc = -9.81f;
  imu.xgyro = 0.1f;
  const ImuReading reading = ImuFromPx4(imu);
  ExpectNear(reading.omega_D, {0.1, 0, 0});
  ExpectNear(VelocityIncrement(Eigen::Quaterniond::Identity(), reading.specific_force_D, 0.01),
             {0, 0, 0}, 1e-6);
  // Free fall: the accelerometer reads zero and the velocity grows downward (+z) at g.
  ExpectNear(VelocityIncrement(Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), 0.1),
             {0, 0, 0.981});
}

TEST(Px4Frames, ThePressureAltitudeIsReadOnlyWhenTheMessageUpdatesIt) {
  HighresImu imu;
  imu.pressure_alt = 490.25f;
  imu.fields_updated = 0x3F;  // accelerometer and gyroscope only: pressure_alt is stale
  EXPECT_FALSE(ImuFromPx4(imu).pressure_altitude_m.has_value());
  imu.fields_updated |= 2048;  // HIGHRES_IMU_UPDATED_PRESSURE_ALT
  ASSERT_TRUE(ImuFromPx4(imu).pressure_altitude_m.has_value());
  EXPECT_EQ(*ImuFromPx4(imu).pressure_altitude_m, 490.25);
  imu.pressure_alt = NAN;
  EXPECT_FALSE(ImuFromPx4(imu).pressure_altitude_m.has_value());
}

TEST(Px4Frames, WorldToNedIsAYawAndAnOffset) {
  // GIVEN W's x axis pointing east (heading 90 deg) and W's origin 5 m north, 1 m below home.
  WorldInNed world{kPi / 2, Eigen::Vector3d(5, 0, 1)};
  // A point 1 m along W's x is 1 m east of W's origin.
  ExpectNear(world.PositionToNed({1, 0, 0}), {5, 1, 1});
  // W's y axis (right of the base) is south; its z stays down.
  ExpectNear(world.VectorToNed({0, 1, 0}), {-1, 0, 0});
  ExpectNear(world.VectorToNed({0, 0, 1}), {0, 0, 1});
  // A drone aligned with W (R_W^D = I) has its nose east: q_NED_D is the 90 deg yaw.
  const Eigen::Quaterniond q_NED_D = world.AttitudeToNed(Eigen::Quaterniond::Identity());
  ExpectNear(q_NED_D * Eigen::Vector3d::UnitX(), {0, 1, 0});
  EXPECT_TRUE(world.AttitudeFromNed(q_NED_D).isApprox(Eigen::Quaterniond::Identity(), 1e-12));
}

TEST(Px4Frames, AttitudeSetpointsThatAreNotRotationsAreRefused) {
  SetAttitudeTarget s;
  s.q = {0.0f, 0.0f, 0.0f, 2.0f};  // norm 2: normalized, a 180 deg yaw
  ASSERT_TRUE(AttitudeSetpointFromPx4(s).has_value());
  ExpectNear(*AttitudeSetpointFromPx4(s) * Eigen::Vector3d::UnitX(), {-1, 0, 0});
  s.q = {0.0f, 0.0f, 0.0f, 0.0f};
  EXPECT_FALSE(AttitudeSetpointFromPx4(s).has_value());
  s.q = {NAN, 0.0f, 0.0f, 1.0f};
  EXPECT_FALSE(AttitudeSetpointFromPx4(s).has_value());
}

TEST(Px4Thrust, LinearModelIsAFractionOfTheMaximum) {
  const ThrustModel linear{40.0, 0.0};
  EXPECT_DOUBLE_EQ(ThrustToNewtons(0.5, linear), 20.0);
  EXPECT_DOUBLE_EQ(NewtonsToThrust(19.62, linear), 0.4905);  // 2 kg hovering: 19.62 N of 40
  EXPECT_DOUBLE_EQ(ThrustToNewtons(1.7, linear), 40.0);      // clamped to [0, 1]
  EXPECT_DOUBLE_EQ(NewtonsToThrust(100.0, linear), 1.0);
  EXPECT_DOUBLE_EQ(NewtonsToThrust(NAN, linear), 0.0);
  EXPECT_DOUBLE_EQ(NewtonsToThrust(-3.0, linear), 0.0);
}

TEST(Px4Thrust, CurvedModelAndItsInverse) {
  // k = 1: F = F_max u^2, so half the thrust command gives a quarter of the force.
  const ThrustModel square{40.0, 1.0};
  EXPECT_DOUBLE_EQ(ThrustToNewtons(0.5, square), 10.0);
  EXPECT_NEAR(NewtonsToThrust(10.0, square), 0.5, 1e-12);
  // k = 0.5, u = 0.4: F = 40 (0.5 0.4 + 0.5 0.16) = 11.2 N.
  const ThrustModel half{40.0, 0.5};
  EXPECT_NEAR(ThrustToNewtons(0.4, half), 11.2, 1e-12);
  EXPECT_NEAR(NewtonsToThrust(11.2, half), 0.4, 1e-12);
}

TEST(Px4Thrust, HoverThrustFixesTheMaximum) {
  // PX4's MPC_THR_HOVER = 0.5 on a 2 kg vehicle with a linear model: F_max = 2 9.81 / 0.5.
  const ThrustModel model = ThrustModel::FromHoverThrust(0.5, 2.0, 0.0);
  EXPECT_DOUBLE_EQ(model.max_thrust_N, 39.24);
  EXPECT_DOUBLE_EQ(NewtonsToThrust(19.62, model), 0.5);
  EXPECT_EQ(model.Validate(), "");
  const ThrustModel negative{-1.0, 0.0}, too_curved{10.0, 2.0};
  EXPECT_NE(negative.Validate().find("max_thrust_N = -1"), std::string::npos);
  EXPECT_NE(too_curved.Validate().find("curve_factor"), std::string::npos);
}

}  // namespace
}  // namespace cbfnav::mavlink::px4
