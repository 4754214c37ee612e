// The attitude controller's setpoint entry (StepSetpoint): a given attitude and thrust, as a
// flight controller flies an offboard SET_ATTITUDE_TARGET, through the same PID as Step().
#include <cmath>

#include <gtest/gtest.h>

#include "cbfnav/core/control/attitude_controller.h"

namespace cbfnav::core {
namespace {

Eigen::Quaterniond Rx(double a) { return Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX())); }

AttitudeSetpointInput Level(const Eigen::Quaterniond& q_des, double thrust_N, double dt_s = 0.0) {
  AttitudeSetpointInput in;
  in.q_i_des = q_des;
  in.thrust_N = thrust_N;
  in.dt_s = dt_s;
  return in;
}

TEST(AttitudeSetpoint, OnTheSetpointThereIsNoTorqueAndTheThrustPassesThrough) {
  AttitudeController controller(AttitudeParams::Tuned());
  AttitudeSetpointInput in = Level(Rx(0.2), 17.5, 0.001);
  in.q_i_D = Rx(0.2);
  const AttitudeCommand out = controller.StepSetpoint(in);
  EXPECT_FALSE(out.input_invalid);
  EXPECT_LT(out.torque_D.norm(), 1e-12);
  EXPECT_DOUBLE_EQ(out.thrust_N, 17.5);  // not projected on the body axis: given as flown
  EXPECT_TRUE(out.q_i_des.isApprox(Rx(0.2), 1e-12));
}

TEST(AttitudeSetpoint, ARollSetpointRollsTheBodyTowardIt) {
  // GIVEN level, asked to roll right by 0.1 rad: e_R = 1/2 (R_des^T R - R^T R_des)^v = -sin(0.1) x.
  // THEN tau_x = -K_p e_R,x = +K_p sin(0.1) (no rate, no integral: dt = 0, outside the band).
  const AttitudeParams params = AttitudeParams::Tuned();
  AttitudeController controller(params);
  const AttitudeCommand out = controller.StepSetpoint(Level(Rx(0.1), 19.62));
  EXPECT_NEAR(out.e_R.x(), -std::sin(0.1), 1e-12);
  EXPECT_NEAR(out.torque_D.x(), params.K_p_Nm_per_rad.x() * std::sin(0.1), 1e-12);
  EXPECT_NEAR(out.torque_D.y(), 0.0, 1e-12);
  EXPECT_NEAR(out.torque_D.z(), 0.0, 1e-12);
}

TEST(AttitudeSetpoint, AgreesWithTheForceEntryOnTheSameDesiredAttitude) {
  // The force entry derives R_des from tau and flies tau's part along the body axis; given the
  // same R_des and that thrust, the setpoint entry must command the same torque.
  const Eigen::Vector3d tau_i(3.0, -1.0, -20.0);
  InertialState state;
  state.q_i_D = Eigen::Quaterniond(Eigen::AngleAxisd(0.05, Eigen::Vector3d(1, 2, 0).normalized()));
  state.omega_D = {0.1, -0.2, 0.05};
  AttitudeController by_force(AttitudeParams::Tuned()), by_setpoint(AttitudeParams::Tuned());
  for (int k = 0; k < 5; ++k) {  // a few steps, so the integral takes part
    const AttitudeCommand a = by_force.Step(MakeAttitudeInput(state, tau_i, 0.3, 0.001));
    AttitudeSetpointInput in;
    in.q_i_D = state.q_i_D;
    in.omega_D = state.omega_D;
    in.q_i_des = Eigen::Quaterniond(DesiredRotation(tau_i, 0.3));
    in.thrust_N = a.thrust_N;
    in.dt_s = 0.001;
    const AttitudeCommand b = by_setpoint.StepSetpoint(in);
    EXPECT_TRUE(a.torque_D.isApprox(b.torque_D, 1e-9)) << a.torque_D.transpose() << " vs "
                                                        << b.torque_D.transpose();
    EXPECT_DOUBLE_EQ(a.thrust_N, b.thrust_N);
  }
}

TEST(AttitudeSetpoint, AnInvalidSetpointKeepsTheLastValidOne) {
  AttitudeController controller(AttitudeParams::Tuned());
  controller.StepSetpoint(Level(Rx(0.1), 15.0));
  for (AttitudeSetpointInput bad : {Level(Eigen::Quaterniond(NAN, 0, 0, 0), 15.0),
                                    Level(Eigen::Quaterniond(0, 0, 0, 0), 15.0),
                                    Level(Rx(0.3), -1.0), Level(Rx(0.3), INFINITY)}) {
    const AttitudeCommand out = controller.StepSetpoint(bad);
    EXPECT_TRUE(out.input_invalid);
    EXPECT_DOUBLE_EQ(out.thrust_N, 15.0);
    EXPECT_TRUE(out.q_i_des.isApprox(Rx(0.1), 1e-12));
    EXPECT_TRUE(out.torque_D.allFinite());
  }
  AttitudeSetpointInput no_attitude = Level(Rx(0.1), 15.0);
  no_attitude.q_i_D = Eigen::Quaterniond(NAN, NAN, NAN, NAN);
  const AttitudeCommand out = controller.StepSetpoint(no_attitude);
  EXPECT_TRUE(out.input_invalid);
  EXPECT_TRUE(out.torque_D.isZero());
}

TEST(AttitudeSetpoint, ClosedLoopSettlesOnATiltedSetpoint) {
  // A rigid body with the X500's roll inertia (0.0217 kg m^2), the tuned PID at 1 kHz, asked for
  // 20 degrees of roll: within 0.5 s (the 15 rad/s design bandwidth) it is within a degree.
  AttitudeController controller(AttitudeParams::Tuned());
  const double J = 0.0217, dt = 0.001, target = 20.0 * M_PI / 180.0;
  double angle = 0.0, rate = 0.0;
  for (int k = 0; k < 500; ++k) {
    AttitudeSetpointInput in = Level(Rx(target), 19.62, dt);
    in.q_i_D = Rx(angle);
    in.omega_D = {rate, 0, 0};
    rate += dt * controller.StepSetpoint(in).torque_D.x() / J;
    angle += dt * rate;
  }
  EXPECT_NEAR(angle, target, 1.0 * M_PI / 180.0);
}

}  // namespace
}  // namespace cbfnav::core
