// The offboard app's edge: PX4 telemetry into the autopilot, the autopilot's output into
// SET_ATTITUDE_TARGET, and the vehicle file, each on a case checked by hand.

#include <cmath>
#include <fstream>
#include <numbers>

#include <gtest/gtest.h>

#include "cbfnav/core/filters/safety_filter_registry.h"
#include "offboard_adapter.h"
#include "px4_link_config.h"

namespace cbfnav::app {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(OffboardAdapter, TelemetryBecomesTheAutopilotsImuSampleUnchanged) {
  mavlink::px4::ImuReading reading;
  reading.specific_force_D = {0.1, -0.2, -9.8};
  reading.omega_D = {0.1, 0.2, 0.3};
  const Eigen::Quaterniond q_N_D(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()));
  const core::ImuSample imu =
      ToAutopilotImu(reading, q_N_D, 2.5, Eigen::Vector3d(1, 2, 3), 0.05);
  EXPECT_EQ(imu.stamp_s, 2.5);
  EXPECT_TRUE(imu.q_N_D.isApprox(q_N_D));
  EXPECT_EQ(imu.specific_force_D, reading.specific_force_D);
  EXPECT_EQ(imu.omega_D, reading.omega_D);
  ASSERT_TRUE(imu.v_N.has_value());
  EXPECT_EQ(*imu.v_N, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(imu.v_N_sigma_mps, 0.05);
  EXPECT_FALSE(ToAutopilotImu(reading, q_N_D, 2.5, std::nullopt, 0.05).v_N.has_value());
}

TEST(OffboardAdapter, TheBarometerIsZeroedOnTheMeanOfItsFirstReadings) {
  // GIVEN a field 488 m above sea level and readings of 488.1, 487.9, 488.3 m on the ground
  BarometerZero zero(3);
  EXPECT_FALSE(zero.HeightAboveBoot(488.1).has_value());  // forming: not fused
  EXPECT_FALSE(zero.HeightAboveBoot(NAN).has_value());    // not counted either
  EXPECT_FALSE(zero.HeightAboveBoot(487.9).has_value());
  EXPECT_FALSE(zero.ready());
  EXPECT_FALSE(zero.HeightAboveBoot(488.3).has_value());
  EXPECT_TRUE(zero.ready());
  // THEN the boot altitude is their mean, 488.1 m: 490.1 m is 2 m above the boot point
  ASSERT_TRUE(zero.HeightAboveBoot(490.1).has_value());
  EXPECT_NEAR(*zero.HeightAboveBoot(490.1), 2.0, 1e-9);
  EXPECT_NEAR(*zero.HeightAboveBoot(487.6), -0.5, 1e-9);
  EXPECT_FALSE(zero.HeightAboveBoot(INFINITY).has_value());
  EXPECT_THROW(BarometerZero(0), std::invalid_argument);
  // and the autopilot's sample carries it with its sigma
  const core::ImuSample imu = ToAutopilotImu(mavlink::px4::ImuReading{},
                                             Eigen::Quaterniond::Identity(), 1.0, std::nullopt,
                                             0.05, 2.0, 0.1);
  ASSERT_TRUE(imu.baro_altitude_m.has_value());
  EXPECT_EQ(*imu.baro_altitude_m, 2.0);
  EXPECT_EQ(imu.baro_sigma_m, 0.1);
}

TEST(OffboardAdapter, SetAttitudeTargetCarriesWxyzThrustAndIgnoresRates) {
  AttitudeSetpoint s = IdleSetpoint(kPi / 2);  // nose east
  s.normalized = 0.42;
  const mavlink::SetAttitudeTarget m = ToSetAttitudeTarget(s, 12.3456, 1, 1);
  EXPECT_EQ(m.time_boot_ms, 12346u);
  EXPECT_FLOAT_EQ(m.q[0], static_cast<float>(std::cos(kPi / 4)));  // w first
  EXPECT_FLOAT_EQ(m.q[3], static_cast<float>(std::sin(kPi / 4)));  // then x, y, z
  EXPECT_FLOAT_EQ(m.thrust, 0.42f);
  EXPECT_EQ(m.type_mask, 7);  // body roll, pitch and yaw rates ignored
  EXPECT_EQ(IdleSetpoint(0.3).normalized, 0.0);
}

TEST(OffboardAdapter, TheAutopilotsForceBecomesAnAttitudeInNedAndANormalizedThrust) {
  // GIVEN an autopilot that has seen no marker yet, on a vehicle at rest whose nose points east
  // (yaw 90 deg in NED): frame i is then N itself (no heading offset known), R_N^i = I.
  core::AutopilotParams params;
  params.ground_alignment_s = 0.0;
  core::Autopilot autopilot(params, core::MakeSafetyFilter("cbf_qp", {}));
  core::ImuSample imu;
  imu.q_N_D = Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()));
  imu.specific_force_D = {0.0, 0.0, -core::kGravity_mps2};
  for (int k = 0; k < 10; ++k) {
    imu.stamp_s = 0.01 * k;
    autopilot.OnImu(imu);
  }
  const core::AutopilotOutput& out = autopilot.Step(0.1, 0.01);
  const mavlink::px4::ThrustModel model{40.0, 0.0};
  const AttitudeSetpoint s = SetpointFromAutopilot(autopilot, out, imu.q_N_D, model);
  // THEN the attitude is DesiredRotation(tau, psi) in N (the tracker's force is nearly vertical:
  // level, nose east), the thrust |tau| and u = |tau| / 40 N.
  const Eigen::Matrix3d expected = core::DesiredRotation(out.velocity.tau_p_i, out.yaw_setpoint_rad);
  EXPECT_TRUE(s.q_N_des.toRotationMatrix().isApprox(expected, 1e-9));
  // The heading setpoint starts at the drone's heading and turns at most 30 deg/s (0.3 deg a step).
  EXPECT_NEAR(out.yaw_setpoint_rad, kPi / 2, 0.01);
  EXPECT_NEAR(s.thrust_N, out.velocity.tau_p_i.norm(), 1e-12);
  EXPECT_NEAR(s.normalized, s.thrust_N / 40.0, 1e-12);
  EXPECT_GT(s.thrust_N, 0.0);
}

TEST(VehicleFile, TheShippedFileLoadsAndBadValuesNameTheirKey) {
  const Px4LinkConfig c = LoadPx4LinkConfig(std::string(CBFNAV_SOURCE_DIR) + "/configs/px4/x500.yaml");
  EXPECT_NEAR(c.thrust.max_thrust_N, 34.194, 1e-9);
  EXPECT_EQ(c.vehicle.offboard_loss_timeout_s, 1.0);
  EXPECT_NEAR(c.vehicle.heading_rad, 30.0 * kPi / 180.0, 1e-12);
  EXPECT_TRUE(c.offboard.fuse_barometer);
  EXPECT_EQ(c.offboard.barometer_sigma_m, 0.1);
  EXPECT_EQ(c.offboard.barometer_zero_samples, 25);
  EXPECT_EQ(c.vehicle.field_elevation_m, 488.0);
  const std::string path = ::testing::TempDir() + "/bad_vehicle.yaml";
  const auto expect_error = [&](const std::string& text, const std::string& needle) {
    std::ofstream(path) << text;
    try {
      LoadPx4LinkConfig(path);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error("thrust_model: {max_thrust_N: -3}\n", "thrust_model.max_thrust_N = -3: expected a number in");
  expect_error("offboard: {telemetry_timout_s: 1}\n", "offboard.telemetry_timout_s: unknown key");
  expect_error("vehicle: {offboard_loss_timeout_s: abc}\n", "vehicle.offboard_loss_timeout_s");
  expect_error("thrust_model: {max_thrust_N: 30, hover_thrust: 0.5}\n", "give one");
  expect_error("link: {}\n", "link: unknown key");
  expect_error("offboard: {command_attempts: 0}\n",
               "offboard.command_attempts = 0: expected a number in [1, 100]");
  expect_error("offboard: {barometer_sigma_m: 0}\n",
               "offboard.barometer_sigma_m = 0: expected a number in [0.001, 100]");
  expect_error("offboard: {barometer_zero_samples: 0}\n", "offboard.barometer_zero_samples = 0");
  // The hover-thrust form: F_max = m g / u_h.
  std::ofstream(path) << "thrust_model: {hover_thrust: 0.5, mass_kg: 2.0}\n";
  EXPECT_NEAR(LoadPx4LinkConfig(path).thrust.max_thrust_N, 39.24, 1e-9);
}

}  // namespace
}  // namespace cbfnav::app
