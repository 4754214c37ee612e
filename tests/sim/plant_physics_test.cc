// The plant's physics, each by a number that can be checked by hand.
#include <cmath>

#include <gtest/gtest.h>

#include "cbfnav/core/control/quad_x_mixer.h"
#include "cbfnav/sim/plant/quadrotor_plant.h"

namespace cbfnav::sim {
namespace {

constexpr double kG = 9.81;

QuadrotorParams NoDrag() {
  QuadrotorParams p;
  p.drag.linear_Ns_per_m.setZero();
  p.drag.quadratic_Ns2_per_m2.setZero();
  p.drag.rotational_Nms_per_rad.setZero();
  return p;
}

PlantState HighAbove() {  // 10 m above the ground, away from the robots
  PlantState s;
  s.p_W_D = {5.0, 5.0, -10.0};
  return s;
}

void RunFor(QuadrotorPlant* plant, double seconds, const Eigen::Vector4d& cmd,
            const Eigen::Vector3d& wind = Eigen::Vector3d::Zero()) {
  const long steps = std::lround(seconds / plant->dt_s());
  for (long i = 0; i < steps; ++i) plant->Step(cmd, wind);
}

TEST(PlantPhysics, FreeFallFollowsHalfGTSquared) {
  const World world;
  QuadrotorPlant plant(NoDrag(), world);
  plant.Reset(HighAbove());
  RunFor(&plant, 1.0, Eigen::Vector4d::Zero());
  // z-down: after 1 s, z = z0 + 9.81 / 2 = -5.095 m, v_z = +9.81 m/s (RK4 is exact here).
  EXPECT_NEAR(plant.state().p_W_D.z(), -10.0 + 0.5 * kG, 1e-9);
  EXPECT_NEAR(plant.state().v_W.z(), kG, 1e-9);
  EXPECT_NEAR(plant.state().v_W.head<2>().norm(), 0.0, 1e-12);
  EXPECT_NEAR(plant.time_s(), 1.0, 1e-9);
}

TEST(PlantPhysics, HoverThrustEqualsWeight) {
  // w_h = sqrt(m g / (4 k_f)) = sqrt(2 * 9.81 / (4 * 8.54858e-6)) = 757.48 rad/s: 4 k_f w_h^2 =
  // 19.62 N = m g, so a level drone with its rotors at w_h does not move.
  const World world;
  QuadrotorPlant plant(NoDrag(), world);
  const double w_h = plant.HoverRotorSpeed_radps();
  EXPECT_NEAR(w_h, 757.48, 0.01);
  PlantState s = HighAbove();
  s.rotor_speed_radps.setConstant(w_h);
  plant.Reset(s);
  RunFor(&plant, 2.0, Eigen::Vector4d::Constant(w_h));
  EXPECT_LT(plant.state().v_W.norm(), 1e-9);
  EXPECT_LT((plant.state().p_W_D - s.p_W_D).norm(), 1e-9);
  EXPECT_LT(plant.state().omega_D.norm(), 1e-9);
  // The controller's mixer, given the weight and no torque, asks for the same speeds.
  const core::QuadXMixer mixer;
  EXPECT_NEAR(mixer.Mix(2.0 * kG, Eigen::Vector3d::Zero()).speed_radps[0], w_h, 1e-9);
}

TEST(PlantPhysics, TorqueImpulseGivesAConservedAngularMomentum) {
  // A torque of [1, 0.5, 2] N m for 10 ms gives L = R J w = 0.01 [1, 0.5, 2] N m s (up to the
  // 3 mrad the body turns during the impulse). With no drag L then stays constant in W while
  // w_D precesses at (Jz - Jx) / Jx w_z = 0.42 rad/s (J is not isotropic: w x J w matters).
  const World world;
  QuadrotorPlant plant(NoDrag(), world);
  plant.Reset(HighAbove());
  const Eigen::Vector3d torque(1.0, 0.5, 2.0);
  const Eigen::Vector3d hold_W(0.0, 0.0, -2.0 * kG);  // keeps it in the air, adds no torque
  plant.SetExternalWrench(hold_W, torque);
  RunFor(&plant, 0.01, Eigen::Vector4d::Zero());
  plant.SetExternalWrench(hold_W, Eigen::Vector3d::Zero());

  const Eigen::Vector3d J = plant.params().inertia_kgm2;
  const auto momentum_W = [&] {
    return Eigen::Vector3d(plant.state().q_W_D * J.cwiseProduct(plant.state().omega_D));
  };
  const Eigen::Vector3d L0 = momentum_W();
  EXPECT_TRUE(L0.isApprox(0.01 * torque, 5e-3));
  const Eigen::Vector3d w0 = plant.state().omega_D;
  const double energy0 = 0.5 * w0.dot(J.cwiseProduct(w0));
  RunFor(&plant, 3.0, Eigen::Vector4d::Zero());
  EXPECT_LT((momentum_W() - L0).norm(), 1e-12);
  const Eigen::Vector3d w = plant.state().omega_D;
  EXPECT_NEAR(0.5 * w.dot(J.cwiseProduct(w)), energy0, 1e-12);
  EXPECT_GT((w - w0).head<2>().norm(), 0.5 * w0.head<2>().norm());  // it did precess
}

TEST(PlantPhysics, TorqueFreeSpinPrecessesAtTheEulerRate) {
  // Axisymmetric J (Jx = Jy): w_x + i w_y turns at lambda = (Jz - Jx) / Jx w_z in D.
  // With w = [0.5, 0, 10] rad/s: lambda = (0.040 - 0.0217) / 0.0217 * 10 = 8.433 rad/s.
  const World world;
  QuadrotorPlant plant(NoDrag(), world);
  PlantState s = HighAbove();
  s.omega_D = {0.5, 0.0, 10.0};
  plant.Reset(s);
  const double t = 0.3;
  RunFor(&plant, t, Eigen::Vector4d::Zero());
  const double lambda = (0.040 - 0.0217) / 0.0217 * 10.0;
  EXPECT_NEAR(plant.state().omega_D.x(), 0.5 * std::cos(lambda * t), 1e-6);
  EXPECT_NEAR(plant.state().omega_D.y(), 0.5 * std::sin(lambda * t), 1e-6);
  EXPECT_NEAR(plant.state().omega_D.z(), 10.0, 1e-9);
}

TEST(PlantPhysics, MotorLagIsFirstOrderWithItsTimeConstants) {
  const World world;
  QuadrotorPlant plant(NoDrag(), world);
  plant.Reset(HighAbove());
  // Up: 0 -> 500 rad/s with T_up = 12.5 ms reaches 500 (1 - e^-2) = 432.33 rad/s after 2 T_up.
  RunFor(&plant, 0.025, Eigen::Vector4d::Constant(500.0));
  EXPECT_NEAR(plant.state().rotor_speed_radps[0], 500.0 * (1.0 - std::exp(-2.0)), 0.05);
  // Down: from 500 rad/s to 0 with T_down = 25 ms: 500 / e = 183.94 rad/s after T_down.
  PlantState s = HighAbove();
  s.rotor_speed_radps.setConstant(500.0);
  plant.Reset(s);
  RunFor(&plant, 0.025, Eigen::Vector4d::Zero());
  EXPECT_NEAR(plant.state().rotor_speed_radps[3], 500.0 * std::exp(-1.0), 0.05);
}

TEST(PlantPhysics, CommandsAreSaturatedAndNonFiniteOnesStopTheRotor) {
  const World world;
  QuadrotorPlant plant(NoDrag(), world);
  plant.Reset(HighAbove());
  RunFor(&plant, 0.5, Eigen::Vector4d(5000.0, -100.0, std::nan(""), 800.0));
  EXPECT_NEAR(plant.state().rotor_speed_radps[0], 1000.0, 1e-6);  // max speed
  EXPECT_NEAR(plant.state().rotor_speed_radps[1], 0.0, 1e-12);    // min speed
  EXPECT_NEAR(plant.state().rotor_speed_radps[2], 0.0, 1e-12);    // NaN -> 0
  EXPECT_NEAR(plant.state().rotor_speed_radps[3], 800.0, 1e-6);
  EXPECT_EQ(plant.invalid_command_count(), 500);
  EXPECT_TRUE(plant.state().p_W_D.allFinite());
}

TEST(PlantPhysics, WindDragActsOnTheAirRelativeVelocity) {
  // A level drone at rest, hovering, in 5 m/s of wind along X_W: v_air = -5 m/s, so the drag is
  // (0.25 * 5 + 0.05 * 25) = 2.5 N along +X, an acceleration of 2.5 / 2 = 1.25 m/s^2.
  const World world;
  QuadrotorPlant plant(QuadrotorParams{}, world);
  PlantState s = HighAbove();
  const double w_h = plant.HoverRotorSpeed_radps();
  s.rotor_speed_radps.setConstant(w_h);
  plant.Reset(s);
  RunFor(&plant, 0.01, Eigen::Vector4d::Constant(w_h), Eigen::Vector3d(5.0, 0.0, 0.0));
  EXPECT_NEAR(plant.state().v_W.x() / 0.01, 1.25, 0.01);
  EXPECT_NEAR(plant.state().v_W.y(), 0.0, 1e-12);
  // Moving with the air, there is no drag.
  s.v_W = {5.0, 0.0, 0.0};
  plant.Reset(s);
  RunFor(&plant, 0.01, Eigen::Vector4d::Constant(w_h), Eigen::Vector3d(5.0, 0.0, 0.0));
  EXPECT_NEAR(plant.state().v_W.x(), 5.0, 1e-12);
}

TEST(PlantPhysics, RotorTorquesTurnTheBodyTheWayTheMixerSays) {
  // Roll right (+x) from the mixer's rotor speeds: after 0.2 s the body rolls right.
  const World world;
  QuadrotorPlant plant(NoDrag(), world);
  const core::QuadXMixer mixer;
  PlantState s = HighAbove();
  const Eigen::Vector4d cmd = mixer.Mix(2.0 * kG, {0.05, -0.03, 0.01}).speed_radps;
  s.rotor_speed_radps = cmd;
  plant.Reset(s);
  RunFor(&plant, 0.2, cmd);
  // w = tau / J t: [0.05 / 0.0217, -0.03 / 0.0217, 0.01 / 0.04] * 0.2 (to first order).
  const Eigen::Vector3d w = plant.state().omega_D;
  EXPECT_NEAR(w.x(), 0.05 / 0.0217 * 0.2, 0.01);
  EXPECT_NEAR(w.y(), -0.03 / 0.0217 * 0.2, 0.01);
  EXPECT_NEAR(w.z(), 0.01 / 0.040 * 0.2, 0.005);
}

TEST(PlantParams, InvalidValuesAreNamed) {
  QuadrotorParams p;
  p.mass_kg = -2.0;
  EXPECT_NE(p.Validate().find("mass_kg = -2"), std::string::npos);
  p = {};
  p.gear.stiffness_N_per_m = 1e8;  // too stiff for 1 kHz RK4
  EXPECT_NE(p.Validate().find("RK4 stability"), std::string::npos);
  const World world;
  EXPECT_THROW(QuadrotorPlant(p, world), std::invalid_argument);
}

}  // namespace
}  // namespace cbfnav::sim
