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

// Params whose drone stands on the base at (0.1, -0.05) m, 0.2 m above the pad, heading 0.2 rad.
AutopilotParams StandingOnTheBase() {
  AutopilotParams p;
  p.start_on_base.enabled = true;
  p.start_on_base.p_W_D_m = {0.1, -0.05, -0.2};
  p.start_on_base.yaw_rad = 0.2;
  return p;
}

// LevelAtRest, with the flight controller's heading at yaw_N in its own frame N.
ImuSample LevelAtRestHeading(double t, double yaw_N) {
  ImuSample s = LevelAtRest(t);
  s.q_N_D = Eigen::Quaterniond(YawRotation(yaw_N));
  return s;
}

TEST(Autopilot, AtTheEndOfTheAlignmentItAssumesItsPlaceOnAnUnseenBase) {
  // GIVEN a drone told where it stands on the base, whose flight controller says heading 0.7 rad
  Autopilot autopilot(StandingOnTheBase(), MakeSafetyFilter("cbf_qp"));
  for (int k = 0; k < 2000; ++k) {
    autopilot.OnImu(LevelAtRestHeading(0.001 * k, 0.7));
    // WHEN the markers are not seen THEN there is no base while it aligns
    ASSERT_FALSE(autopilot.navigator().Frame(RobotFrame::kBase).has_value()) << k;
  }
  // and when the alignment ends the base is where the drone was put: p_W_D, and R_W^N's heading
  // 0.2 - 0.7 = -0.5 rad
  autopilot.OnImu(LevelAtRestHeading(2.0, 0.7));
  const auto base = autopilot.navigator().Frame(RobotFrame::kBase);
  ASSERT_TRUE(base.has_value());
  EXPECT_FALSE(base->from_markers);
  EXPECT_NEAR((base->pose.p_F_D() - Eigen::Vector3d(0.1, -0.05, -0.2)).norm(), 0.0, 1e-6);
  EXPECT_NEAR(*autopilot.navigator().HeadingOffset(RobotFrame::kBase), -0.5, 1e-9);
  EXPECT_NEAR(HeadingOf(autopilot.navigator().StateIn(RobotFrame::kBase).R_i_D()), 0.2, 1e-9);
  // and take-off flies on it, centring toward the base's axis (x < 0, y > 0 in W) as it climbs
  autopilot.Step(2.0, 0.001);
  const MissionCommand& c = autopilot.mission_command();
  EXPECT_TRUE(c.pose_trusted);
  EXPECT_LT(autopilot.output().v_des_i.x(), 0.0);
  EXPECT_GT(autopilot.output().v_des_i.y(), 0.0);
  EXPECT_LT(autopilot.output().v_des_i.z(), 0.0);
}

TEST(Autopilot, WithoutItsPlaceOrWithTheBaseSeenItAssumesNothing) {
  // GIVEN the start on the base off THEN after the alignment there is still no base
  AutopilotParams off = StandingOnTheBase();
  off.start_on_base.enabled = false;
  Autopilot blind(off, MakeSafetyFilter("cbf_qp"));
  for (int k = 0; k <= 2000; ++k) blind.OnImu(LevelAtRest(0.001 * k));
  EXPECT_FALSE(blind.navigator().Frame(RobotFrame::kBase).has_value());
  // GIVEN it on, and a marker pose of the base at (0.3, 0, -0.2) while aligning
  Autopilot seen(StandingOnTheBase(), MakeSafetyFilter("cbf_qp"));
  for (int k = 0; k <= 2000; ++k) {
    seen.OnImu(LevelAtRest(0.001 * k));
    if (k == 1000) {
      RelativePoseMeasurement m;
      m.stamp_s = 1.0;
      m.base.valid = true;
      m.base.p_D_F = {-0.3, 0.0, 0.2};
      seen.OnPose(m);
    }
  }
  // THEN the base is the markers', not the assumed place
  const auto base = seen.navigator().Frame(RobotFrame::kBase);
  ASSERT_TRUE(base.has_value());
  EXPECT_TRUE(base->from_markers);
  EXPECT_NEAR(base->pose.p_F_D().x(), 0.3, 1e-3);
}

TEST(Autopilot, RefusesABadStartOnTheBase) {
  AutopilotParams p = StandingOnTheBase();
  p.start_on_base.position_sigma_m = 0.0;
  EXPECT_THAT(p.Validate(), ::testing::HasSubstr("start_on_base.position_sigma_m = 0"));
  p.start_on_base.position_sigma_m = 0.05;
  p.start_on_base.p_W_D_m.x() = std::nan("");
  EXPECT_THAT(p.Validate(), ::testing::HasSubstr("start_on_base.p_W_D_m"));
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
