// The mission's phase machine: one GIVEN / WHEN / THEN test per transition, a walk over all guard
// combinations, the frame handover at detection, and pose loss in every phase.
#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cbfnav/core/filters/safety_filter_registry.h"
#include "cbfnav/core/mission/mission.h"

namespace cbfnav::core {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

Eigen::Matrix3d Yaw(double psi) { return Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()).matrix(); }

// A level drone at p_W_D with yaw psi_W in the base frame; a robot frame F at (R_W_F, p_W_F).
// Returns F seen from D, as the pose sensor reports it: R_D^F = R_W_D^T R_W_F,
// p_D^F = R_W_D^T (p_W_F - p_W_D).
StampedFramePose Seen(const Eigen::Vector3d& p_W_D, double psi_W, const Eigen::Matrix3d& R_W_F,
                      const Eigen::Vector3d& p_W_F, double stamp_s) {
  const Eigen::Matrix3d R_W_D = Yaw(psi_W);
  StampedFramePose seen;
  seen.pose.valid = true;
  seen.pose.q_D_F = Eigen::Quaterniond(R_W_D.transpose() * R_W_F);
  seen.pose.p_D_F = R_W_D.transpose() * (p_W_F - p_W_D);
  seen.stamp_s = stamp_s;
  return seen;
}

// The paper's setting 1: R_W^T1 and p_W^T1.
const Eigen::Matrix3d kR_W_T = (Eigen::Matrix3d() << 0, 1, 0, -1, 0, 0, 0, 0, 1).finished();
const Eigen::Vector3d kp_W_T(1.1, -0.1, -0.07);

class MissionTest : public ::testing::Test {
 protected:
  MissionTest() : mission_(MissionParams{}, MakeSafetyFilter("cbf_qp")) {}

  // The drone at p_W_D (yaw psi_W) at time t, seeing the base and, when asked, the target.
  MissionObservation At(double t, const Eigen::Vector3d& p_W_D, double psi_W = 0.0,
                        bool sees_target = false) const {
    MissionObservation obs;
    obs.t_s = t;
    obs.base = Seen(p_W_D, psi_W, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), t);
    if (sees_target) obs.target = Seen(p_W_D, psi_W, kR_W_T, kp_W_T, t);
    return obs;
  }

  // The drone at p_T_D with yaw psi_T in the target frame, seeing only the target.
  static MissionObservation InTarget(double t, const Eigen::Vector3d& p_T_D, double psi_T = 0.0) {
    MissionObservation obs;
    obs.t_s = t;
    // In T's own coordinates the target is the identity frame at the origin.
    obs.target = Seen(p_T_D, psi_T, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), t);
    return obs;
  }

  // Drives the mission into `phase` through its real transitions.
  void GoTo(MissionPhase phase) {
    mission_.Step(At(0.0, {0.0, 0.0, -1.2}));  // take-off -> ascending
    if (phase == MissionPhase::kAscending) return;
    mission_.Step(At(0.1, {0.6, 0.0, -1.2}, 0.0, true));  // -> approaching
    if (phase == MissionPhase::kApproaching) return;
    mission_.Step(InTarget(0.2, {0.03, 0.0, -1.75}, 2.0 * kDeg));  // -> landing
    if (phase == MissionPhase::kLanding) return;
    mission_.Step(InTarget(0.3, {0.0, 0.0, -0.36}));  // -> touchdown
  }

  Mission mission_;
};

TEST_F(MissionTest, TakeOffClimbsBlindUntilTheBaseIsSeen) {
  // GIVEN a drone on the base that sees nothing yet
  MissionObservation obs;
  obs.t_s = 0.0;
  // WHEN the mission steps
  const MissionCommand& c = mission_.Step(obs);
  // THEN it climbs at the box's vertical limit (z-down: -0.1 m/s), unfiltered, in take-off
  EXPECT_EQ(c.phase, MissionPhase::kTakeOff);
  EXPECT_EQ(c.u, Eigen::Vector3d(0.0, 0.0, -0.1));
  EXPECT_FALSE(c.filtered);
  EXPECT_EQ(c.pose_loss, PoseLossResponse::kClimb);  // the log says what it flies
}

TEST_F(MissionTest, TakeOffCentresOverTheBaseUnderTheVcbfBelowTheTakeOffAltitude) {
  // GIVEN the base tracked 0.5 m below, the drone 0.05 m forward of it
  const MissionCommand& c = mission_.Step(At(0.0, {0.05, 0.0, -0.5}));
  // THEN still take-off: filtered, climbing, moving back over the base (u_x < 0)
  EXPECT_EQ(c.phase, MissionPhase::kTakeOff);
  EXPECT_TRUE(c.filtered);
  ASSERT_TRUE(c.h_v.has_value());
  EXPECT_LT(c.u.z(), 0.0);
  EXPECT_LT(c.u.x(), 0.0);
}

TEST_F(MissionTest, TakeOffToAscendingAtTheTakeOffAltitude) {
  // GIVEN the base tracked; WHEN the drone is 1.0 m above it (the take-off altitude)
  const MissionCommand& c = mission_.Step(At(0.0, {0.0, 0.0, -1.0}));
  // THEN it switches to ascending and flies the a-priori direction, clipped to the box
  EXPECT_TRUE(c.switched);
  EXPECT_EQ(c.phase, MissionPhase::kAscending);
  EXPECT_EQ(c.frame, VelocityFrame::kBody);
  EXPECT_NEAR((c.u - Eigen::Vector3d(0.1, 0.0, 0.0)).norm(), 0.0, 1e-12);
  ASSERT_EQ(mission_.switches().size(), 1u);
  EXPECT_EQ(mission_.switches()[0].from, MissionPhase::kTakeOff);
}

TEST_F(MissionTest, AscendingAtTheConeEdgeSlowsAndClimbs) {
  GoTo(MissionPhase::kAscending);
  // GIVEN the camera 25 degrees off the base's vertical (the edge of the 50 degree cone): the
  // camera is at p_D^C = [-0.1, 0, 0.1], so at altitude 1.0 m it is 0.9 m above the base and
  // the edge is 0.9 tan(25 deg) = 0.42 m ahead of the base.
  const double camera_x = 0.9 * std::tan(25.0 * kDeg);
  const MissionCommand& c = mission_.Step(At(1.0, {camera_x + 0.1, 0.0, -1.0}));
  // THEN the VCBF holds the forward speed below the box limit and commands a climb
  EXPECT_EQ(c.phase, MissionPhase::kAscending);
  ASSERT_TRUE(c.h_v.has_value());
  EXPECT_NEAR(*c.h_v, 0.0, 1e-9);
  EXPECT_LT(c.u.x(), 0.1 - 1e-3);
  EXPECT_LT(c.u.z(), -1e-3);
}

TEST_F(MissionTest, DetectionHandsOverToTheTargetFrameWithThePaperSwitchingRule) {
  GoTo(MissionPhase::kAscending);
  // GIVEN ascending at 1.2 m over the base, 0.6 m along W's x axis
  // WHEN the target comes into view
  const MissionCommand& c = mission_.Step(At(1.0, {0.6, 0.0, -1.2}, 0.0, true));
  // THEN the mission is in the target frame, with the DCBF set from the switching state:
  // p_T = (R_W^T)^T (p_W_D - p_W^T) = [[0,-1,0],[1,0,0],[0,0,1]] [-0.5, 0.1, -1.13]
  //     = [-0.1, -0.5, -1.13]; below the 1.75 m focus altitude, so K2 = 0 and
  // K1 = 1 / (0.1^2 + 0.5^2) = 3.846.
  EXPECT_TRUE(c.switched);
  EXPECT_EQ(c.phase, MissionPhase::kApproaching);
  EXPECT_EQ(c.frame, VelocityFrame::kTarget);
  EXPECT_EQ(c.heading_frame, HeadingFrame::kTarget);
  const PhaseSwitch& s = mission_.switches().back();
  EXPECT_NEAR((s.p_T_D - Eigen::Vector3d(-0.1, -0.5, -1.13)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(s.dcbf.K1, 1.0 / 0.26, 1e-9);
  EXPECT_EQ(s.dcbf.K2, 0.0);
  EXPECT_EQ(s.dcbf.K3, 1.75);
  // Below the plane z_T = -1.75 the drone is unsafe (h_d = 1.13 - 1.75 < 0): it climbs.
  ASSERT_TRUE(c.h_d.has_value());
  EXPECT_NEAR(*c.h_d, -0.62, 1e-9);
  EXPECT_LT(c.u.z(), 0.0);
}

TEST_F(MissionTest, DetectionAboveTheFocusAltitudeRaisesTheFunnel) {
  GoTo(MissionPhase::kAscending);
  const MissionCommand& c = mission_.Step(At(1.0, {0.6, 0.0, -2.07}, 0.0, true));
  // p_T.z = -2.07 + 0.07 = -2.0: K2 = -e (-2.0 + 1.75) = 0.25 e, and h_d = 0 at the peak.
  EXPECT_EQ(c.phase, MissionPhase::kApproaching);
  EXPECT_NEAR(mission_.dcbf_params().K2, 0.25 * std::numbers::e, 1e-9);
  EXPECT_NEAR(*c.h_d, 0.0, 1e-9);
}

TEST_F(MissionTest, ApproachingNeedsBothTheFocusBallAndTheHeading) {
  GoTo(MissionPhase::kApproaching);
  // GIVEN in the focus ball but 10 degrees off the target's heading: stays approaching
  EXPECT_EQ(mission_.Step(InTarget(1.0, {0.05, 0.0, -1.75}, 10.0 * kDeg)).phase,
            MissionPhase::kApproaching);
  // GIVEN aligned but 0.15 m from the focus point: stays approaching
  EXPECT_EQ(mission_.Step(InTarget(1.1, {0.15, 0.0, -1.75}, 0.0)).phase,
            MissionPhase::kApproaching);
  // WHEN both hold THEN landing, with the DCBF re-parameterized for the 0.35 m landing altitude;
  // 5 cm from the axis is inside the 0.2 m minimum ring, so K1 = 1 / 0.2^2 (not 1 / 0.05^2)
  const MissionCommand& c = mission_.Step(InTarget(1.2, {0.05, 0.0, -1.8}, -3.0 * kDeg));
  EXPECT_EQ(c.phase, MissionPhase::kLanding);
  EXPECT_NEAR(mission_.dcbf_params().K1, 25.0, 1e-9);
  ASSERT_TRUE(c.h_d.has_value());
  EXPECT_GT(*c.h_d, 0.0);  // inside the ring: strictly safe at the switch
  EXPECT_NEAR(mission_.dcbf_params().K2, -std::numbers::e * (-1.8 + 0.35), 1e-9);
  EXPECT_EQ(mission_.dcbf_params().K3, 0.35);
}

TEST_F(MissionTest, ApproachingFliesTowardTheFocusPoint) {
  GoTo(MissionPhase::kApproaching);
  // 0.5 m along T's x and 0.05 m above the focus altitude: the attractive nominal
  // K (p_focus - p_T) = 1.2 [-0.5, 0, 0.05] points back over the target (x < 0).
  const MissionCommand& c = mission_.Step(InTarget(1.0, {0.5, 0.0, -1.8}));
  EXPECT_NEAR((c.u_nom - Eigen::Vector3d(-0.6, 0.0, 0.06)).norm(), 0.0, 1e-12);
  EXPECT_LT(c.u.x(), 0.0);
}

TEST_F(MissionTest, LandingDescendsVerticallyToTheLandingRegionThenTouchdown) {
  GoTo(MissionPhase::kLanding);
  // Straight above the target at 1 m: descend (u_z > 0 in z-down)
  const MissionCommand& descend = mission_.Step(InTarget(1.0, {0.0, 0.0, -1.0}));
  EXPECT_EQ(descend.phase, MissionPhase::kLanding);
  EXPECT_GT(descend.u.z(), 0.05);
  // Within 2 cm of the 0.35 m landing altitude: touchdown
  EXPECT_EQ(mission_.Step(InTarget(2.0, {0.0, 0.0, -0.38})).phase, MissionPhase::kLanding);
  EXPECT_EQ(mission_.Step(InTarget(3.0, {0.0, 0.0, -0.365})).phase, MissionPhase::kTouchdown);
}

TEST_F(MissionTest, LandingAbortsToTheFocusRegionWhenTheTargetIsLost) {
  GoTo(MissionPhase::kLanding);
  MissionObservation obs = InTarget(1.0, {0.0, 0.0, -1.0});
  mission_.Step(obs);
  // WHEN the target pose is older than the timeout: hold, still landing
  obs.t_s = 1.0 + mission_.params().pose_timeout_s + 0.01;
  const MissionCommand& held = mission_.Step(obs);
  EXPECT_EQ(held.phase, MissionPhase::kLanding);
  EXPECT_EQ(held.pose_loss, PoseLossResponse::kHold);
  EXPECT_EQ(held.u, Eigen::Vector3d::Zero());
  // WHEN it is older than landing_loss_abort_s
  obs.t_s = 1.0 + mission_.params().landing_loss_abort_s + 0.01;
  const MissionCommand& c = mission_.Step(obs);
  // THEN back to approaching, with the focus-altitude plane (the drone is below it: K2 = 0),
  // climbing (the pose is older than climb_after_s too) until the target is seen again
  EXPECT_EQ(c.phase, MissionPhase::kApproaching);
  EXPECT_EQ(mission_.dcbf_params().K3, 1.75);
  EXPECT_EQ(mission_.dcbf_params().K2, 0.0);
  EXPECT_EQ(c.pose_loss, PoseLossResponse::kClimb);
  EXPECT_LT(c.u.z(), 0.0);
}

TEST_F(MissionTest, TouchdownDescendsDetectsContactAndRampsTheThrustDown) {
  GoTo(MissionPhase::kTouchdown);
  const MissionParams& p = mission_.params();
  MissionObservation obs;  // no pose needed any more
  double t = 1.0;
  obs.t_s = t;
  obs.v_D = {0.0, 0.0, 0.1};  // descending
  const MissionCommand& c = mission_.Step(obs);
  EXPECT_EQ(c.u, Eigen::Vector3d(0.0, 0.0, p.touchdown_speed_mps));
  EXPECT_EQ(c.thrust_scale, 1.0);
  // The feet touch: no vertical motion for the detection time, then the thrust ramps down
  obs.v_D.setZero();
  for (; t < 1.0 + p.land_detect_time_s; t += 0.01) {
    obs.t_s = t;
    EXPECT_EQ(mission_.Step(obs).thrust_scale, 1.0);
  }
  const double contact = t + 0.01;
  obs.t_s = contact;
  mission_.Step(obs);
  obs.t_s = contact + 0.5 * p.thrust_ramp_s;
  EXPECT_NEAR(mission_.Step(obs).thrust_scale, 0.5, 0.02);
  obs.t_s = contact + p.thrust_ramp_s + 0.02;
  const MissionCommand& landed = mission_.Step(obs);
  EXPECT_EQ(landed.phase, MissionPhase::kLanded);
  EXPECT_EQ(landed.thrust_scale, 0.0);
}

TEST_F(MissionTest, LandingAbortsWhenTheDroneLeavesTheFunnel) {
  GoTo(MissionPhase::kLanding);  // the ring radius is the 0.2 m floor: K1 = 25
  // GIVEN inside 1.25 ring radii (0.25 m): still landing
  EXPECT_EQ(mission_.Step(InTarget(1.0, {0.24, 0.0, -1.0})).phase, MissionPhase::kLanding);
  // WHEN blown out to 0.26 m, where the DCBF pushes away from the axis, for funnel_abort_delay_s
  // THEN back to approaching, to re-centre at the focus altitude
  EXPECT_EQ(mission_.Step(InTarget(1.1, {0.0, 0.26, -1.0})).phase, MissionPhase::kLanding);
  EXPECT_EQ(mission_.Step(InTarget(1.29, {0.0, 0.26, -1.0})).phase, MissionPhase::kLanding);
  EXPECT_EQ(mission_.Step(InTarget(1.35, {0.0, 0.26, -1.0})).phase, MissionPhase::kApproaching);
  EXPECT_EQ(mission_.dcbf_params().K3, 1.75);
}

TEST_F(MissionTest, OneStrayPoseOutsideTheFunnelDoesNotAbortTheLanding) {
  GoTo(MissionPhase::kLanding);
  // GIVEN one wrong detection 0.4 m off the axis between good poses on the axis
  EXPECT_EQ(mission_.Step(InTarget(1.0, {0.4, 0.0, -1.0})).phase, MissionPhase::kLanding);
  EXPECT_EQ(mission_.Step(InTarget(1.1, {0.0, 0.0, -1.0})).phase, MissionPhase::kLanding);
  // THEN the timer restarts: a second stray pose later is again only one frame
  EXPECT_EQ(mission_.Step(InTarget(1.25, {0.4, 0.0, -1.0})).phase, MissionPhase::kLanding);
  EXPECT_EQ(mission_.Step(InTarget(1.3, {0.0, 0.0, -1.0})).phase, MissionPhase::kLanding);
}

TEST_F(MissionTest, TouchdownCentresBeforeItDescends) {
  GoTo(MissionPhase::kLanding);
  // Reaching the landing region 3 cm off the axis: hold the altitude and move over the target
  const MissionCommand& off = mission_.Step(InTarget(1.0, {0.03, 0.0, -0.36}));
  EXPECT_EQ(off.phase, MissionPhase::kTouchdown);
  EXPECT_EQ(off.u.z(), 0.0);
  EXPECT_LT(off.u.x(), 0.0);
  // within 1 cm: descend, and keep descending even if a gust pushes it out again
  EXPECT_GT(mission_.Step(InTarget(1.1, {0.005, 0.0, -0.36})).u.z(), 0.0);
  EXPECT_GT(mission_.Step(InTarget(1.2, {0.03, 0.0, -0.34})).u.z(), 0.0);
}

TEST_F(MissionTest, HoppingOnTheFeetCountsAsContact) {
  GoTo(MissionPhase::kTouchdown);
  MissionObservation obs;
  obs.t_s = 1.0;
  obs.v_D = {0.0, 0.0, 0.1};  // descending
  mission_.Step(obs);
  // The feet hit the platform and the drone bounces: rising, never still, never descending.
  bool ramping = false;
  for (double t = 1.01; t < 1.6 && !ramping; t += 0.01) {
    obs.t_s = t;
    obs.v_D = {0.0, 0.0, -0.04 - 0.02 * std::sin(40.0 * t)};
    ramping = mission_.Step(obs).thrust_scale < 1.0;
  }
  EXPECT_TRUE(ramping);
}

TEST_F(MissionTest, HoveringBeforeTheDescentIsNotContact) {
  GoTo(MissionPhase::kTouchdown);
  MissionObservation obs;
  for (double t = 1.0; t < 3.0; t += 0.01) {  // never seen descending: no contact
    obs.t_s = t;
    EXPECT_EQ(mission_.Step(obs).thrust_scale, 1.0);
  }
}

TEST_F(MissionTest, ArrivingStillSinkingThenCentringIsNotContact) {
  GoTo(MissionPhase::kLanding);
  // GIVEN the landing region reached 3 cm off the axis, still sinking at 0.06 m/s (> half the
  // touchdown speed) from the landing phase
  MissionObservation obs = InTarget(1.0, {0.03, 0.0, -0.36});
  obs.v_D = {0.0, 0.0, 0.06};
  ASSERT_EQ(mission_.Step(obs).phase, MissionPhase::kTouchdown);
  // WHEN it stops sinking and hovers there for 2 s, centring (not yet within 1 cm)
  for (double t = 1.01; t < 3.0; t += 0.01) {
    obs = InTarget(t, {0.03, 0.0, -0.36});
    const MissionCommand& c = mission_.Step(obs);
    // THEN it holds the altitude with full thrust: only a commanded descent can end in contact
    ASSERT_EQ(c.u.z(), 0.0);
    ASSERT_EQ(c.thrust_scale, 1.0) << "at t = " << t;
  }
}

TEST_F(MissionTest, PoseLossInAscendingHoldsThenClimbsUpToTheCeiling) {
  GoTo(MissionPhase::kAscending);
  MissionObservation obs = At(1.0, {0.3, 0.0, -1.2});
  mission_.Step(obs);
  const MissionParams& p = mission_.params();
  obs.t_s = 1.0 + p.pose_timeout_s + 0.01;
  EXPECT_EQ(mission_.Step(obs).pose_loss, PoseLossResponse::kHold);
  EXPECT_EQ(mission_.Step(obs).u, Eigen::Vector3d::Zero());
  obs.t_s = 1.0 + p.climb_after_s + 0.01;
  const MissionCommand& climb = mission_.Step(obs);
  EXPECT_EQ(climb.pose_loss, PoseLossResponse::kClimb);
  EXPECT_EQ(climb.u, Eigen::Vector3d(0.0, 0.0, -0.1));
  EXPECT_EQ(climb.phase, MissionPhase::kAscending);
  // At the ceiling it holds instead
  obs = At(5.0, {0.3, 0.0, -p.max_altitude_m - 0.1});
  mission_.Step(obs);
  obs.t_s = 5.0 + p.climb_after_s + 0.01;
  EXPECT_EQ(mission_.Step(obs).pose_loss, PoseLossResponse::kHold);
}

TEST_F(MissionTest, PoseLossInApproachingHoldsThenClimbs) {
  GoTo(MissionPhase::kApproaching);
  MissionObservation obs = InTarget(1.0, {0.3, 0.0, -1.5});
  mission_.Step(obs);
  obs.t_s = 1.0 + mission_.params().pose_timeout_s + 0.01;
  EXPECT_EQ(mission_.Step(obs).u, Eigen::Vector3d::Zero());
  obs.t_s = 1.0 + mission_.params().climb_after_s + 0.01;
  const MissionCommand& c = mission_.Step(obs);
  EXPECT_EQ(c.phase, MissionPhase::kApproaching);
  EXPECT_EQ(c.pose_loss, PoseLossResponse::kClimb);
  EXPECT_EQ(c.u, Eigen::Vector3d(0.0, 0.0, -0.1));
}

TEST_F(MissionTest, AnInvalidPoseNeverBecomesANonFiniteCommand) {
  GoTo(MissionPhase::kAscending);
  MissionObservation obs = At(1.0, {0.3, 0.0, -1.2});
  obs.base->pose.p_D_F.x() = NAN;  // a sensor that says valid but returns NaN
  const MissionCommand& c = mission_.Step(obs);
  EXPECT_TRUE(c.u.allFinite());
  EXPECT_EQ(c.filter.status, FilterStatus::kInvalidInput);
  EXPECT_EQ(c.u, Eigen::Vector3d::Zero());
}

TEST(MissionParams, RejectsOutOfRangeValuesByName) {
  MissionParams p;
  p.landing_altitude_m = 2.0;  // above the focus altitude
  EXPECT_THAT(p.Validate(), ::testing::HasSubstr("focus_altitude_m = 1.75: expected a number in [2"));
  p = {};
  p.v_max_mps.y() = 0.0;
  EXPECT_THAT(p.Validate(), ::testing::HasSubstr("v_max_mps"));
  p = {};
  p.vcbf.theta_f_rad = 0.0;
  EXPECT_THAT(p.Validate(), ::testing::HasSubstr("vcbf.theta_f_rad"));
  EXPECT_THROW(Mission(p, MakeSafetyFilter("cbf_qp")), std::invalid_argument);
}

TEST(YawOfBodyIn, IsTheBodysHeadingInTheFrame) {
  // A drone yawed +30 degrees in F (nose toward F's +y side) sees F rotated by -30 degrees.
  FramePose f;
  f.q_D_F = Eigen::Quaterniond(Yaw(30.0 * kDeg).transpose());
  EXPECT_NEAR(YawOfBodyIn(f), 30.0 * kDeg, 1e-12);
}

// Every phase, every combination of the boolean guards, the altitude on both sides of the
// take-off threshold: the machine moves at most one phase forward, only along its edges, and
// never leaves the landed phase.
TEST(NextPhase, WalksAllGuardCombinations) {
  const MissionPhase phases[] = {MissionPhase::kTakeOff,     MissionPhase::kAscending,
                                 MissionPhase::kApproaching, MissionPhase::kLanding,
                                 MissionPhase::kTouchdown,   MissionPhase::kLanded};
  int visited = 0;
  for (MissionPhase phase : phases) {
    for (int bits = 0; bits < (1 << 9); ++bits) {
      MissionGuardValues g;
      g.takeoff_altitude_m = 1.0;
      g.base_fresh = bits & 1;
      g.target_fresh = bits & 2;
      g.in_focus_region = bits & 4;
      g.heading_aligned = bits & 8;
      g.in_landing_region = bits & 16;
      g.thrust_ramp_done = bits & 32;
      g.altitude_over_base_m = (bits & 64) ? 1.2 : 0.8;
      g.outside_landing_funnel = bits & 128;
      g.target_lost_in_landing = bits & 256;
      const MissionPhase next = NextPhase(phase, g);
      ++visited;
      switch (phase) {
        case MissionPhase::kTakeOff:
          EXPECT_EQ(next == MissionPhase::kAscending, g.base_fresh && (bits & 64));
          break;
        case MissionPhase::kAscending:
          EXPECT_EQ(next == MissionPhase::kApproaching, g.target_fresh);
          break;
        case MissionPhase::kApproaching:
          EXPECT_EQ(next == MissionPhase::kLanding,
                    g.target_fresh && g.in_focus_region && g.heading_aligned);
          break;
        case MissionPhase::kLanding:
          if (g.target_lost_in_landing || g.outside_landing_funnel) {
            EXPECT_EQ(next, MissionPhase::kApproaching);
          } else {
            EXPECT_EQ(next == MissionPhase::kTouchdown, g.target_fresh && g.in_landing_region);
          }
          break;
        case MissionPhase::kTouchdown:
          EXPECT_EQ(next == MissionPhase::kLanded, g.thrust_ramp_done);
          break;
        case MissionPhase::kLanded:
          EXPECT_EQ(next, MissionPhase::kLanded);
          break;
      }
      const int step = static_cast<int>(next) - static_cast<int>(phase);
      EXPECT_TRUE(step == 0 || step == 1 ||
                  (phase == MissionPhase::kLanding && next == MissionPhase::kApproaching));
    }
  }
  EXPECT_EQ(visited, 6 * 512);
}

}  // namespace
}  // namespace cbfnav::core
