// The adaptive velocity tracker of eq. (error), (pos_control), (kappa), (hatM).
#include <cmath>
#include <numbers>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cbfnav/core/control/adaptive_velocity_controller.h"
#include "cbfnav/core/control/vehicle_state.h"

namespace cbfnav::core {
namespace {

using ::testing::HasSubstr;

TEST(AdaptiveVelocityParams, PaperPresetHoldsThePapersValues) {
  const AdaptiveVelocityParams p = AdaptiveVelocityParams::Paper();
  EXPECT_EQ(p.eta_kappa_per_s, 2.5);
  EXPECT_EQ(p.eta_m_per_s, 0.5);
  EXPECT_EQ(p.kappa0_N, 0.01);
  EXPECT_EQ(p.m0_kg, 0.1);
  EXPECT_EQ(p.gamma_kappa, 1.0);
  EXPECT_EQ(p.gamma_m, 1.0);
  EXPECT_EQ(p.gamma_d, 0.0);  // no disturbance estimate in the paper
  EXPECT_TRUE(p.Validate().empty());
  EXPECT_TRUE(AdaptiveVelocityParams::Tuned().Validate().empty());
}

TEST(AdaptiveVelocityParams, InvalidFieldIsNamedWithItsValue) {
  AdaptiveVelocityParams p;
  p.m0_kg = -1.0;
  EXPECT_THAT(p.Validate(), HasSubstr("m0_kg = -1"));
  p = {};
  p.K_v_Ns_per_m.y() = 0.0;
  EXPECT_THAT(p.Validate(), HasSubstr("K_v_Ns_per_m = [12, 0, 20]"));
  p = {};
  p.m_max_kg = 0.08;  // below m0
  EXPECT_THAT(p.Validate(), HasSubstr("m_min_kg <= m0_kg <= m_max_kg"));
  EXPECT_THROW(AdaptiveVelocityController{p}, std::invalid_argument);
}

TEST(AdaptiveVelocityController, FirstStepMatchesTheEquationsByHand) {
  // GIVEN the paper preset at rest, asked to climb at 0.1 m/s (z-down: v_des_z = -0.1)
  AdaptiveVelocityController controller(AdaptiveVelocityParams::Paper());
  const double dt = 0.01;
  // WHEN one step is taken
  const VelocityCommand out = controller.Step({0, 0, 0}, {0, 0, -0.1}, dt);
  // THEN e = v - v_des = [0, 0, 0.1] and
  //   tau_z = -K_v e - kappa e / sqrt(e^2 + delta^2) + m G
  //         = -20 * 0.1 - 0.01 * 0.1 / sqrt(0.01 + 0.0004) - 0.1 * 9.81 = -2.990806
  EXPECT_DOUBLE_EQ(out.e_i.z(), 0.1);
  EXPECT_NEAR(out.tau_p_i.z(), -2.0 - 0.01 * 0.1 / std::sqrt(0.0104) - 0.981, 1e-12);
  EXPECT_DOUBLE_EQ(out.tau_p_i.x(), 0.0);
  EXPECT_FALSE(out.saturated);
  // and Euler steps of the laws:
  //   kappa = 0.01 + 0.01 (0.1 - 2.5 * 0.01) = 0.01075
  //   m     = 0.1 + 0.01 (-e.G - 0.5 * 0.1) = 0.1 + 0.01 (0.981 - 0.05) = 0.10931
  EXPECT_NEAR(out.kappa_hat_N, 0.01075, 1e-15);
  EXPECT_NEAR(out.m_hat_kg, 0.10931, 1e-15);
}

TEST(AdaptiveVelocityController, MassEstimateGrowsWhenSinkingAndShrinksWhenClimbing) {
  // z-down with G = [0, 0, -9.81]: sinking (v_z > v_des_z) gives -e.G = 9.81 e_z > 0.
  AdaptiveVelocityParams p = AdaptiveVelocityParams::Paper();
  p.eta_m_per_s = 0.0;  // isolate the gradient term
  p.m0_kg = 1.0;
  AdaptiveVelocityController sinking(p);
  AdaptiveVelocityController climbing(p);
  for (int i = 0; i < 100; ++i) {
    sinking.Step({0, 0, 0.05}, {0, 0, 0}, 0.001);
    climbing.Step({0, 0, -0.05}, {0, 0, 0}, 0.001);
  }
  // 0.1 s at 9.81 * 0.05 kg/s
  EXPECT_NEAR(sinking.m_hat_kg(), 1.0 + 0.1 * 9.81 * 0.05, 1e-12);
  EXPECT_NEAR(climbing.m_hat_kg(), 1.0 - 0.1 * 9.81 * 0.05, 1e-12);
}

TEST(AdaptiveVelocityController, HorizontalErrorDoesNotMoveTheMassEstimate) {
  AdaptiveVelocityParams p = AdaptiveVelocityParams::Paper();
  p.m0_kg = 2.0;
  AdaptiveVelocityController controller(p);
  const double m_before = controller.m_hat_kg();
  const VelocityCommand out = controller.Step({0.3, -0.2, 0}, {0, 0, 0}, 0.001);
  EXPECT_NEAR(out.m_hat_kg, m_before - 0.001 * 0.5 * m_before, 1e-15);  // leakage only
  EXPECT_LT(out.tau_p_i.x(), 0.0);  // pushes against the error
  EXPECT_GT(out.tau_p_i.y(), 0.0);
}

TEST(AdaptiveVelocityController, LeakageSteadyStatesAreGammaErrorOverEta) {
  // A held error e: kappa -> ||e|| / eta_kappa, m -> 9.81 e_z / eta_m (eq. kappa, hatM at rest).
  AdaptiveVelocityController controller(AdaptiveVelocityParams::Paper());
  for (int i = 0; i < 40000; ++i) controller.Step({0, 0, 0.08}, {0, 0, 0}, 0.001);
  EXPECT_NEAR(controller.kappa_hat_N(), 0.08 / 2.5, 1e-6);
  EXPECT_NEAR(controller.m_hat_kg(), 9.81 * 0.08 / 0.5, 1e-4);
}

TEST(AdaptiveVelocityController, EstimatesStayWithinTheirProjectionBounds) {
  AdaptiveVelocityParams p = AdaptiveVelocityParams::Tuned();
  p.eta_kappa_per_s = p.eta_m_per_s = p.eta_d_per_s = 0.0;  // no leakage: only projection bounds
  p.max_thrust_N = 1e6;  // never saturate, so the laws keep integrating
  p.max_tilt_rad = 1.4;
  p.min_thrust_N = 0.1;
  AdaptiveVelocityController up(p);
  for (int i = 0; i < 20000; ++i) up.Step({5, 5, 5}, {0, 0, 0}, 0.001);
  EXPECT_DOUBLE_EQ(up.m_hat_kg(), p.m_max_kg);
  EXPECT_DOUBLE_EQ(up.kappa_hat_N(), p.kappa_max_N);
  EXPECT_NEAR(up.d_hat_N().norm(), p.d_max_N, 1e-12);
  // Climbing 1 cm/s too fast: m_hat falls at 0.0981 kg/s and stops at m_min.
  p.m0_kg = 0.2;
  AdaptiveVelocityController down(p);
  for (int i = 0; i < 3000; ++i) down.Step({0, 0, -0.01}, {0, 0, 0}, 0.001);
  EXPECT_DOUBLE_EQ(down.m_hat_kg(), p.m_min_kg);
}

TEST(AdaptiveVelocityController, DisturbanceEstimateIntegratesHorizontalErrorOnly) {
  AdaptiveVelocityParams params = AdaptiveVelocityParams::Tuned();
  params.gain_reference_mass_kg = 0.0;  // fixed gains: the next test scales them
  AdaptiveVelocityController controller(params);
  const VelocityCommand out = controller.Step({0.1, 0, 0.1}, {0, 0, 0}, 0.01);
  EXPECT_NEAR(out.d_hat_N.x(), -0.01 * params.gamma_d * 0.1, 1e-15);  // -gamma_d e_x dt
  EXPECT_EQ(out.d_hat_N.y(), 0.0);
}

TEST(AdaptiveVelocityController, HorizontalGainsFollowTheMassEstimateWithinTheEnvelope) {
  // GIVEN the tuned gains (K_v_xy 12 N s/m, gamma_d 30 for a 2 kg vehicle), the mass estimate
  // started at m0 and held there (no adaptation), and a 0.1 m/s error along x
  const auto first_step = [](double m0_kg, double reference_kg) {
    AdaptiveVelocityParams p = AdaptiveVelocityParams::Tuned();
    p.m0_kg = m0_kg;
    p.gamma_m = 0.0;
    p.eta_m_per_s = 0.0;
    p.gain_reference_mass_kg = reference_kg;
    AdaptiveVelocityController controller(p);
    return controller.Step({0.1, 0.0, 0.0}, {0.0, 0.0, 0.0}, 0.01);
  };
  // The kappa term of a 0.1 m/s error on one axis, as in the first test: kappa0 e / sqrt(e^2 +
  // delta^2).
  const double kappa_term = 0.01 * 0.1 / std::sqrt(0.01 + 0.0004);
  // WHEN the estimate is 1.6 kg THEN K_v and gamma_d are 1.6 / 2 of theirs
  const VelocityCommand light = first_step(1.6, 2.0);
  EXPECT_NEAR(light.tau_p_i.x(), -12.0 * 0.8 * 0.1 - kappa_term, 1e-12);
  EXPECT_NEAR(light.d_hat_N.x(), -0.01 * 30.0 * 0.8 * 0.1, 1e-15);
  // outside the +-20 % envelope the factor stops at its bounds
  EXPECT_NEAR(first_step(0.5, 2.0).tau_p_i.x(), -12.0 * 0.8 * 0.1 - kappa_term, 1e-12);
  EXPECT_NEAR(first_step(3.0, 2.0).tau_p_i.x(), -12.0 * 1.2 * 0.1 - kappa_term, 1e-12);
  // and with no reference mass the gains are fixed (the paper's law)
  EXPECT_NEAR(first_step(1.6, 0.0).tau_p_i.x(), -12.0 * 0.1 - kappa_term, 1e-12);
  // The vertical gain never scales: a sinking error gets K_v_z = 20 whatever the estimate.
  AdaptiveVelocityParams p = AdaptiveVelocityParams::Tuned();
  p.m0_kg = 1.6;
  AdaptiveVelocityController controller(p);
  const VelocityCommand sinking = controller.Step({0.0, 0.0, 0.1}, {0.0, 0.0, 0.0}, 0.01);
  EXPECT_NEAR(sinking.tau_p_i.z(), -20.0 * 0.1 - kappa_term - 1.6 * kGravity_mps2, 1e-12);
  // A bad envelope is named.
  p.gain_scale_min = 0.0;
  EXPECT_THAT(p.Validate(), HasSubstr("gain_scale_min = 0"));
}

TEST(AdaptiveVelocityController, AFrameSwitchTurnsTheDisturbanceEstimateWithTheAxes) {
  // GIVEN a disturbance estimate learned in W along +X_W (the drone drifts -X_W: e_x < 0)
  const AdaptiveVelocityParams params = AdaptiveVelocityParams::Tuned();
  AdaptiveVelocityController controller(params);
  for (int i = 0; i < 10; ++i) controller.Step({-0.1, 0, 0}, {0, 0, 0}, 0.01);
  const double d = controller.d_hat_N().x();
  ASSERT_GT(d, 0.0);
  ASSERT_EQ(controller.d_hat_N().y(), 0.0);
  const double kappa = controller.kappa_hat_N(), m = controller.m_hat_kg();
  // WHEN the frame becomes paper setting 1's T, whose X_T is -Y_W and Y_T is +X_W
  // (R_W^T = Rz(-90 deg), so the new axes from the old are R_T^W = Rz(+90 deg))
  controller.ChangeFrame(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ())
                             .toRotationMatrix());
  // THEN the same force in T's axes, +X_W = +Y_T, of the same size; the scalars are kept
  EXPECT_NEAR(controller.d_hat_N().x(), 0.0, 1e-15);
  EXPECT_NEAR(controller.d_hat_N().y(), d, 1e-15);
  EXPECT_EQ(controller.kappa_hat_N(), kappa);
  EXPECT_EQ(controller.m_hat_kg(), m);
  // and a tracked velocity pushes along it: tau_y = +d at zero error
  const VelocityCommand out = controller.Step({0, 0, 0}, {0, 0, 0}, 0.0);
  EXPECT_NEAR(out.tau_p_i.x(), 0.0, 1e-12);
  EXPECT_NEAR(out.tau_p_i.y(), d, 1e-12);
  // A non-finite rotation keeps the estimate instead of making it NaN
  controller.ChangeFrame(Eigen::Matrix3d::Constant(std::nan("")));
  EXPECT_NEAR(controller.d_hat_N().y(), d, 1e-15);
}

TEST(SmoothedUnit, IsZeroAtZeroAndUnitFarFromIt) {
  EXPECT_EQ(SmoothedUnit(Eigen::Vector3d::Zero(), 0.02).norm(), 0.0);
  EXPECT_NEAR(SmoothedUnit({0.02, 0, 0}, 0.02).x(), 1.0 / std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(SmoothedUnit({0, 3, 4}, 0.02).norm(), 5.0 / std::sqrt(25.0 + 0.0004), 1e-15);
}

TEST(LimitThrustVector, CutsTiltFirstThenMagnitudeAndKeepsAnUpwardPart) {
  ThrustSaturation saturated;
  const double tilt = 35.0 * std::numbers::pi / 180.0;
  // Tilt: up = 10 N allows 10 tan(35 deg) = 7.0021 N horizontally.
  Eigen::Vector3d tau = LimitThrustVector({20, 0, -10}, 1.0, 30.0, tilt, &saturated);
  EXPECT_TRUE(saturated.any());
  EXPECT_NEAR(tau.x(), 10.0 * std::tan(tilt), 1e-12);
  EXPECT_DOUBLE_EQ(tau.z(), -10.0);
  // Magnitude: 40 N up is cut to 30 N and leaves nothing horizontal.
  tau = LimitThrustVector({3, 0, -40}, 1.0, 30.0, tilt, &saturated);
  EXPECT_TRUE(saturated.any());
  EXPECT_DOUBLE_EQ(tau.z(), -30.0);
  EXPECT_DOUBLE_EQ(tau.x(), 0.0);
  // A downward force cannot be made: the minimum thrust points up.
  tau = LimitThrustVector({0, 0, 5}, 1.0, 30.0, tilt, &saturated);
  EXPECT_TRUE(saturated.any());
  EXPECT_DOUBLE_EQ(tau.z(), -1.0);
  // Inside the limits nothing changes.
  tau = LimitThrustVector({1, -2, -20}, 1.0, 30.0, tilt, &saturated);
  EXPECT_FALSE(saturated.any());
  EXPECT_EQ(tau, Eigen::Vector3d(1, -2, -20));
}

TEST(AdaptiveVelocityController, SaturationStopsAdaptingIntoTheLimit) {
  AdaptiveVelocityParams p = AdaptiveVelocityParams::Paper();
  p.eta_m_per_s = 0.0;
  p.eta_kappa_per_s = 0.0;
  p.m0_kg = 4.0;
  p.max_thrust_N = 20.0;  // 4 kg * 9.81 = 39 N: at the thrust limit from the start
  AdaptiveVelocityController heavy(p);
  // GIVEN sinking at the thrust limit: WHEN stepped THEN m_hat and kappa_hat do not grow
  VelocityCommand out = heavy.Step({0, 0, 0.5}, {0, 0, 0}, 0.01);
  EXPECT_TRUE(out.saturated);
  EXPECT_EQ(out.m_hat_kg, 4.0);
  EXPECT_EQ(out.kappa_hat_N, p.kappa0_N);
  // GIVEN climbing too fast at the limit: THEN m_hat may shrink, out of the limit
  out = heavy.Step({0, 0, -0.5}, {0, 0, 0}, 0.01);
  EXPECT_LT(out.m_hat_kg, 4.0);

  // GIVEN the minimum thrust (m_hat G = 0.49 N < 1 N) and sinking: THEN m_hat grows out of it
  p = AdaptiveVelocityParams::Paper();
  p.m0_kg = 0.05;
  p.m_min_kg = 0.01;
  AdaptiveVelocityController light(p);
  // (tau_z = -20 * 0.01 - 0.0045 - 0.4905 = -0.695: raised to -1)
  out = light.Step({0, 0, 0.01}, {0, 0, 0}, 0.01);
  EXPECT_TRUE(out.saturated);
  EXPECT_NEAR(out.m_hat_kg, 0.05 + 0.01 * (9.81 * 0.01 - 0.5 * 0.05), 1e-15);
  // and climbing too fast at the minimum thrust: m_hat may not shrink further into it
  const double m_before = out.m_hat_kg;
  out = light.Step({0, 0, -0.1}, {0, 0, 0}, 0.01);
  EXPECT_TRUE(out.saturated);
  EXPECT_EQ(out.m_hat_kg, m_before);
}

TEST(AdaptiveVelocityController, NonFiniteInputGivesTheHoldForceAndKeepsTheEstimates) {
  AdaptiveVelocityController controller(AdaptiveVelocityParams::Tuned());
  for (int i = 0; i < 1000; ++i) controller.Step({0, 0, 0.1}, {0, 0, 0}, 0.001);
  const double m = controller.m_hat_kg();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const auto& [v, dt] : {std::pair{Eigen::Vector3d(nan, 0, 0), 0.001},
                              std::pair{Eigen::Vector3d(0, 0, INFINITY), 0.001},
                              std::pair{Eigen::Vector3d(0, 0, 0), -0.001},
                              std::pair{Eigen::Vector3d(0, 0, 0), nan}}) {
    const VelocityCommand out = controller.Step(v, {0, 0, 0}, dt);
    EXPECT_TRUE(out.input_invalid);
    EXPECT_TRUE(out.tau_p_i.allFinite());
    EXPECT_NEAR(out.tau_p_i.z(), -m * kGravity_mps2, 1e-12);  // level hold at m_hat
    EXPECT_EQ(out.m_hat_kg, m);
  }
}

TEST(AdaptiveVelocityController, RandomInputsAlwaysGiveALimitedFiniteForce) {
  // Property: for any finite input the force respects the rotor limits and the estimates their
  // bounds, checked against the limits directly rather than against the code's own formula.
  const AdaptiveVelocityParams p = AdaptiveVelocityParams::Tuned();
  AdaptiveVelocityController controller(p);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> velocity(-20.0, 20.0);
  std::uniform_real_distribution<double> dt(0.0, 0.05);
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector3d v(velocity(rng), velocity(rng), velocity(rng));
    const Eigen::Vector3d v_des(velocity(rng), velocity(rng), velocity(rng));
    const VelocityCommand out = controller.Step(v, v_des, dt(rng));
    ASSERT_TRUE(out.tau_p_i.allFinite());
    ASSERT_LE(out.tau_p_i.norm(), p.max_thrust_N + 1e-9);
    ASSERT_GE(-out.tau_p_i.z(), p.min_thrust_N - 1e-12);
    ASSERT_LE(out.tau_p_i.head<2>().norm(), -out.tau_p_i.z() * std::tan(p.max_tilt_rad) + 1e-9);
    ASSERT_GE(out.m_hat_kg, p.m_min_kg);
    ASSERT_LE(out.m_hat_kg, p.m_max_kg);
    ASSERT_GE(out.kappa_hat_N, 0.0);
    ASSERT_LE(out.kappa_hat_N, p.kappa_max_N);
  }
}

TEST(ExpressIn, RotatesVelocityAndAttitudeIntoTheOtherFrame) {
  // T rotated by -90 deg about Z_W (paper setting 1): R_T^W = Rz(+90 deg).
  InertialState in_W;
  in_W.v_i = {1, 0, 0.5};
  in_W.omega_D = {0.1, 0.2, 0.3};
  const Eigen::Quaterniond q_T_W(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()));
  const InertialState in_T = ExpressIn(in_W, q_T_W);
  EXPECT_TRUE(in_T.v_i.isApprox(Eigen::Vector3d(0, 1, 0.5), 1e-12));
  EXPECT_TRUE(in_T.R_i_D().isApprox(q_T_W.toRotationMatrix(), 1e-12));
  EXPECT_EQ(in_T.omega_D, in_W.omega_D);
}

}  // namespace
}  // namespace cbfnav::core
