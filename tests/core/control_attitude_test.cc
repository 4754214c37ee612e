// The desired rotation and the attitude PID of eq. (att_control).
#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cbfnav/core/control/attitude_controller.h"

namespace cbfnav::core {
namespace {

Eigen::Matrix3d Rx(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).matrix(); }
Eigen::Matrix3d Rz(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).matrix(); }

void ExpectRotation(const Eigen::Matrix3d& R) {
  EXPECT_TRUE((R.transpose() * R).isIdentity(1e-12));
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
}

TEST(AttitudeTuning, TheX500sTuningGivesItsGainsAndOtherInertiasScaleThem) {
  // The X500's inertia, 15/15/5 rad/s, damping 0.7: K_p = J w^2, K_d = 2 zeta w J, K_i = K_p w/10.
  const AttitudeParams x500 = AttitudeParams::Tuned();
  EXPECT_DOUBLE_EQ(x500.K_p_Nm_per_rad.x(), 4.8825);  // 0.0217 * 15^2
  EXPECT_DOUBLE_EQ(x500.K_p_Nm_per_rad.z(), 1.0);     // 0.040 * 5^2
  EXPECT_DOUBLE_EQ(x500.K_d_Nms_per_rad.y(), 0.4557);  // 2 * 0.7 * 15 * 0.0217
  EXPECT_DOUBLE_EQ(x500.K_d_Nms_per_rad.z(), 0.28);
  EXPECT_DOUBLE_EQ(x500.K_i_Nm_per_rad_s.x(), 7.32375);  // 4.8825 * 15 / 10
  // Twice the inertia: twice the gains (exactly, a power of two); half the bandwidth: K_p / 4.
  AttitudeTuning heavy;
  heavy.inertia_kgm2 *= 2.0;
  EXPECT_EQ(AttitudeParams::Tuned(heavy).K_p_Nm_per_rad, 2.0 * x500.K_p_Nm_per_rad);
  EXPECT_EQ(AttitudeParams::Tuned(heavy).K_d_Nms_per_rad, 2.0 * x500.K_d_Nms_per_rad);
  AttitudeTuning slow;
  slow.bandwidth_radps *= 0.5;
  EXPECT_EQ(AttitudeParams::Tuned(slow).K_p_Nm_per_rad, 0.25 * x500.K_p_Nm_per_rad);
  AttitudeTuning bad;
  bad.inertia_kgm2.z() = 0.0;
  EXPECT_THAT([&] { AttitudeParams::Tuned(bad); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  ::testing::HasSubstr("inertia_kgm2 = [0.0217, 0.0217, 0]")));
}

TEST(DesiredRotation, HoverForceGivesLevelAttitudeAtTheHeading) {
  // tau = m G points up (-z): Z_des = -tau/||tau|| = +z, the body's down axis.
  EXPECT_TRUE(DesiredRotation({0, 0, -19.62}, 0.0).isApprox(Eigen::Matrix3d::Identity(), 1e-15));
  EXPECT_TRUE(DesiredRotation({0, 0, -19.62}, std::numbers::pi / 2).isApprox(Rz(std::numbers::pi / 2), 1e-15));
}

TEST(DesiredRotation, ForwardForcePitchesTheNoseDown) {
  // Accelerating along +X_W needs the thrust (along -Z_D) tilted forward: Z_D = (-1, 0, 1)/sqrt2,
  // and the nose X_D = (1, 0, 1)/sqrt2 points forward and down (z-down: positive z).
  const Eigen::Matrix3d R = DesiredRotation({5, 0, -5}, 0.0);
  ExpectRotation(R);
  EXPECT_TRUE(R.col(2).isApprox(Eigen::Vector3d(-1, 0, 1) / std::sqrt(2.0), 1e-12));
  EXPECT_TRUE(R.col(0).isApprox(Eigen::Vector3d(1, 0, 1) / std::sqrt(2.0), 1e-12));
  EXPECT_TRUE(R.col(1).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
}

TEST(DesiredRotation, DegenerateForcesStillGiveARotation) {
  ExpectRotation(DesiredRotation({0, 0, 0}, 0.3));        // no force: level
  ExpectRotation(DesiredRotation({0, 0, 4}, 0.3));        // downward: level
  ExpectRotation(DesiredRotation({1, 0, -1e-12}, 0.0));   // Z almost along X'
}

TEST(AttitudeError, IsMinusSinAngleAboutTheAxisToTurn) {
  // R = I, R_des = Rx(theta): e_R = 1/2 (Rx(-theta) - Rx(theta))^v = -sin(theta) x.
  for (const double theta : {0.1, 0.5, 1.0472}) {
    const Eigen::Vector3d e = AttitudeError(Eigen::Matrix3d::Identity(), Rx(theta));
    EXPECT_NEAR(e.x(), -std::sin(theta), 1e-15);
    EXPECT_NEAR(e.tail<2>().norm(), 0.0, 1e-15);
  }
}

TEST(AttitudeController, TurnsTowardTheDesiredRotation) {
  // The paper prints epsilon = 1/2 (R^T R_des - R_des^T R)^v, which for R = I, R_des = Rx(0.1)
  // is +sin(0.1) x, and tau = -K_p epsilon: a negative torque about x, turning away from
  // R_des. Our tau = -K_p e_R with e_R = -epsilon must be positive about x.
  const Eigen::Matrix3d R_des = Rx(0.1);
  const Eigen::Vector3d paper_epsilon =
      0.5 * Vee(R_des - R_des.transpose());  // R = I
  ASSERT_NEAR(paper_epsilon.x(), std::sin(0.1), 1e-15);

  AttitudeController controller(AttitudeParams::Paper());
  AttitudeInput in;
  // A force whose desired rotation is Rx(0.1): Z_des = Rx(0.1) z = (0, -sin, cos).
  in.tau_p_i = -20.0 * R_des.col(2);
  in.dt_s = 0.0;  // no integral yet
  const AttitudeCommand out = controller.Step(in);
  EXPECT_TRUE(out.q_i_des.toRotationMatrix().isApprox(R_des, 1e-12));
  EXPECT_NEAR(out.torque_D.x(), 0.1 * std::sin(0.1), 1e-12);  // K_p sin(theta) > 0
  EXPECT_NEAR(out.torque_D.tail<2>().norm(), 0.0, 1e-12);
}

TEST(AttitudeController, DampsBodyRate) {
  AttitudeController controller(AttitudeParams::Paper());
  AttitudeInput in;
  in.tau_p_i = {0, 0, -20};
  in.omega_D = {1.0, -2.0, 0.5};
  const AttitudeCommand out = controller.Step(in);
  EXPECT_TRUE(out.torque_D.isApprox(-0.03 * in.omega_D, 1e-12));  // -K_d e_omega
}

TEST(AttitudeController, IntegralAccumulatesAndIsLimitedInTorque) {
  AttitudeParams p = AttitudeParams::Paper();
  AttitudeController controller(p);
  AttitudeInput in;
  in.q_i_D = Eigen::Quaterniond(Rx(-0.2));  // rolled left, desired level
  in.tau_p_i = {0, 0, -20};
  in.dt_s = 0.01;
  controller.Step(in);
  EXPECT_NEAR(controller.integral_rad_s().x(), 0.01 * std::sin(-0.2), 1e-15);
  for (int i = 0; i < 100000; ++i) controller.Step(in);  // 1000 s: far beyond the limit
  EXPECT_NEAR(p.K_i_Nm_per_rad_s.x() * controller.integral_rad_s().x(),
              -p.max_integral_torque_Nm.x(), 1e-12);
}

TEST(AttitudeController, ThrustIsTheForceAlongTheCurrentThrustAxis) {
  AttitudeController controller(AttitudeParams::Tuned());
  AttitudeInput in;
  in.q_i_D = Eigen::Quaterniond(Rx(std::numbers::pi / 3));  // tilted 60 degrees
  in.tau_p_i = {0, 0, -20};
  EXPECT_NEAR(controller.Step(in).thrust_N, 20.0 * std::cos(std::numbers::pi / 3), 1e-12);
  in.q_i_D = Eigen::Quaterniond(Rx(std::numbers::pi));  // upside down: no useful thrust
  EXPECT_EQ(controller.Step(in).thrust_N, 0.0);
}

TEST(AttitudeController, NonFiniteInputsGiveASafeCommand) {
  AttitudeController controller(AttitudeParams::Tuned());
  AttitudeInput in;
  in.tau_p_i = {2, 0, -20};
  in.dt_s = 0.001;
  const AttitudeCommand good = controller.Step(in);
  const double nan = std::numeric_limits<double>::quiet_NaN();

  AttitudeInput bad_attitude = in;
  bad_attitude.q_i_D.coeffs() << nan, 0, 0, 1;
  AttitudeCommand out = controller.Step(bad_attitude);
  EXPECT_TRUE(out.input_invalid);
  EXPECT_EQ(out.torque_D, Eigen::Vector3d::Zero());
  EXPECT_EQ(out.thrust_N, good.thrust_N);

  AttitudeInput bad_force = in;
  bad_force.tau_p_i.x() = nan;
  out = controller.Step(bad_force);
  EXPECT_TRUE(out.input_invalid);
  EXPECT_TRUE(out.torque_D.allFinite());
  EXPECT_TRUE(out.q_i_des.isApprox(good.q_i_des, 1e-12));  // keeps the last R_des
  EXPECT_EQ(out.thrust_N, good.thrust_N);

  AttitudeInput zero_quaternion = in;
  zero_quaternion.q_i_D.coeffs().setZero();
  EXPECT_TRUE(controller.Step(zero_quaternion).input_invalid);
}

TEST(AttitudeParams, TunedGainsFollowTheirBandwidthDesign) {
  // K_p = J w^2, K_d = 2 zeta w J with J = 0.0217 (0.040 yaw), w = 15 (5) rad/s, zeta = 0.7.
  const AttitudeParams p = AttitudeParams::Tuned();
  EXPECT_NEAR(p.K_p_Nm_per_rad.x(), 0.0217 * 225.0, 1e-12);
  EXPECT_NEAR(p.K_d_Nms_per_rad.y(), 2.0 * 0.7 * 15.0 * 0.0217, 1e-12);
  EXPECT_NEAR(p.K_p_Nm_per_rad.z(), 0.040 * 25.0, 1e-12);
  EXPECT_TRUE(p.Validate().empty());
  AttitudeParams bad = p;
  bad.K_p_Nm_per_rad.z() = -1.0;
  EXPECT_THAT(bad.Validate(), ::testing::HasSubstr("K_p_Nm_per_rad"));
}

}  // namespace
}  // namespace cbfnav::core
