// The mission's phase machine: one GIVEN / WHEN / THEN test per transition, a hand-written
// transition table, the frame handover at detection, and pose loss in every phase.
#include <cmath>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cbfnav/core/filters/safety_filter_registry.h"
#include "cbfnav/core/mission/mission.h"

namespace cbfnav::core {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

Eigen::Matrix3d Yaw(double psi) { return Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()).matrix(); }

// A drone at p_W_D with attitude R_W_D in the base frame; a robot frame F at (R_W_F, p_W_F).
// Returns F seen from D, as the pose sensor reports it: R_D^F = R_W_D^T R_W_F,
// p_D^F = R_W_D^T (p_W_F - p_W_D).
StampedFramePose SeenFrom(const Eigen::Matrix3d& R_W_D, const Eigen::Vector3d& p_W_D,
                          const Eigen::Matrix3d& R_W_F, const Eigen::Vector3d& p_W_F,
                          double stamp_s) {
  StampedFramePose seen;
  seen.pose.valid = true;
  seen.pose.q_D_F = Eigen::Quaterniond(R_W_D.transpose() * R_W_F);
  seen.pose.p_D_F = R_W_D.transpose() * (p_W_F - p_W_D);
  seen.stamp_s = stamp_s;
  return seen;
}

// The same from a level drone with yaw psi_W.
StampedFramePose Seen(const Eigen::Vector3d& p_W_D, double psi_W, const Eigen::Matrix3d& R_W_F,
                      const Eigen::Vector3d& p_W_F, double stamp_s) {
  return SeenFrom(Yaw(psi_W), p_W_D, R_W_F, p_W_F, stamp_s);
}

// The paper's setting 1: R_W^T1 and p_W^T1.
const Eigen::Matrix3d kR_W_T = (Eigen::Matrix3d() << 0, 1, 0, -1, 0, 0, 0, 0, 1).finished();
const Eigen::Vector3d kp_W_T(1.1, -0.1, -0.07);

class MissionTest : public ::testing::Test {
 protected:
  explicit MissionTest(const MissionParams& params = MissionParams{})
      : mission_(params, MakeSafetyFilter("cbf_qp")) {}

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

  // Steps `frames` camera frames (30 Hz) from t at p_W_D, seeing the target in each; returns the
  // last command.
  MissionCommand SeeTarget(double t, const Eigen::Vector3d& p_W_D, int frames) {
    MissionCommand c;
    for (int k = 0; k < frames; ++k) c = mission_.Step(At(t + k / 30.0, p_W_D, 0.0, true));
    return c;
  }

  // Drives the mission into `phase` through its real transitions.
  void GoTo(MissionPhase phase) {
    mission_.Step(At(0.0, {0.0, 0.0, -1.2}));  // take-off -> ascending
    if (phase == MissionPhase::kAscending) return;
    // -> approaching after switch_min_frames frames; the target is 24 degrees off the axis
    SeeTarget(0.01, {0.6, 0.0, -1.2}, mission_.params().switch_min_frames);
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
  EXPECT_FALSE(c.pose_trusted);
  EXPECT_EQ(c.pose_loss, PoseLossResponse::kClimb);  // the log says what it flies
}

TEST_F(MissionTest, TakeOffCentresOverTheBaseUnderTheVcbfBelowTheTakeOffAltitude) {
  // GIVEN the base tracked 0.5 m below, the drone 0.05 m forward of it
  const MissionCommand& c = mission_.Step(At(0.0, {0.05, 0.0, -0.5}));
  // THEN still take-off: filtered, climbing, moving back over the base (u_x < 0)
  EXPECT_EQ(c.phase, MissionPhase::kTakeOff);
  EXPECT_TRUE(c.pose_trusted);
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

TEST(AscendingHeading, TheWideImageAxisPutsTheBodysRightAlongTheAprioriDirection) {
  MissionParams p;  // u_D = [1, 0, 0]: toward +x_W
  // The paper's heading: the base's, and u_D flown as given whatever the body's yaw.
  EXPECT_EQ(p.AscendingYaw(), 0.0);
  EXPECT_EQ(p.AscendingVelocity_D(0.3), p.u_D_apriori);
  // The wide image axis: the nose turned to -y_W puts the body's right (y_D) on +x_W, and a
  // body at that yaw flies u_D along its y axis.
  p.ascending_heading = AscendingHeading::kWideImageAxis;
  EXPECT_NEAR(p.AscendingYaw(), -kPi / 2.0, 1e-15);
  EXPECT_NEAR((p.AscendingVelocity_D(-kPi / 2.0) - Eigen::Vector3d(0.0, 1.0, 0.0)).norm(), 0.0,
              1e-15);
  // A body not yet turned still flies toward +x_W: along its own x axis.
  EXPECT_NEAR((p.AscendingVelocity_D(0.0) - Eigen::Vector3d(1.0, 0.0, 0.0)).norm(), 0.0, 1e-15);
  // u_D toward +y_W with a climb: no turn needed, and the climb is kept.
  p.u_D_apriori = {0.0, 0.5, -0.1};
  EXPECT_NEAR(p.AscendingYaw(), 0.0, 1e-15);
  EXPECT_NEAR((p.AscendingVelocity_D(0.0) - Eigen::Vector3d(0.0, 0.5, -0.1)).norm(), 0.0, 1e-15);
  // Between the base's axes the body puts the line of its y axis on the nearest one, either way
  // along it (the array stays square in the image, the turn at most a quarter): 50 degrees from
  // x_W is nearer y_W (no turn), 40 degrees nearer x_W, -170 degrees nearer -x_W (the nose on
  // -y_W, flown along -y_D), -80 degrees nearer -y_W (no turn, flown along -y_D).
  const auto toward = [&p](double degrees) {
    p.u_D_apriori = {std::cos(degrees * kDeg), std::sin(degrees * kDeg), 0.0};
    return p.AscendingYaw();
  };
  EXPECT_NEAR(toward(50.0), 0.0, 1e-15);
  EXPECT_NEAR(toward(40.0), -kPi / 2.0, 1e-15);
  EXPECT_NEAR(toward(-170.0), -kPi / 2.0, 1e-15);
  EXPECT_NEAR(toward(-80.0), 0.0, 1e-15);
  EXPECT_NEAR(toward(100.0), 0.0, 1e-15);
  // ... and flies u_D at the yaw it turned to: 40 degrees from x_W is 40 degrees past the
  // body's y axis at yaw -90 degrees, toward its -x.
  p.u_D_apriori = {std::cos(40.0 * kDeg), std::sin(40.0 * kDeg), 0.0};
  EXPECT_NEAR((p.AscendingVelocity_D(-kPi / 2.0) -
               Eigen::Vector3d(-std::sin(40.0 * kDeg), std::cos(40.0 * kDeg), 0.0))
                  .norm(),
              0.0, 1e-15);
}

MissionParams WithWideImageAxis() {
  MissionParams p;
  p.ascending_heading = AscendingHeading::kWideImageAxis;
  return p;
}

class WideImageAxisTest : public MissionTest {
 protected:
  WideImageAxisTest() : MissionTest(WithWideImageAxis()) {}
};

TEST_F(WideImageAxisTest, TakeOffTurnsAboveHalfItsHeightAndTheAscentFliesAlongTheBodysRight) {
  // GIVEN a drone 0.3 m over the base: below half the 1 m take-off height, where the camera's
  // offset would swing the array out of view; THEN it keeps the base's heading
  MissionCommand c = mission_.Step(At(0.0, {0.0, 0.0, -0.3}));
  EXPECT_EQ(c.phase, MissionPhase::kTakeOff);
  EXPECT_EQ(c.heading_frame, HeadingFrame::kBase);
  EXPECT_EQ(c.yaw_des_rad, 0.0);
  // WHEN it is 0.6 m up THEN it turns its right toward the target, and keeps turning when a
  // gust drops it back below half the height
  c = mission_.Step(At(0.1, {0.0, 0.0, -0.6}));
  EXPECT_NEAR(c.yaw_des_rad, -kPi / 2.0, 1e-12);
  c = mission_.Step(At(0.2, {0.0, 0.0, -0.45}));
  EXPECT_NEAR(c.yaw_des_rad, -kPi / 2.0, 1e-12);
  // WHEN it reaches the take-off height turned THEN the ascent flies +x_W: along the body's y,
  // clipped to the box
  c = mission_.Step(At(0.3, {0.0, 0.0, -1.0}, -kPi / 2.0));
  EXPECT_EQ(c.phase, MissionPhase::kAscending);
  EXPECT_NEAR(c.yaw_des_rad, -kPi / 2.0, 1e-12);
  EXPECT_NEAR((c.u - Eigen::Vector3d(0.0, 0.1, 0.0)).norm(), 0.0, 1e-9);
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
  // WHEN the target comes into view, for switch_min_frames (5) frames
  const MissionCommand c = SeeTarget(1.0, {0.6, 0.0, -1.2}, 5);
  // THEN the mission is in the target frame, with the DCBF set from the switching state:
  // p_T = (R_W^T)^T (p_W_D - p_W^T) = [[0,-1,0],[1,0,0],[0,0,1]] [-0.5, 0.1, -1.13]
  //     = [-0.1, -0.5, -1.13]; below the 1.75 m focus altitude, so K2 = 0, and the ring at
  // 1.25 times the drone's radius: K1 = 1 / (1.25^2 (0.1^2 + 0.5^2)) = 2.462.
  EXPECT_TRUE(c.switched);
  EXPECT_EQ(c.phase, MissionPhase::kApproaching);
  EXPECT_EQ(c.site, LandingSite::kTarget);
  EXPECT_EQ(c.frame, VelocityFrame::kTarget);
  EXPECT_EQ(c.heading_frame, HeadingFrame::kTarget);
  const PhaseSwitch& s = mission_.switches().back();
  EXPECT_NEAR((s.p_site_D - Eigen::Vector3d(-0.1, -0.5, -1.13)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(s.dcbf.K1, 1.0 / (1.5625 * 0.26), 1e-9);
  EXPECT_EQ(s.dcbf.K2, 0.0);
  EXPECT_EQ(s.dcbf.K3, 1.75);
  // Below the plane z_T = -1.75 the drone is unsafe (h_d = 1.13 - 1.75 < 0): it climbs.
  ASSERT_TRUE(c.h_d.has_value());
  EXPECT_NEAR(*c.h_d, -0.62, 1e-9);
  EXPECT_LT(c.u.z(), 0.0);
}

TEST_F(MissionTest, OneDetectionDoesNotCommitTheDrone) {
  GoTo(MissionPhase::kAscending);
  // GIVEN the target seen in 4 frames (one fewer than switch_min_frames), then lost
  EXPECT_EQ(SeeTarget(1.0, {0.6, 0.0, -1.2}, 4).phase, MissionPhase::kAscending);
  EXPECT_EQ(mission_.Step(At(1.5, {0.6, 0.0, -1.2})).phase, MissionPhase::kAscending);
  // WHEN it is seen again THEN the count starts over: 4 more frames are not enough either
  EXPECT_EQ(SeeTarget(2.0, {0.6, 0.0, -1.2}, 4).phase, MissionPhase::kAscending);
  EXPECT_EQ(SeeTarget(2.2, {0.6, 0.0, -1.2}, 1).phase, MissionPhase::kApproaching);
}

TEST_F(MissionTest, ATargetAtTheEdgeOfTheViewWaitsUntilItIsInward) {
  GoTo(MissionPhase::kAscending);
  // GIVEN the drone at 0.3 m along x, 1.2 m above the base: the target's origin is at
  // [0.8, -0.1, 1.13] from D, atan(0.806 / 1.13) = 35.5 degrees off the axis (bound: 25)
  EXPECT_EQ(SeeTarget(1.0, {0.3, 0.0, -1.2}, 30).phase, MissionPhase::kAscending);
  // WHEN flying on brings it to 24 degrees (0.6 m along x) THEN it switches
  EXPECT_EQ(SeeTarget(2.0, {0.6, 0.0, -1.2}, 1).phase, MissionPhase::kApproaching);
}

// The switching guard's image test at 6 degrees (switch_image_margin_deg; off by default).
MissionParams WithImageGuard() {
  MissionParams params;
  params.switch_image_margin_rad = 6.0 * kDeg;
  return params;
}

class SwitchImageGuardTest : public MissionTest {
 protected:
  SwitchImageGuardTest() : MissionTest(WithImageGuard()) {}
};

TEST_F(SwitchImageGuardTest, ATargetWhoseMarkerIsNearTheImagesEdgeWaitsUntilItIsWellInside) {
  GoTo(MissionPhase::kAscending);
  // GIVEN the drone level at 0.6 m along x, 1.2 m above the base: from the camera (0.1 m aft
  // of the body, 0.1 m below) the target's marker (y_T in [-0.125, 0.005] m, along +X_W) is
  // 0.475 to 0.605 m ahead and 1.03 m below, 24.8 to 30.4 degrees off the axis along the body's
  // x, where the image's edge is at 32 degrees: inside the cone of 25 degrees, but less than
  // 6 degrees inside the image
  EXPECT_EQ(SeeTarget(1.0, {0.6, 0.0, -1.2}, 30).phase, MissionPhase::kAscending);
  // WHEN flying on to 0.8 m brings the marker to 0.275 to 0.405 m ahead: 15.0 to 21.5 degrees,
  // more than 6 degrees inside every edge THEN it switches
  EXPECT_EQ(SeeTarget(2.0, {0.8, 0.0, -1.2}, 1).phase, MissionPhase::kApproaching);
}

TEST_F(SwitchImageGuardTest, TheCameraTiltCountsAndAStalledAscentStillTakesTheTarget) {
  GoTo(MissionPhase::kAscending);
  // GIVEN the drone at 0.8 m along x (the marker well inside for a level camera), but pitched
  // nose-down by 10 degrees, as when accelerating toward it: the down-facing camera then looks
  // aft, and the marker's far edge is at 31.5 degrees, less than 6 inside the image's edge
  MissionObservation obs = At(1.0, {0.8, 0.0, -1.2}, 0.0, true);
  obs.R_D_Dbar = Eigen::AngleAxisd(10.0 * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix();
  for (int k = 0; k < 10; ++k) {
    obs.t_s = 1.0 + k / 30.0;
    obs.base->stamp_s = obs.target->stamp_s = obs.t_s;
    EXPECT_EQ(mission_.Step(obs).phase, MissionPhase::kAscending) << k;
  }
  // WHEN it is level again THEN it switches
  EXPECT_EQ(SeeTarget(2.0, {0.8, 0.0, -1.2}, 1).phase, MissionPhase::kApproaching);
}

TEST(SwitchImageGuard, AMarginOutOfRangeIsNamed) {
  MissionParams params;
  params.switch_image_margin_rad = 0.6;
  EXPECT_THAT(params.Validate(), ::testing::HasSubstr("switch_image_margin_rad = 0.6"));
}

// The switching guard's angle from the vertical or the hover axis (switch_off_axis_from; the
// body's axis by default).
MissionParams WithSwitchAxis(SwitchAxis axis, double max_altitude_m = 2.5) {
  MissionParams params;
  params.switch_off_axis_from = axis;
  params.max_altitude_m = max_altitude_m;
  return params;
}

// The target as seen from a frame D pitched by theta about its y axis (nose up for theta > 0)
// at p_W_D, the way the mission sees the poses from the tilted smoothed body frame.
MissionObservation PitchedAt(double t, const Eigen::Vector3d& p_W_D, double theta_rad) {
  const Eigen::Matrix3d R_W_D =
      Eigen::AngleAxisd(theta_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  MissionObservation obs;
  obs.t_s = t;
  obs.base = SeenFrom(R_W_D, p_W_D, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), t);
  obs.target = SeenFrom(R_W_D, p_W_D, kR_W_T, kp_W_T, t);
  return obs;
}

// Steps 10 camera frames from t with `obs`; returns the last phase.
MissionPhase StepFrames(Mission* mission, MissionObservation obs, double t) {
  MissionPhase phase = mission->phase();
  for (int k = 0; k < 10; ++k) {
    obs.t_s = t + k / 30.0;
    obs.base->stamp_s = obs.target->stamp_s = obs.t_s;
    phase = mission->Step(obs).phase;
  }
  return phase;
}

TEST(SwitchAxis, FromTheVerticalTheCamerasOffsetAndNotTheBrakingTiltCount) {
  // GIVEN the drone level at 0.6 m along x, 1.2 m above the base: the target's origin is 24.3
  // degrees off the body's axis (GoTo switches there), but from the camera (0.1 m aft, 0.1 m
  // below the body's centre) it is at [0.6, -0.1, 1.03]: atan(0.608 / 1.03) = 30.6 degrees off
  // the vertical
  Mission level(WithSwitchAxis(SwitchAxis::kVertical), MakeSafetyFilter("cbf_qp"));
  level.Step(PitchedAt(0.0, {0.0, 0.0, -1.2}, 0.0));  // take-off -> ascending
  ASSERT_EQ(level.phase(), MissionPhase::kAscending);
  EXPECT_EQ(StepFrames(&level, PitchedAt(1.0, {0.6, 0.0, -1.2}, 0.0), 1.0),
            MissionPhase::kAscending);
  // WHEN the drone brakes, pitched 12 degrees nose up, at 0.3 m: the body's axis sees the
  // target at 35.5 - 12 = 23.5 degrees, the vertical, from the camera, at about 41
  Mission body(WithSwitchAxis(SwitchAxis::kBody), MakeSafetyFilter("cbf_qp"));
  body.Step(PitchedAt(0.0, {0.0, 0.0, -1.2}, 0.0));
  EXPECT_EQ(StepFrames(&body, PitchedAt(2.0, {0.3, 0.0, -1.2}, 12.0 * kDeg), 2.0),
            MissionPhase::kApproaching);  // THEN the paper's rule takes it
  EXPECT_EQ(StepFrames(&level, PitchedAt(2.0, {0.3, 0.0, -1.2}, 12.0 * kDeg), 2.0),
            MissionPhase::kAscending);    // and the vertical does not
  // WHEN flying on to 0.8 m brings it to atan(0.412 / 1.03) = 21.8 degrees THEN it switches
  EXPECT_EQ(StepFrames(&level, PitchedAt(3.0, {0.8, 0.0, -1.2}, 0.0), 3.0),
            MissionPhase::kApproaching);
}

TEST(SwitchAxis, FromTheHoverAxisAHeadwindsTiltCounts) {
  // GIVEN the drone level at 0.8 m, the target 21.8 degrees off the vertical from the camera,
  // and the tracker holding 3.5 N against a headwind (m_hat g = 19.62 N): hovering, the body
  // leans 10.1 degrees into the wind and the down-facing camera looks aft, about 32 degrees from
  // the target
  MissionObservation obs = PitchedAt(1.0, {0.8, 0.0, -1.2}, 0.0);
  obs.hover_force_Dbar_N = Eigen::Vector3d(3.5, 0.0, -19.62);
  Mission hover(WithSwitchAxis(SwitchAxis::kHover), MakeSafetyFilter("cbf_qp"));
  hover.Step(PitchedAt(0.0, {0.0, 0.0, -1.2}, 0.0));
  EXPECT_EQ(StepFrames(&hover, obs, 1.0), MissionPhase::kAscending);
  // THEN the vertical takes it, and so does the hover axis in calm air
  Mission vertical(WithSwitchAxis(SwitchAxis::kVertical), MakeSafetyFilter("cbf_qp"));
  vertical.Step(PitchedAt(0.0, {0.0, 0.0, -1.2}, 0.0));
  EXPECT_EQ(StepFrames(&vertical, obs, 1.0), MissionPhase::kApproaching);
  obs.hover_force_Dbar_N = Eigen::Vector3d(0.0, 0.0, -19.62);
  EXPECT_EQ(StepFrames(&hover, obs, 2.0), MissionPhase::kApproaching);
}

TEST(SwitchAxis, AtTheCeilingTheBodysAxisDecides) {
  // GIVEN the drone level over the base, 2.48 m up: the target is 24.6 degrees off the body's
  // axis, 27.5 off the vertical from the camera
  for (const double ceiling_m : {2.5, 3.5}) {
    Mission mission(WithSwitchAxis(SwitchAxis::kVertical, ceiling_m), MakeSafetyFilter("cbf_qp"));
    mission.Step(PitchedAt(0.0, {0.0, 0.0, -1.2}, 0.0));
    // THEN at a 2.5 m ceiling it switches (climbing on cannot bring the vertical angle in);
    // under a 3.5 m one it climbs on
    EXPECT_EQ(StepFrames(&mission, PitchedAt(1.0, {0.0, 0.0, -2.48}, 0.0), 1.0),
              ceiling_m < 3.0 ? MissionPhase::kApproaching : MissionPhase::kAscending)
        << ceiling_m;
  }
}

TEST(SwitchAxis, FromTheVerticalTheImageTestJudgesTheLevelCamera) {
  // The image test at 6 degrees, the cone opened to 40 so that the image decides.
  const auto mission_from = [](SwitchAxis axis) {
    MissionParams params = WithSwitchAxis(axis);
    params.switch_image_margin_rad = 6.0 * kDeg;
    params.switch_max_off_axis_rad = 40.0 * kDeg;
    auto mission = std::make_unique<Mission>(params, MakeSafetyFilter("cbf_qp"));
    mission->Step(PitchedAt(0.0, {0.0, 0.0, -1.2}, 0.0));  // take-off -> ascending
    return mission;
  };
  // GIVEN the drone at 0.6 m along x, 1.2 m above the base, braking toward the target pitched
  // 10 degrees nose up: level, the camera would see the marker's far edge 30.4 degrees off its
  // axis along the image's height (edge at 32: less than 6 inside); pitched, the camera looks
  // forward and sees it at about 20.4
  const std::unique_ptr<Mission> vertical = mission_from(SwitchAxis::kVertical);
  const std::unique_ptr<Mission> body = mission_from(SwitchAxis::kBody);
  EXPECT_EQ(StepFrames(body.get(), PitchedAt(1.0, {0.6, 0.0, -1.2}, 10.0 * kDeg), 1.0),
            MissionPhase::kApproaching);  // THEN the tilted camera's image takes it
  EXPECT_EQ(StepFrames(vertical.get(), PitchedAt(1.0, {0.6, 0.0, -1.2}, 10.0 * kDeg), 1.0),
            MissionPhase::kAscending);    // and the level camera's does not
  // WHEN at 0.8 m it accelerates toward the target, pitched 10 degrees nose down: level, the far
  // edge is 21.5 degrees off the axis; pitched, 31.5
  const std::unique_ptr<Mission> body_later = mission_from(SwitchAxis::kBody);
  EXPECT_EQ(StepFrames(body_later.get(), PitchedAt(2.0, {0.8, 0.0, -1.2}, -10.0 * kDeg), 2.0),
            MissionPhase::kAscending);  // THEN the tilted camera's image holds the switch
  EXPECT_EQ(StepFrames(vertical.get(), PitchedAt(2.0, {0.8, 0.0, -1.2}, -10.0 * kDeg), 2.0),
            MissionPhase::kApproaching);  // and the level camera's takes it
}

// A plug-in that finds the problem infeasible whenever it is given rows beside the barrier's,
// and passes the nominal command (clipped to the box) otherwise; it records each call's extra
// rows.
class InfeasibleWithExtraRows final : public SafetyFilter {
 public:
  std::string_view name() const override { return "infeasible_with_extra_rows"; }
  std::vector<int> extra_rows_seen;

 protected:
  void DoFilter(const FilterRequest& request, FilterResult* result) override {
    extra_rows_seen.push_back(request.extra_rows.size());
    if (!request.extra_rows.empty()) {
      result->status = FilterStatus::kFilterFailed;
      result->qp_status = solvers::QpStatus::kInfeasible;
      result->u = HoldVelocity(request.u_lo, request.u_hi);
      return;
    }
    result->status = FilterStatus::kUnfiltered;
    result->u = request.u_nom.cwiseMax(request.u_lo).cwiseMin(request.u_hi);
  }
};

// A mission with the tilt-predicted rows on, flying through InfeasibleWithExtraRows, in ascent.
class TiltPredictedRows : public ::testing::Test {
 protected:
  TiltPredictedRows() {
    params_.tilt_prediction.enabled = true;
    auto filter = std::make_unique<InfeasibleWithExtraRows>();
    seen_ = filter.get();
    mission_ = std::make_unique<Mission>(params_, std::move(filter));
    mission_->Step(PitchedAt(0.0, {0.0, 0.0, -1.2}, 0.0));  // take-off -> ascending
  }

  // The tracker hovering (19.62 N up, K_v 12, 12, 20), at p_W_D, seen at t.
  static MissionObservation Hovering(double t, const Eigen::Vector3d& p_W_D) {
    MissionObservation obs = PitchedAt(t, p_W_D, 0.0);
    obs.tracker_force_Dbar_N = Eigen::Vector3d(0.0, 0.0, -19.62);
    obs.tracker_gain_Ns_per_m = Eigen::Vector3d(12.0, 12.0, 20.0);
    return obs;
  }

  MissionParams params_;
  InfeasibleWithExtraRows* seen_ = nullptr;
  std::unique_ptr<Mission> mission_;
};

TEST_F(TiltPredictedRows, WhenTheyConflictTheStepIsFilteredAgainWithoutThemInsteadOfHeld) {
  StepFrames(mission_.get(), PitchedAt(0.1, {0.6, 0.0, -1.2}, 0.0), 0.1);  // -> approaching
  ASSERT_EQ(mission_->phase(), MissionPhase::kApproaching);
  // GIVEN the target in view while approaching, but no force from the tracker yet: no
  // prediction, so no predicted rows and one filter call
  seen_->extra_rows_seen.clear();
  const MissionCommand before = mission_->Step(PitchedAt(1.0, {0.6, 0.0, -1.2}, 0.0));
  EXPECT_EQ(seen_->extra_rows_seen, std::vector<int>({0}));
  EXPECT_FALSE(before.predicted_rows_dropped);
  // WHEN the tracker hovers: four predicted rows, one per image edge, which the plug-in finds
  // infeasible
  seen_->extra_rows_seen.clear();
  const MissionCommand c = mission_->Step(Hovering(1.02, {0.6, 0.0, -1.2}));
  // THEN the step is filtered again without them, and flies that answer, not the hold
  EXPECT_EQ(seen_->extra_rows_seen, std::vector<int>({4, 0}));
  EXPECT_TRUE(c.predicted_rows_dropped);
  EXPECT_EQ(c.filter.status, FilterStatus::kUnfiltered);
  EXPECT_EQ(c.u, c.u_nom.cwiseMax(Eigen::Vector3d::Constant(-0.1))
                     .cwiseMin(Eigen::Vector3d::Constant(0.1)));
  EXPECT_GT(c.u.norm(), 0.0);
}

TEST_F(TiltPredictedRows, AreNotAskedAfterAStalledAscentTookTheTargetAtTheEdge) {
  // GIVEN the ascent stalled at the ceiling with the target 28 degrees off the axis (outside the
  // switch's 25): the stall takes it, at the image's edge
  const Eigen::Vector3d at_edge(-0.2, 0.0, -params_.max_altitude_m);
  for (double t = 1.0; t < 1.0 + params_.ascent_stall_time_s + 0.1; t += 1.0 / 30.0) {
    mission_->Step(PitchedAt(t, at_edge, 0.0));
  }
  ASSERT_EQ(mission_->phase(), MissionPhase::kApproaching);
  ASSERT_EQ(mission_->site(), LandingSite::kTarget);
  // WHEN the tracker hovers and the target is in view (what gives four rows after a switch by
  // the guard's tests, above)
  seen_->extra_rows_seen.clear();
  const MissionCommand c = mission_->Step(Hovering(7.0, at_edge));
  // THEN no predicted row holds the marker at the edge: the filter is asked without them
  EXPECT_EQ(seen_->extra_rows_seen, std::vector<int>({0}));
  EXPECT_FALSE(c.predicted_rows_dropped);
}

TEST(TiltPredictedRow, ThatCannotHoldInTheBoxIsDroppedRatherThanFlownAtItsSupremum) {
  // The same flight with and without the predicted rows.
  const auto fly = [](bool predicted_rows) {
    MissionParams params;
    params.tilt_prediction.enabled = predicted_rows;
    Mission mission(params, MakeSafetyFilter("cbf_qp"));
    mission.Step(PitchedAt(0.0, {0.0, 0.0, -1.2}, 0.0));               // take-off -> ascending
    StepFrames(&mission, PitchedAt(0.1, {0.6, 0.0, -1.2}, 0.0), 0.1);  // -> approaching
    EXPECT_EQ(mission.phase(), MissionPhase::kApproaching);
    // GIVEN the target still seen, but 1.6 m ahead of the drone at 1.13 m below: about 55
    // degrees off the camera's axis along the image's height (its edge at 32), so no command in
    // the 0.1 m/s box tilts the hovering drone enough to bring the marker's corners in
    MissionObservation obs = PitchedAt(1.0, {-0.5, 0.0, -1.2}, 0.0);
    obs.tracker_force_Dbar_N = Eigen::Vector3d(0.0, 0.0, -19.62);
    obs.tracker_gain_Ns_per_m = Eigen::Vector3d(12.0, 12.0, 20.0);
    return mission.Step(obs);
  };
  const MissionCommand with = fly(true);
  const MissionCommand without = fly(false);
  // THEN the predicted rows are dropped, and the step flies what the filter gives without them,
  // not the box's corner that would tilt the camera hardest toward the marker
  EXPECT_TRUE(with.predicted_rows_dropped);
  EXPECT_FALSE(without.predicted_rows_dropped);
  EXPECT_EQ(with.u, without.u) << with.u.transpose() << " against " << without.u.transpose();
}

TEST(TakeOffOutsideTheVcbfsSafeSet, FliesTheCentringClimbWithoutAskingTheFilter) {
  auto filter = std::make_unique<InfeasibleWithExtraRows>();
  InfeasibleWithExtraRows* asked = filter.get();
  Mission mission(MissionParams{}, std::move(filter));
  // GIVEN the drone 0.3 m over the base, 0.05 m to its right (+y): the camera, 0.1 m behind and
  // 0.1 m below the body, sees the base's origin at (0.1, -0.05, 0.2), atan(0.112 / 0.2) = 29.2
  // degrees off its axis, outside the 25 degree half-cone: h = 25 - 29.2 = -4.2 degrees
  const MissionCommand c = mission.Step(PitchedAt(0.0, {0.0, 0.05, -0.3}, 0.0));
  // THEN take-off flies its nominal, K p_D^W and the box's climb: (0, -1.2 * 0.05, -0.1), and
  // the filter, which would fly the box's corner that turns the camera over the base, is not asked
  EXPECT_EQ(c.phase, MissionPhase::kTakeOff);
  EXPECT_TRUE(c.pose_trusted);
  ASSERT_TRUE(c.h_v.has_value());
  EXPECT_NEAR(*c.h_v, (25.0 - std::atan2(std::hypot(0.1, 0.05), 0.2) / kDeg) * kDeg, 1e-12);
  EXPECT_NEAR(*c.h_v, -4.2 * kDeg, 0.05 * kDeg);
  EXPECT_TRUE(asked->extra_rows_seen.empty());
  EXPECT_EQ(c.filter.status, FilterStatus::kUnfiltered);
  EXPECT_NEAR((c.u - Eigen::Vector3d(0.0, -0.06, -0.1)).norm(), 0.0, 1e-12);
  // WHEN it has climbed to 0.6 m over the base: (0.1, -0.05, 0.5) is 12.6 degrees off the axis
  const MissionCommand inside = mission.Step(PitchedAt(0.1, {0.0, 0.05, -0.6}, 0.0));
  // THEN inside the safe set the filter is asked, once, and its answer flown
  EXPECT_EQ(inside.phase, MissionPhase::kTakeOff);
  ASSERT_TRUE(inside.h_v.has_value());
  EXPECT_NEAR(*inside.h_v, (25.0 - 12.6) * kDeg, 0.05 * kDeg);
  EXPECT_EQ(asked->extra_rows_seen, std::vector<int>({0}));
}

TEST_F(MissionTest, TakeOffInsideTheVcbfsSafeSetIsFiltered) {
  // GIVEN the base tracked 0.6 m below, the drone 0.05 m forward of it (its camera then over
  // the base: h > 0)
  const MissionCommand& c = mission_.Step(At(0.0, {0.05, 0.0, -0.6}));
  // THEN the QP filtered the step
  EXPECT_EQ(c.phase, MissionPhase::kTakeOff);
  ASSERT_TRUE(c.h_v.has_value());
  EXPECT_GT(*c.h_v, 0.0);
  EXPECT_EQ(c.filter.status, FilterStatus::kFiltered);
  EXPECT_NE(c.filter.qp_status, solvers::QpStatus::kNotSolved);
}

// The switching guard's tracking test at 0.02 m/s (switch_max_tracking_error_mps; off by
// default).
MissionParams WithTrackingGuard() {
  MissionParams params;
  params.switch_max_tracking_error_mps = 0.02;
  return params;
}

class SwitchTrackingGuardTest : public MissionTest {
 protected:
  SwitchTrackingGuardTest() : MissionTest(WithTrackingGuard()) {}
};

TEST_F(SwitchTrackingGuardTest, ATargetInViewWaitsWhileTheTrackerIsOffItsCommand) {
  GoTo(MissionPhase::kAscending);
  // GIVEN the target well in view (24 degrees off the axis: the paper's rule would switch after
  // 5 frames), but the tracker 0.05 m/s off its last command, as in the middle of a reversal
  MissionObservation obs = At(1.0, {0.6, 0.0, -1.2}, 0.0, true);
  obs.tracking_error_mps = 0.05;
  for (int k = 0; k < 10; ++k) {
    obs.t_s = 1.0 + k / 30.0;
    obs.base->stamp_s = obs.target->stamp_s = obs.t_s;
    EXPECT_EQ(mission_.Step(obs).phase, MissionPhase::kAscending) << k;
  }
  // WHEN the tracker has caught up (0.015 m/s) THEN it switches
  obs.t_s = 2.0;
  obs.base->stamp_s = obs.target->stamp_s = obs.t_s;
  obs.tracking_error_mps = 0.015;
  EXPECT_EQ(mission_.Step(obs).phase, MissionPhase::kApproaching);
}

TEST_F(SwitchTrackingGuardTest, ATrackerThatNeverSettlesHoldsTheSwitchOnlyForTheWait) {
  GoTo(MissionPhase::kAscending);
  // GIVEN the target in view and the tracker 0.05 m/s off its command at every step, as under
  // a lock whose command keeps changing
  MissionObservation obs = At(1.0, {0.6, 0.0, -1.2}, 0.0, true);
  obs.tracking_error_mps = 0.05;
  const double wait_s = mission_.params().switch_max_tracking_wait_s;
  const auto step = [&](double t) {
    obs.t_s = t;
    obs.base->stamp_s = obs.target->stamp_s = t;
    return mission_.Step(obs).phase;
  };
  // The other tests allow the switch from the fifth frame on (switch_min_frames)
  for (int k = 0; k < 5; ++k) EXPECT_EQ(step(1.0 + k / 30.0), MissionPhase::kAscending);
  const double allowed_s = 1.0 + 4 / 30.0;
  // THEN it holds until the wait has passed, and switches then
  EXPECT_EQ(step(allowed_s + wait_s - 0.05), MissionPhase::kAscending);
  EXPECT_EQ(step(allowed_s + wait_s + 0.01), MissionPhase::kApproaching);
}

TEST(SwitchTrackingGuard, ABoundOutOfRangeIsNamed) {
  MissionParams params;
  params.switch_max_tracking_error_mps = 12.0;
  EXPECT_THAT(params.Validate(), ::testing::HasSubstr("switch_max_tracking_error_mps = 12"));
  params.switch_max_tracking_error_mps = 0.02;
  params.switch_max_tracking_wait_s = -1.0;
  EXPECT_THAT(params.Validate(), ::testing::HasSubstr("switch_max_tracking_wait_s = -1"));
}

TEST_F(MissionTest, DetectionAboveTheFocusAltitudeRaisesTheFunnel) {
  GoTo(MissionPhase::kAscending);
  const MissionCommand c = SeeTarget(1.0, {0.6, 0.0, -2.07}, 5);
  // p_T = [-0.1, -0.5, -2.0] (as above, 0.87 m higher): K2 = -e (-2.0 + 1.75) = 0.25 e. The
  // ring is at 1.25 times the drone's radius, so the drone is inside it, below the crest:
  // K1 l = 1 / 1.5625 = 0.64, h_d = 2.0 - K2 (K1 l) exp(-K1 l) - 1.75
  //                                = 0.25 (1 - e 0.64 exp(-0.64)) = 0.0167.
  EXPECT_EQ(c.phase, MissionPhase::kApproaching);
  EXPECT_NEAR(mission_.dcbf_params().K2, 0.25 * std::numbers::e, 1e-9);
  ASSERT_TRUE(c.h_d.has_value());
  EXPECT_NEAR(*c.h_d, 0.25 * (1.0 - std::numbers::e * 0.64 * std::exp(-0.64)), 1e-9);
  EXPECT_GT(*c.h_d, 0.01);
}

// The paper's rule: the ring through the drone.
class PapersRingTest : public MissionTest {
 protected:
  PapersRingTest() : MissionTest([] {
    MissionParams params;
    params.funnel_ring_ratio = 1.0;
    return params;
  }()) {}
};

TEST_F(PapersRingTest, PutsTheDroneOnTheFunnelsCrest) {
  GoTo(MissionPhase::kAscending);
  const MissionCommand c = SeeTarget(1.0, {0.6, 0.0, -2.07}, 5);
  // eq. (K1_K2) as the paper writes it: K1 = 1 / l at the switch, so the drone is on the crest
  // of the funnel's bump, h_d = 0, where any outward drift puts it on the outer slope.
  EXPECT_EQ(c.phase, MissionPhase::kApproaching);
  EXPECT_NEAR(mission_.dcbf_params().K1, 1.0 / 0.26, 1e-9);
  ASSERT_TRUE(c.h_d.has_value());
  EXPECT_NEAR(*c.h_d, 0.0, 1e-9);
}

TEST_F(MissionTest, AReturnToABaseNearlyBelowGetsARingOfAtLeastTheMinimumRadius) {
  GoTo(MissionPhase::kAscending);
  const MissionParams& p = mission_.params();
  // GIVEN an ascent stalled at the ceiling 3 cm from the base's axis, with no target in view
  const Eigen::Vector3d above_base(0.03, 0.0, -p.max_altitude_m);
  MissionCommand c;
  for (double t = 1.0; t < 1.0 + p.ascent_stall_time_s + 0.05; t += 0.01) {
    c = mission_.Step(At(t, above_base));
  }
  // THEN it approaches the base under a funnel whose ring is min_funnel_radius_m (0.2 m) wide,
  // not 1.25 times 3 cm: K1 = 1 / 0.2^2 = 25, not 711
  ASSERT_EQ(c.phase, MissionPhase::kApproaching);
  ASSERT_EQ(c.site, LandingSite::kBase);
  EXPECT_NEAR(mission_.dcbf_params().K1, 25.0, 1e-9);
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
  // Within landing_region_tolerance_m (8 cm) of the 0.35 m landing altitude: touchdown
  EXPECT_EQ(mission_.Step(InTarget(2.0, {0.0, 0.0, -0.44})).phase, MissionPhase::kLanding);
  EXPECT_EQ(mission_.Step(InTarget(3.0, {0.0, 0.0, -0.425})).phase, MissionPhase::kTouchdown);
}

TEST_F(MissionTest, LandingAbortsToTheFocusRegionWhenTheTargetIsLost) {
  GoTo(MissionPhase::kLanding);
  MissionObservation obs = InTarget(1.0, {0.0, 0.0, -1.0});
  mission_.Step(obs);
  // WHEN the target pose is older than the timeout: the landing goes on, filtered, on the
  // IMU-propagated pose (here the same pose: the test's drone does not move)
  obs.t_s = 1.0 + mission_.params().pose_timeout_s + 0.01;
  const MissionCommand& propagated = mission_.Step(obs);
  EXPECT_EQ(propagated.phase, MissionPhase::kLanding);
  EXPECT_EQ(propagated.pose_loss, PoseLossResponse::kPropagated);
  EXPECT_TRUE(propagated.pose_trusted);
  EXPECT_GT(propagated.u.z(), 0.0);
  // WHEN it is older than landing_loss_abort_s
  obs.t_s = 1.0 + mission_.params().landing_loss_abort_s + 0.01;
  const MissionCommand& c = mission_.Step(obs);
  // THEN back to approaching, with the focus-altitude plane (the drone is below it: K2 = 0),
  // climbing toward it on the propagated pose
  EXPECT_EQ(c.phase, MissionPhase::kApproaching);
  EXPECT_EQ(mission_.dcbf_params().K3, 1.75);
  EXPECT_EQ(mission_.dcbf_params().K2, 0.0);
  EXPECT_EQ(c.pose_loss, PoseLossResponse::kPropagated);
  EXPECT_LT(c.u.z(), 0.0);
  // WHEN the pose is older than pose_trust_s THEN it climbs to reacquire
  obs.t_s = 1.0 + mission_.params().pose_trust_s + 0.01;
  const MissionCommand& climb = mission_.Step(obs);
  EXPECT_EQ(climb.pose_loss, PoseLossResponse::kClimb);
  EXPECT_FALSE(climb.pose_trusted);
  EXPECT_EQ(climb.u, Eigen::Vector3d(0.0, 0.0, -0.1));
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

TEST_F(MissionTest, PoseLossInAscendingFliesOnThePropagatedPoseThenClimbsUpToTheCeiling) {
  GoTo(MissionPhase::kAscending);
  MissionObservation obs = At(1.0, {0.3, 0.0, -1.2});
  mission_.Step(obs);
  const MissionParams& p = mission_.params();
  // Not fresh but trusted: the VCBF still filters the a-priori velocity on the propagated pose
  obs.t_s = 1.0 + p.pose_timeout_s + 0.01;
  const MissionCommand& propagated = mission_.Step(obs);
  EXPECT_EQ(propagated.pose_loss, PoseLossResponse::kPropagated);
  EXPECT_TRUE(propagated.pose_trusted);
  EXPECT_NEAR(propagated.u.x(), 0.1, 1e-9);
  // Past the trust: climb at the box's limit, unfiltered
  obs.t_s = 1.0 + p.pose_trust_s + 0.01;
  const MissionCommand& climb = mission_.Step(obs);
  EXPECT_EQ(climb.pose_loss, PoseLossResponse::kClimb);
  EXPECT_EQ(climb.u, Eigen::Vector3d(0.0, 0.0, -0.1));
  EXPECT_EQ(climb.phase, MissionPhase::kAscending);
  // Within 5 cm of the ceiling the climb slows (ceiling gain 1/s) ...
  obs = At(5.0, {0.3, 0.0, -(p.max_altitude_m - 0.05)});
  mission_.Step(obs);
  obs.t_s = 5.0 + p.pose_trust_s + 0.01;
  EXPECT_NEAR(mission_.Step(obs).u.z(), -0.05, 1e-9);
  // ... and at or above it the drone holds: the climb bound is zero
  obs = At(10.0, {0.3, 0.0, -p.max_altitude_m - 0.1});
  mission_.Step(obs);
  obs.t_s = 10.0 + p.pose_trust_s + 0.01;
  const MissionCommand& capped = mission_.Step(obs);
  EXPECT_EQ(capped.pose_loss, PoseLossResponse::kHold);
  EXPECT_EQ(capped.u, Eigen::Vector3d::Zero());
}

TEST_F(MissionTest, APropagatedPoseTooUncertainIsNotFlownOn) {
  GoTo(MissionPhase::kAscending);
  MissionObservation obs = At(1.0, {0.3, 0.0, -1.2});
  mission_.Step(obs);
  const MissionParams& p = mission_.params();
  // Recent enough to trust by age, but the navigator's 1-sigma position error passed the bound
  obs.t_s = 1.0 + p.climb_after_s + 0.01;
  obs.base->position_sigma_m = p.max_position_sigma_m * 0.99;
  EXPECT_EQ(mission_.Step(obs).pose_loss, PoseLossResponse::kPropagated);
  obs.base->position_sigma_m = p.max_position_sigma_m * 1.01;
  const MissionCommand& c = mission_.Step(obs);
  EXPECT_EQ(c.pose_loss, PoseLossResponse::kClimb);
  EXPECT_EQ(c.u, Eigen::Vector3d(0.0, 0.0, -0.1));
}

TEST_F(MissionTest, PoseLossInApproachingFliesOnThenClimbs) {
  GoTo(MissionPhase::kApproaching);
  MissionObservation obs = InTarget(1.0, {0.3, 0.0, -1.5});
  mission_.Step(obs);
  // Trusted: toward the focus point (x < 0, back over the target), filtered
  obs.t_s = 1.0 + mission_.params().pose_timeout_s + 0.01;
  const MissionCommand& propagated = mission_.Step(obs);
  EXPECT_EQ(propagated.pose_loss, PoseLossResponse::kPropagated);
  EXPECT_LT(propagated.u.x(), 0.0);
  obs.t_s = 1.0 + mission_.params().pose_trust_s + 0.01;
  const MissionCommand& c = mission_.Step(obs);
  EXPECT_EQ(c.phase, MissionPhase::kApproaching);
  EXPECT_EQ(c.pose_loss, PoseLossResponse::kClimb);
  EXPECT_EQ(c.u, Eigen::Vector3d(0.0, 0.0, -0.1));
}

TEST_F(MissionTest, TheCeilingBoundsTheFilteredClimbToo) {
  GoTo(MissionPhase::kAscending);
  const MissionParams& p = mission_.params();
  // GIVEN the camera at the cone's edge (as in AscendingAtTheConeEdgeSlowsAndClimbs), where the
  // VCBF asks for a climb, but 2 cm below the ceiling
  const double altitude = p.max_altitude_m - 0.02;
  const double edge_x = (altitude - 0.1) * std::tan(25.0 * kDeg) + 0.1;
  const MissionCommand& c = mission_.Step(At(1.0, {edge_x, 0.0, -altitude}));
  // THEN the climb is at most ceiling_gain * 0.02 m = 0.02 m/s (z-down: u_z >= -0.02)
  EXPECT_TRUE(c.pose_trusted);
  EXPECT_NEAR(c.altitude_m, altitude, 1e-12);
  EXPECT_GE(c.u.z(), -0.02 - 1e-12);
  EXPECT_LE(c.u.x(), 0.1);
}

TEST_F(MissionTest, ATakeOffThatNeverSeesTheBaseClimbsOnlyToTheBlindCeilingThenDescends) {
  const MissionParams& p = mission_.params();
  // GIVEN no base seen yet, the IMU's climb halfway to blind_takeoff_ceiling_m (1 m)
  MissionObservation obs;
  obs.t_s = 0.0;
  obs.climb_m = 0.5 * p.blind_takeoff_ceiling_m;
  // THEN it climbs blind at the box's limit
  EXPECT_EQ(mission_.Step(obs).u, Eigen::Vector3d(0.0, 0.0, -p.v_max_mps.z()));
  // WHEN the climb nears the blind ceiling (within v_max_z / (2 ceiling_gain) = 5 cm)
  obs.t_s = 1.0;
  obs.climb_m = p.blind_takeoff_ceiling_m - 0.03;
  const MissionCommand& c = mission_.Step(obs);
  // THEN, still without the base, the failsafe descends in place, at its own speed while high
  EXPECT_EQ(c.phase, MissionPhase::kFailsafe);
  EXPECT_TRUE(mission_.failsafe_engaged());
  EXPECT_EQ(c.u, Eigen::Vector3d(0.0, 0.0, p.failsafe_descent_speed_mps));
  // and at the touchdown speed once within failsafe_slow_height_m of the start's height (the
  // ground may be lower, by the base's height)
  obs.t_s = 1.1;
  obs.climb_m = p.failsafe_slow_height_m + 0.01;
  EXPECT_EQ(mission_.Step(obs).u.z(), p.failsafe_descent_speed_mps);
  obs.t_s = 1.2;
  obs.climb_m = p.failsafe_slow_height_m - 0.01;
  EXPECT_EQ(mission_.Step(obs).u.z(), p.touchdown_speed_mps);
  EXPECT_GT(p.failsafe_descent_speed_mps, p.touchdown_speed_mps);
}

TEST_F(MissionTest, ABaseSeenOnceLiftsTheBlindCeiling) {
  const MissionParams& p = mission_.params();
  // GIVEN the base seen once, 0.4 m below, then lost (its track ages and its uncertainty grows)
  MissionObservation obs = At(0.0, {0.0, 0.0, -0.4});
  mission_.Step(obs);
  obs.base->position_sigma_m = 2.0 * p.max_position_sigma_m;
  // WHEN the propagated pose says 1.5 m, above the blind ceiling
  obs.t_s = 1.0;
  obs.base->pose.p_D_F = Eigen::Vector3d(0.0, 0.0, 1.5);
  const MissionCommand& c = mission_.Step(obs);
  // THEN it still climbs (toward max_altitude_m) to find the base again
  EXPECT_EQ(c.phase, MissionPhase::kTakeOff);
  EXPECT_LT(c.u.z(), 0.0);
}

TEST_F(MissionTest, AnAssumedBaseIsFlownOnButKeepsTheBlindCeiling) {
  const MissionParams& p = mission_.params();
  // GIVEN the base's frame only assumed (the drone's place on the base, not a marker), 0.4 m
  // above it and 0.05 m off its axis along x
  MissionObservation obs = At(0.0, {0.05, 0.0, -0.4});
  obs.base->from_markers = false;
  // THEN take-off flies on it: the centring pulls back toward the axis (u_x < 0) while it climbs
  const MissionCommand& centring = mission_.Step(obs);
  EXPECT_TRUE(centring.pose_trusted);
  EXPECT_LT(centring.u.x(), 0.0);
  EXPECT_LT(centring.u.z(), 0.0);
  // WHEN the assumed pose nears the blind ceiling (within 5 cm of 1 m)
  obs = At(1.0, {0.0, 0.0, -(p.blind_takeoff_ceiling_m - 0.03)});
  obs.base->from_markers = false;
  // THEN, the base never seen, the failsafe descends in place as for a blind take-off
  const MissionCommand& c = mission_.Step(obs);
  EXPECT_EQ(c.phase, MissionPhase::kFailsafe);
  EXPECT_TRUE(mission_.failsafe_engaged());
}

TEST(BlindTakeOff, WithoutTheBlindCeilingTheTakeOffClimbsBlindToTheCeiling) {
  // GIVEN blind_takeoff_ceiling_m off (negative), no base seen yet, and the IMU's climb at
  // max_altitude_m
  MissionParams params;
  params.blind_takeoff_ceiling_m = -1.0;
  Mission mission(params, MakeSafetyFilter("cbf_qp"));
  MissionObservation obs;
  obs.climb_m = params.max_altitude_m;
  // THEN the blind climb stops there, still taking off
  const MissionCommand& c = mission.Step(obs);
  EXPECT_EQ(c.phase, MissionPhase::kTakeOff);
  EXPECT_EQ(c.u, Eigen::Vector3d::Zero());
  params.blind_takeoff_ceiling_m = -2.0;
  EXPECT_THAT(params.Validate(), ::testing::HasSubstr("blind_takeoff_ceiling_m = -2"));
}

// Ascending at the ceiling on the cone's edge, the drone never gets farther: after
// ascent_stall_time_s the target is out of reach.
TEST_F(MissionTest, AStalledAscentWithoutATargetReturnsToTheBase) {
  GoTo(MissionPhase::kAscending);
  const MissionParams& p = mission_.params();
  const double altitude = p.max_altitude_m;
  const Eigen::Vector3d at_edge(1.1, 0.05, -altitude);
  MissionCommand c;
  for (double t = 1.0; t < 1.0 + p.ascent_stall_time_s - 0.05; t += 0.01) {
    c = mission_.Step(At(t, at_edge + Eigen::Vector3d(0.05 * std::sin(3.0 * t), 0.0, 0.0)));
    ASSERT_EQ(c.phase, MissionPhase::kAscending) << "at t = " << t;
  }
  for (double t = 1.0 + p.ascent_stall_time_s - 0.05; t < 1.0 + p.ascent_stall_time_s + 0.05;
       t += 0.01) {
    c = mission_.Step(At(t, at_edge));
  }
  // THEN it approaches the base: in W, toward the focus point above the base's origin, under a
  // DCBF set from the switching state p_W^D = [1.1, 0.05, -2.5] (above the 1.75 m focus
  // altitude: the ring at 1.25 times its radius, K1 = 1 / (1.25^2 (1.1^2 + 0.05^2)),
  // K2 = -e (-2.5 + 1.75))
  EXPECT_EQ(c.phase, MissionPhase::kApproaching);
  EXPECT_EQ(c.site, LandingSite::kBase);
  EXPECT_EQ(c.frame, VelocityFrame::kBase);
  EXPECT_EQ(c.heading_frame, HeadingFrame::kBase);
  EXPECT_NEAR(mission_.dcbf_params().K1, 1.0 / (1.5625 * (1.21 + 0.0025)), 1e-9);
  EXPECT_NEAR(mission_.dcbf_params().K2, 0.75 * std::numbers::e, 1e-9);
  EXPECT_LT(c.u_nom.x(), 0.0);  // back toward the base
  EXPECT_EQ(mission_.switches().back().site, LandingSite::kBase);
}

TEST_F(MissionTest, AStalledAscentTakesATargetTrackedAtTheEdgeOfTheView) {
  GoTo(MissionPhase::kAscending);
  const MissionParams& p = mission_.params();
  // GIVEN the drone stalled at the ceiling, 1.1 m along x: the target's origin is 29 degrees
  // off the axis ([0, -0.1, 2.43] from D ... at 1.1 m it is straight below; put the drone at
  // x = -0.2 so the target is 1.3 m ahead: atan(1.304 / 2.43) = 28 degrees > 25)
  const Eigen::Vector3d at_edge(-0.2, 0.0, -p.max_altitude_m);
  MissionCommand c;
  for (double t = 1.0; t < 1.0 + p.ascent_stall_time_s + 0.1; t += 1.0 / 30.0) {
    c = mission_.Step(At(t, at_edge, 0.0, true));
  }
  // THEN it switches to approaching the target: flying toward it brings it into view
  EXPECT_EQ(c.phase, MissionPhase::kApproaching);
  EXPECT_EQ(c.site, LandingSite::kTarget);
}

TEST_F(MissionTest, AStalledAscentTakesATargetSeenOnlyInSomeFrames) {
  GoTo(MissionPhase::kAscending);
  const MissionParams& p = mission_.params();
  // GIVEN the drone at the ceiling, the target tracked once (switch_min_frames frames, at the
  // edge: 28 degrees off the axis), then seen in one frame in ten (every 0.33 s, so no streak
  // of switch_min_frames within pose_timeout_s), as a far 0.13 m marker at the image's edge
  // is with the camera; between its frames the navigator propagates it, within
  // max_position_sigma_m
  const Eigen::Vector3d at_edge(-0.2, 0.0, -p.max_altitude_m);
  const auto step = [&](double t, bool fresh) {
    MissionObservation obs = At(t, at_edge, 0.0, true);
    if (!fresh) obs.target->stamp_s = t - 0.3;  // an older pose, propagated to now
    return mission_.Step(obs);
  };
  MissionCommand c = SeeTarget(1.0, at_edge, p.switch_min_frames);
  ASSERT_EQ(c.phase, MissionPhase::kAscending);
  int k = 0;
  double t = 1.0 + p.switch_min_frames / 30.0;
  for (; t < 1.0 + p.ascent_stall_time_s + 0.2 && c.phase == MissionPhase::kAscending;
       t += 1.0 / 30.0) {
    c = step(t, ++k % 10 == 0);
  }
  // THEN once stalled it approaches the target, not the base (it returned to the base before:
  // the streak of consecutive frames was all it asked)
  EXPECT_EQ(c.phase, MissionPhase::kApproaching);
  EXPECT_EQ(c.site, LandingSite::kTarget);
  EXPECT_GT(t, 1.0 + p.ascent_stall_time_s);  // at the stall, not earlier
}

// The site a stalled ascent at the ceiling approaches when the target, tracked once at the edge
// of the view, is then seen only with poses `age_s` old and `sigma_m` uncertain.
LandingSite StalledSiteWithTargetAged(Mission* mission, double age_s, double sigma_m) {
  const MissionParams& p = mission->params();
  const Eigen::Vector3d at_edge(-0.2, 0.0, -p.max_altitude_m);
  MissionCommand c;
  for (int k = 0; k < p.switch_min_frames; ++k) {
    MissionObservation obs;
    obs.t_s = 1.0 + k / 30.0;
    obs.base = Seen(at_edge, 0.0, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), obs.t_s);
    obs.target = Seen(at_edge, 0.0, kR_W_T, kp_W_T, obs.t_s);
    c = mission->Step(obs);
  }
  for (double t = 1.2; t < 1.2 + p.ascent_stall_time_s + 0.2; t += 1.0 / 30.0) {
    MissionObservation obs;
    obs.t_s = t;
    obs.base = Seen(at_edge, 0.0, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), t);
    obs.target = Seen(at_edge, 0.0, kR_W_T, kp_W_T, std::min(t - age_s, t));
    obs.target->position_sigma_m = sigma_m;
    c = mission->Step(obs);
  }
  EXPECT_EQ(c.phase, MissionPhase::kApproaching);
  return c.site;
}

TEST_F(MissionTest, AStalledAscentReturnsUnlessTheTargetWasSeenLatelyAndIsStillFlownOn) {
  GoTo(MissionPhase::kAscending);
  const MissionParams& p = mission_.params();
  // GIVEN the target tracked once, then seen 0.5 s ago (past pose_timeout_s: propagated), with
  // its uncertainty within max_position_sigma_m: held, its target is approached
  EXPECT_EQ(StalledSiteWithTargetAged(&mission_, 0.5, 0.5 * p.max_position_sigma_m),
            LandingSite::kTarget);
  // but past max_position_sigma_m the navigator no longer knows where it is: the base
  mission_.Reset();
  GoTo(MissionPhase::kAscending);
  EXPECT_EQ(StalledSiteWithTargetAged(&mission_, 0.5, 2.0 * p.max_position_sigma_m),
            LandingSite::kBase);
  // and last seen longer ago than switch_held_within_s (1 s), however certain: an approach on
  // it would be flown blind, far off at the edge of the view (such approaches flew away on the
  // far family): the base
  mission_.Reset();
  GoTo(MissionPhase::kAscending);
  EXPECT_EQ(StalledSiteWithTargetAged(&mission_, p.switch_held_within_s + 0.1,
                                      0.5 * p.max_position_sigma_m),
            LandingSite::kBase);
}

TEST_F(MissionTest, LostAtTheCeilingTheFailsafeDescendsInPlaceAndLands) {
  GoTo(MissionPhase::kAscending);
  const MissionParams& p = mission_.params();
  // GIVEN the base last seen at the ceiling, then never again
  // (the navigator's uncertainty past the bound at once: not flown on once it is stale)
  MissionObservation obs = At(1.0, {0.3, 0.0, -p.max_altitude_m});
  mission_.Step(obs);
  obs.base->position_sigma_m = 2.0 * p.max_position_sigma_m;
  const double lost_s = 1.0 + p.pose_timeout_s;
  MissionCommand c;
  for (double t = 1.01; t < lost_s + p.failsafe_after_s - 0.05; t += 0.01) {
    obs.t_s = t;
    c = mission_.Step(obs);
    ASSERT_EQ(c.phase, MissionPhase::kAscending) << "at t = " << t;
  }
  for (double t = lost_s + p.failsafe_after_s - 0.05; t < lost_s + p.failsafe_after_s + 0.05;
       t += 0.01) {
    obs.t_s = t;
    c = mission_.Step(obs);
  }
  // THEN it descends in place, level in W, at the touchdown speed
  ASSERT_EQ(c.phase, MissionPhase::kFailsafe);
  EXPECT_TRUE(mission_.failsafe_engaged());
  EXPECT_EQ(c.frame, VelocityFrame::kBase);
  EXPECT_EQ(c.u, Eigen::Vector3d(0.0, 0.0, p.touchdown_speed_mps));
  // and, once on the ground (descending, then still), ramps the thrust down and is landed
  double t = obs.t_s;
  obs.v_D = {0.0, 0.0, 0.1};
  obs.t_s = (t += 0.01);
  mission_.Step(obs);
  obs.v_D.setZero();
  for (int k = 0; k < 200 && c.phase != MissionPhase::kLanded; ++k) {
    obs.t_s = (t += 0.01);
    c = mission_.Step(obs);
  }
  EXPECT_EQ(c.phase, MissionPhase::kLanded);
  EXPECT_EQ(c.thrust_scale, 0.0);
}

TEST_F(MissionTest, TheSwitchLogCountsWhatItCannotHold) {
  GoTo(MissionPhase::kLanding);
  // Abort and re-approach loops: landing -> approaching -> landing ... until the log is full
  double t = 1.0;
  while (mission_.switches().size() < Mission::kSwitchLogCapacity) {
    mission_.Step(InTarget(t += 0.1, {0.0, 0.3, -1.0}));   // outside the ring ...
    mission_.Step(InTarget(t += 0.3, {0.0, 0.3, -1.0}));   // ... long enough: abort
    mission_.Step(InTarget(t += 0.1, {0.0, 0.0, -1.75}));  // back in the focus ball: land
  }
  const std::size_t logged = mission_.switches().size();
  const int dropped = mission_.switches_dropped();
  mission_.Step(InTarget(t += 0.1, {0.0, 0.0, -1.75}));  // (landing again, if it was not)
  const int dropped_before_abort = mission_.switches_dropped();
  EXPECT_LE(dropped_before_abort - dropped, 1);
  mission_.Step(InTarget(t += 0.1, {0.0, 0.3, -1.0}));
  EXPECT_EQ(mission_.Step(InTarget(t += 0.3, {0.0, 0.3, -1.0})).phase, MissionPhase::kApproaching);
  EXPECT_EQ(mission_.switches().size(), logged);
  EXPECT_EQ(mission_.switches_dropped(), dropped_before_abort + 1);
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
// The guards named in `flags` (space-separated field names) set, the others clear;
// "at_takeoff_altitude" puts the base 1.2 m below the drone (0.8 m otherwise; threshold 1.0 m).
MissionGuardValues Guards(const std::string& flags) {
  MissionGuardValues g;
  g.takeoff_altitude_m = 1.0;
  g.altitude_over_base_m = 0.8;
  std::istringstream words(flags);
  for (std::string w; words >> w;) {
    if (w == "at_takeoff_altitude") g.altitude_over_base_m = 1.2;
    else if (w == "base_fresh") g.base_fresh = true;
    else if (w == "target_tracked") g.target_tracked = true;
    else if (w == "target_held") g.target_held = true;
    else if (w == "target_switchable") g.target_switchable = true;
    else if (w == "ascent_stalled") g.ascent_stalled = true;
    else if (w == "site_fresh") g.site_fresh = true;
    else if (w == "in_focus_region") g.in_focus_region = true;
    else if (w == "heading_aligned") g.heading_aligned = true;
    else if (w == "in_landing_region") g.in_landing_region = true;
    else if (w == "outside_landing_funnel") g.outside_landing_funnel = true;
    else if (w == "site_lost_in_landing") g.site_lost_in_landing = true;
    else if (w == "lost_at_ceiling") g.lost_at_ceiling = true;
    else if (w == "thrust_ramp_done") g.thrust_ramp_done = true;
    else ADD_FAILURE() << "unknown guard " << w;
  }
  return g;
}

// Every row's expected phase is written by hand from the rules in docs/mission.md (the paper's
// switching rules plus cbfnav's hysteresis, return and failsafe), not from NextPhase.
TEST(NextPhase, FollowsTheHandWrittenTransitionTable) {
  using P = MissionPhase;
  constexpr LandingSite kT = LandingSite::kTarget, kB = LandingSite::kBase;
  struct Row {
    P phase;
    LandingSite site;
    const char* guards;
    P next;
    LandingSite next_site;
  };
  const Row rows[] = {
      // Take-off ends with a fresh base pose at the take-off altitude.
      {P::kTakeOff, kT, "", P::kTakeOff, kT},
      {P::kTakeOff, kT, "base_fresh", P::kTakeOff, kT},
      {P::kTakeOff, kT, "at_takeoff_altitude", P::kTakeOff, kT},
      {P::kTakeOff, kT, "base_fresh at_takeoff_altitude", P::kAscending, kT},
      {P::kTakeOff, kT, "lost_at_ceiling", P::kFailsafe, kT},
      {P::kTakeOff, kT, "base_fresh at_takeoff_altitude lost_at_ceiling", P::kAscending, kT},
      {P::kTakeOff, kT, "site_fresh in_focus_region heading_aligned thrust_ramp_done",
       P::kTakeOff, kT},
      // Ascending switches on a tracked target near the axis, or, once stalled, on any target
      // tracked once and still flown on (held); stalled without one, it returns to the base.
      {P::kAscending, kT, "", P::kAscending, kT},
      {P::kAscending, kT, "base_fresh", P::kAscending, kT},
      {P::kAscending, kT, "target_tracked", P::kAscending, kT},
      {P::kAscending, kT, "target_switchable", P::kApproaching, kT},
      {P::kAscending, kT, "target_tracked target_switchable", P::kApproaching, kT},
      {P::kAscending, kT, "ascent_stalled", P::kApproaching, kB},
      {P::kAscending, kT, "ascent_stalled target_held", P::kApproaching, kT},
      {P::kAscending, kT, "target_held", P::kAscending, kT},
      {P::kAscending, kT, "lost_at_ceiling", P::kFailsafe, kT},
      {P::kAscending, kT, "ascent_stalled lost_at_ceiling", P::kApproaching, kB},
      {P::kAscending, kT, "site_fresh in_focus_region heading_aligned in_landing_region",
       P::kAscending, kT},
      // Approaching lands from the focus ball, aligned, on a fresh pose of the site.
      {P::kApproaching, kT, "", P::kApproaching, kT},
      {P::kApproaching, kT, "site_fresh", P::kApproaching, kT},
      {P::kApproaching, kT, "site_fresh in_focus_region", P::kApproaching, kT},
      {P::kApproaching, kT, "site_fresh heading_aligned", P::kApproaching, kT},
      {P::kApproaching, kT, "in_focus_region heading_aligned", P::kApproaching, kT},
      {P::kApproaching, kT, "site_fresh in_focus_region heading_aligned", P::kLanding, kT},
      {P::kApproaching, kB, "site_fresh in_focus_region heading_aligned", P::kLanding, kB},
      {P::kApproaching, kT, "lost_at_ceiling", P::kFailsafe, kT},
      {P::kApproaching, kT, "target_switchable ascent_stalled", P::kApproaching, kT},
      // Landing touches down in the landing region on a fresh pose; it aborts to approaching
      // when the site is lost or the drone left the funnel, whatever else holds.
      {P::kLanding, kT, "", P::kLanding, kT},
      {P::kLanding, kT, "site_fresh", P::kLanding, kT},
      {P::kLanding, kT, "in_landing_region", P::kLanding, kT},
      {P::kLanding, kT, "site_fresh in_landing_region", P::kTouchdown, kT},
      {P::kLanding, kB, "site_fresh in_landing_region", P::kTouchdown, kB},
      {P::kLanding, kT, "site_lost_in_landing", P::kApproaching, kT},
      {P::kLanding, kT, "site_fresh outside_landing_funnel", P::kApproaching, kT},
      {P::kLanding, kT, "site_fresh in_landing_region outside_landing_funnel", P::kApproaching,
       kT},
      {P::kLanding, kB, "site_lost_in_landing in_landing_region", P::kApproaching, kB},
      // Touchdown and the failsafe are committed: only the thrust ramp ends them.
      {P::kTouchdown, kT, "", P::kTouchdown, kT},
      {P::kTouchdown, kT, "lost_at_ceiling site_lost_in_landing", P::kTouchdown, kT},
      {P::kTouchdown, kT, "thrust_ramp_done", P::kLanded, kT},
      {P::kTouchdown, kB, "thrust_ramp_done", P::kLanded, kB},
      {P::kFailsafe, kT, "", P::kFailsafe, kT},
      {P::kFailsafe, kT, "base_fresh at_takeoff_altitude site_fresh in_focus_region "
                         "heading_aligned", P::kFailsafe, kT},
      {P::kFailsafe, kT, "thrust_ramp_done", P::kLanded, kT},
      // Landed is final.
      {P::kLanded, kT, "base_fresh at_takeoff_altitude target_switchable site_fresh "
                       "in_focus_region heading_aligned in_landing_region lost_at_ceiling",
       P::kLanded, kT},
  };
  for (const Row& row : rows) {
    const PhaseTransition next = NextPhase(row.phase, row.site, Guards(row.guards));
    EXPECT_EQ(next, (PhaseTransition{row.next, row.next_site}))
        << ToString(row.phase) << " (" << ToString(row.site) << ") with {" << row.guards
        << "} went to " << ToString(next.phase) << " (" << ToString(next.site) << ")";
  }
}

TEST(RunningMax, IsTheLargestValueInTheWindowAndNeverBelowTheFloor) {
  RunningMax m;
  EXPECT_EQ(m.Max(0.0, 1.0, 0.5), 0.5);  // nothing pushed: the floor
  m.Push(0.0, 2.0);
  m.Push(0.5, 1.0);
  m.Push(0.9, NAN);  // ignored
  EXPECT_EQ(m.Max(0.9, 1.0, 0.5), 2.0);
  EXPECT_EQ(m.Max(1.2, 1.0, 0.5), 1.0);  // the 2.0 at t = 0 left the window
  EXPECT_EQ(m.Max(1.2, 1.0, 1.5), 1.5);  // the floor wins
  EXPECT_EQ(m.Max(2.0, 1.0, 0.5), 0.5);  // both left
  for (int k = 0; k < RunningMax::kCapacity; ++k) m.Push(3.0 + k * 1e-3, 0.1);
  m.Push(10.0, 0.2);  // the oldest overwritten first, the newest kept
  EXPECT_EQ(m.Max(10.0, 100.0, 0.0), 0.2);
}

TEST(RobustMission, TheVcbfKeepsTheRunningTiltAndTrackingMarginsOnlyWhenAskedTo) {
  // GIVEN the same ascent twice, once with the robust margin on
  MissionParams robust_params;
  robust_params.robust_margin.enabled = true;
  robust_params.robust_margin.tilt_floor_rad = 0.02;  // below what the window holds
  Mission paper(MissionParams{}, MakeSafetyFilter("cbf_qp"));
  Mission robust(robust_params, MakeSafetyFilter("cbf_qp"));
  MissionObservation obs;
  obs.base = Seen({0.3, 0.0, -1.2}, 0.0, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 0.0);
  obs.t_s = 0.0;
  paper.Step(obs);  // take-off -> ascending
  robust.Step(obs);
  // WHEN the camera's axis was 0.06 rad off Dbar's half a second ago and the tracker 0.05 m/s
  // off its command, and both are smaller now
  obs.t_s = obs.base->stamp_s = 0.5;
  obs.tilt_deviation_rad = 0.06;
  obs.tracking_error_mps = 0.05;
  robust.Step(obs);
  paper.Step(obs);
  obs.t_s = obs.base->stamp_s = 1.0;
  obs.tilt_deviation_rad = 0.01;
  obs.tracking_error_mps = 0.0;
  const MissionCommand r = robust.Step(obs);
  const MissionCommand c = paper.Step(obs);
  // THEN the paper's condition is -alpha h, and the robust one keeps the window's largest values:
  // -alpha (h - 0.06) + |dh/dp| 0.05
  ASSERT_TRUE(r.pose_trusted && c.pose_trusted);
  const MissionParams& p = robust.params();
  const double h = c.filter.h;
  EXPECT_NEAR(c.filter.bound, -p.alpha_v * h, 1e-12);
  EXPECT_NEAR(r.filter.h, h, 1e-12);
  const VisualLockingCbf vcbf(p.vcbf);
  const double gradient = vcbf.Evaluate(obs.base->pose.p_D_F).dh_dp.norm();
  EXPECT_NEAR(r.filter.bound, -p.alpha_v * (h - 0.06) + gradient * 0.05, 1e-12);
  // AND once the window has passed, the floors
  obs.t_s = obs.base->stamp_s = 2.0;
  const MissionCommand later = robust.Step(obs);
  EXPECT_NEAR(later.filter.bound,
              -p.alpha_v * (later.filter.h - p.robust_margin.tilt_floor_rad) +
                  gradient * p.robust_margin.tracking_error_floor_mps,
              1e-12);
}

}  // namespace
}  // namespace cbfnav::core
