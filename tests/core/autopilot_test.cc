// The onboard software as one unit: what it commands before it sees anything, on broken sensor
// data, and after landing.
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cbfnav/core/autopilot/autopilot.h"
#include "cbfnav/core/filters/safety_filter_registry.h"

namespace cbfnav::core {
namespace {

// The flight controller's sample of a level drone at rest: 1 g up, no rotation.
ImuSample LevelAtRest(double t) {
  ImuSample s;
  s.stamp_s = t;
  s.specific_force_D = {0.0, 0.0, -kGravity_mps2};
  return s;
}

// Params without the ground alignment, so a test's first step flies.
AutopilotParams NoAlignment() {
  AutopilotParams p;
  p.ground_alignment_s = 0.0;
  return p;
}

TEST(Autopilot, OnTheBaseWithoutMarkersItClimbs) {
  // GIVEN a level drone at rest that has not seen the markers yet
  Autopilot autopilot(NoAlignment(), MakeSafetyFilter("cbf_qp"));
  autopilot.OnImu(LevelAtRest(0.0));
  // WHEN the autopilot steps
  const AutopilotOutput& out = autopilot.Step(0.0, 0.001);
  // THEN the position loop ran and asks to climb at the box's speed (z-down: -0.1 m/s in W)
  EXPECT_TRUE(out.position_step);
  EXPECT_EQ(autopilot.mission().phase(), MissionPhase::kTakeOff);
  EXPECT_NEAR((out.v_des_i - Eigen::Vector3d(0.0, 0.0, -0.1)).norm(), 0.0, 1e-12);
  // and the force points up (tau_z < 0), so the rotors spin
  EXPECT_LT(out.velocity.tau_p_i.z(), 0.0);
  EXPECT_TRUE(out.rotor_speed_radps.allFinite());
  EXPECT_GT(out.rotor_speed_radps.minCoeff(), 0.0);
}

TEST(Autopilot, RunsThePositionLoopAtItsRate) {
  Autopilot autopilot(NoAlignment(), MakeSafetyFilter("cbf_qp"));  // 100 Hz
  int position_steps = 0;
  for (int k = 0; k < 1000; ++k) {  // one second at 1 kHz
    autopilot.OnImu(LevelAtRest(0.001 * k));
    position_steps += autopilot.Step(0.001 * k, 0.001).position_step ? 1 : 0;
  }
  EXPECT_EQ(position_steps, 100);
}

TEST(Autopilot, FliesTheFlightControllerTheClosedLoopTestsFly) {
  // GIVEN a velocity loop that may ask more thrust than the mixer's four rotors give
  AutopilotParams p = NoAlignment();
  p.flight.velocity.max_thrust_N = 4.0 * QuadXMixer(p.flight.mixer).max_rotor_thrust_N() + 1.0;
  ASSERT_EQ(p.flight.velocity.Validate(), "");  // each part alone is valid
  // THEN the autopilot refuses it as the FlightController does: it is that stack, not a copy
  const auto refused = ::testing::ThrowsMessage<std::invalid_argument>(
      ::testing::HasSubstr("velocity.max_thrust_N"));
  EXPECT_THAT([&] { FlightController{p.flight}; }, refused);
  EXPECT_THAT([&] { Autopilot(p, MakeSafetyFilter("cbf_qp")); }, refused);
  // AND with the same inputs both stacks command the same rotor speeds
  Autopilot autopilot(NoAlignment(), MakeSafetyFilter("cbf_qp"));
  autopilot.OnImu(LevelAtRest(0.0));
  const AutopilotOutput& out = autopilot.Step(0.0, 0.001);
  FlightController flight(NoAlignment().flight);
  const VelocityCommand velocity =
      flight.StepVelocity(autopilot.navigator().StateIn(RobotFrame::kBase).v_i, out.v_des_i, 0.01);
  const AttitudeCommand attitude =
      flight.StepAttitude(autopilot.navigator().StateIn(RobotFrame::kBase), velocity.tau_p_i,
                          out.yaw_setpoint_rad, 0.001);
  EXPECT_EQ(velocity.tau_p_i, out.velocity.tau_p_i);
  EXPECT_EQ(flight.Mix(attitude.thrust_N, attitude.torque_D).speed_radps, out.rotor_speed_radps);
}

TEST(Autopilot, StandsStillWhileItAlignsOnTheGround) {
  // GIVEN the default 2 s ground alignment
  Autopilot autopilot(AutopilotParams{}, MakeSafetyFilter("cbf_qp"));
  // WHEN it steps on a resting IMU THEN the motors stay off and no loop runs until 2 s ...
  int position_steps = 0;
  for (int k = 0; k < 2000; ++k) {
    autopilot.OnImu(LevelAtRest(0.001 * k));
    const AutopilotOutput& out = autopilot.Step(0.001 * k, 0.001);
    ASSERT_EQ(out.rotor_speed_radps, Eigen::Vector4d::Zero()) << k;
    position_steps += out.position_step ? 1 : 0;
  }
  EXPECT_EQ(position_steps, 0);
  // ... and the navigator has held the velocity at zero
  EXPECT_LT(autopilot.navigator().filter().v_N().norm(), 1e-3);
  autopilot.OnImu(LevelAtRest(2.0));
  EXPECT_TRUE(autopilot.Step(2.0, 0.001).position_step);  // then take-off begins
  EXPECT_GT(autopilot.output().rotor_speed_radps.minCoeff(), 0.0);
}

TEST(Autopilot, BrokenSensorDataNeverReachesTheMotors) {
  Autopilot autopilot(NoAlignment(), MakeSafetyFilter("cbf_qp"));
  for (int k = 0; k < 200; ++k) {
    ImuSample imu = LevelAtRest(0.001 * k);
    if (k % 3 == 0) imu.specific_force_D.x() = NAN;
    if (k % 5 == 0) imu.q_N_D.coeffs().setConstant(NAN);
    autopilot.OnImu(imu);
    RelativePoseMeasurement pose;
    pose.stamp_s = 0.001 * k;
    pose.base.valid = true;
    pose.base.p_D_F = Eigen::Vector3d(NAN, 0.0, 1.0);
    autopilot.OnPose(pose);
    const AutopilotOutput& out = autopilot.Step(0.001 * k, 0.001);
    // Every stage held on its own: the last line of defence at the motors never fired.
    ASSERT_FALSE(out.rotor_command_replaced) << k;
    ASSERT_TRUE(out.v_des_i.allFinite()) << k;
  }
  EXPECT_EQ(autopilot.rotor_command_replacements(), 0);
}

TEST(SafeRotorSpeeds, NeverTurnsTheMotorsOffInTheAir) {
  const Eigen::Vector4d last(500.0, 510.0, 505.0, 495.0);
  const Eigen::Vector4d hover(480.0, 480.0, 480.0, 480.0);
  RotorCommand usable;
  usable.speed_radps = Eigen::Vector4d::Constant(450.0);
  EXPECT_EQ(SafeRotorSpeeds(usable, &last, hover), usable.speed_radps);
  // A non-finite mixer output: the last usable speeds
  RotorCommand nan_speeds;
  nan_speeds.speed_radps << 500.0, NAN, 500.0, 500.0;
  EXPECT_EQ(SafeRotorSpeeds(nan_speeds, &last, hover), last);
  // The mixer's own answer to a non-finite request is zero thrust: not usable in the air either
  RotorCommand zeroed;
  zeroed.input_invalid = true;
  EXPECT_EQ(SafeRotorSpeeds(zeroed, &last, hover), last);
  // Before any usable command: the level hover
  EXPECT_EQ(SafeRotorSpeeds(zeroed, nullptr, hover), hover);
}

}  // namespace
}  // namespace cbfnav::core
