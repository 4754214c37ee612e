// The adaptive velocity tracker and the attitude loop flying the simulated X500.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "closed_loop_harness.h"

namespace cbfnav::sim::testing {
namespace {

// --- Hover with an unknown mass --------------------------------------------------------------

class HoverWithUnknownMass : public ::testing::TestWithParam<double> {};

TEST_P(HoverWithUnknownMass, VelocityErrorConvergesAndMassEstimateSettles) {
  // GIVEN the tuned loops starting from the paper's m(0) = 0.1 kg in calm air, noisy IMU,
  // and a drone 30% lighter, nominal or 30% heavier than the X500's 2 kg
  const double mass = GetParam();
  SimConfig config = CalmConfig();
  config.imu = NoisyWithoutBiases();  // the BMI088's noise, and 1 cm/s on the velocity
  config.plant.mass_kg = mass;
  const core::FlightControllerParams params = core::FlightControllerParams::Tuned();
  ClosedLoop loop(config, params, InFreeAir());
  const double z0 = loop.plant().state().p_W_D.z();

  // WHEN it holds v_des = 0 for 15 s
  double deepest = z0;
  bool all_finite = true;
  bool any_invalid = false;
  double m_hat_at_12s = 0.0;
  double sum_v2 = 0.0;
  int n = 0;
  loop.Run(15.0, Eigen::Vector3d::Zero(), [&](const ClosedLoop& l) {
    const core::FlightCommand& c = l.command();
    all_finite = all_finite && c.rotors.speed_radps.allFinite() && c.velocity.tau_p_i.allFinite();
    any_invalid = any_invalid || c.input_invalid();
    deepest = std::max(deepest, l.plant().state().p_W_D.z());
    const double t = l.plant().time_s();
    if (std::abs(t - 12.0) < 5e-4) m_hat_at_12s = c.velocity.m_hat_kg;
    if (t > 12.0) {
      sum_v2 += l.plant().state().v_W.squaredNorm();
      ++n;
    }
  });

  // THEN the true velocity error is below 1 cm/s RMS over the last 3 s (the IMU noise is 1 cm/s
  // per axis, filtered by the plant), m_hat settles to within 2% of the mass (the tuned leakage
  // eta_m = 0.01 biases it by K_v,z eta_m m / 9.81^2 = 0.4%) and stops moving, the estimates
  // stay inside their bounds and nothing is ever NaN. While m_hat grows from 0.1 kg the drone
  // sinks: ~0.25 m, bounded by 0.6 m.
  const core::AdaptiveVelocityController& velocity = loop.controller().velocity();
  EXPECT_LT(std::sqrt(sum_v2 / n), 0.01);
  EXPECT_NEAR(velocity.m_hat_kg(), mass, 0.02 * mass);
  EXPECT_NEAR(velocity.m_hat_kg(), m_hat_at_12s, 0.005 * mass);
  EXPECT_GE(velocity.kappa_hat_N(), 0.0);
  EXPECT_LT(velocity.kappa_hat_N(), 0.05);  // kappa -> ||e|| / eta_kappa: small once converged
  EXPECT_LT(velocity.d_hat_N().norm(), 0.05);  // no horizontal disturbance to learn
  EXPECT_TRUE(all_finite);
  EXPECT_FALSE(any_invalid);
  EXPECT_LT(deepest - z0, 0.6);
}

INSTANTIATE_TEST_SUITE_P(PlusMinus30Percent, HoverWithUnknownMass, ::testing::Values(1.4, 2.0, 2.6),
                         [](const auto& info) {
                           return info.param < 2.0 ? "Lighter" : info.param > 2.0 ? "Heavier"
                                                                                  : "Nominal";
                         });

// --- The paper's eta_m in SI units ------------------------------------------------------------

/// The steady sink rate e of the paper's laws in hover (v_des = 0, calm air), found by bisection
/// on the vertical force balance, independently of the controller code:
///   m_hat = 9.81 e / eta_m (eq. hatM at rest),  kappa_hat = e / eta_kappa (eq. kappa),
///   K_v e + kappa_hat e / sqrt(e^2 + delta^2) + 9.81 m_hat + drag(e) = m 9.81.
double PaperSinkRate(double mass, const core::AdaptiveVelocityParams& p, const DragParams& d) {
  const auto excess = [&](double e) {
    const double m_hat = 9.81 * e / p.eta_m_per_s;
    const double kappa = e / p.eta_kappa_per_s;
    const double up = p.K_v_Ns_per_m.z() * e +
                      kappa * e / std::sqrt(e * e + p.boundary_layer_mps * p.boundary_layer_mps) +
                      9.81 * m_hat + (d.linear_Ns_per_m.z() + d.quadratic_Ns2_per_m2.z() * e) * e;
    return up - mass * 9.81;
  };
  double lo = 0.0;
  double hi = 1.0;
  for (int i = 0; i < 100; ++i) (excess(0.5 * (lo + hi)) > 0.0 ? hi : lo) = 0.5 * (lo + hi);
  return 0.5 * (lo + hi);
}

TEST(PaperVelocityPreset, HoversSinkingAtTheLeakageRate) {
  // GIVEN the paper's eta_m = 0.5 in SI units (m_hat in kg, G in m/s^2), calm air, ideal IMU
  SimConfig config = CalmConfig();
  core::FlightControllerParams params = core::FlightControllerParams::Tuned();
  params.velocity = core::AdaptiveVelocityParams::Paper();
  ClosedLoop loop(config, params, InFreeAir());
  // WHEN it holds v_des = 0 for 20 s
  loop.Run(20.0, Eigen::Vector3d::Zero());
  // THEN it sinks steadily at the rate where the leakage balances the gradient term: about
  // 9.2 cm/s for 2 kg, almost the paper's whole 0.1 m/s velocity bound, with m_hat = 1.81 kg.
  const double e = PaperSinkRate(2.0, params.velocity, config.plant.drag);
  EXPECT_NEAR(e, 0.092, 0.001);
  EXPECT_NEAR(loop.plant().state().v_W.z(), e, 0.02 * e);
  EXPECT_NEAR(loop.controller().velocity().m_hat_kg(), 9.81 * e / 0.5, 0.02);
}

// --- Velocity steps in the wind ---------------------------------------------------------------

struct StepCase {
  const char* name;
  Eigen::Vector3d v_des_W;
};

class VelocityStepInWind : public ::testing::TestWithParam<StepCase> {};

TEST_P(VelocityStepInWind, IsTrackedWithinTheBound) {
  // GIVEN the tuned loops hovering for 10 s in the paper's 5 m/s of wind with Dryden turbulence
  // (sigma_u = 0.98 m/s) and a noisy IMU (the BMI088 with its errors, 1 cm/s on the velocity)
  SimConfig config;
  config.imu = WithVelocity(config.imu);
  ClosedLoop loop(config, core::FlightControllerParams::Tuned(), InFreeAir());
  loop.Run(10.0, Eigen::Vector3d::Zero());
  // WHEN a 0.1 m/s step (the paper's velocity bound) is commanded for 10 s
  const Eigen::Vector3d v_des = GetParam().v_des_W;
  const Eigen::Vector3d p0 = loop.plant().state().p_W_D;
  const double t0 = loop.plant().time_s();
  double sum_e2 = 0.0;
  double max_e = 0.0;
  Eigen::Vector3d sum_e = Eigen::Vector3d::Zero();
  int n = 0;
  loop.Run(10.0, v_des, [&](const ClosedLoop& l) {
    if (l.plant().time_s() - t0 < 2.0) return;  // settling
    const Eigen::Vector3d e = l.plant().state().v_W - v_des;
    sum_e2 += e.squaredNorm();
    max_e = std::max(max_e, e.norm());
    sum_e += e;
    ++n;
  });
  // THEN, after 2 s of settling, the true velocity error stays below the step itself (0.1 m/s:
  // the drone always moves the commanded way), is below 0.05 m/s RMS and 0.02 m/s on average.
  // Why 0.05: the turbulence changes the drag by sigma_F = (c_lin + 2 c_quad V) sigma_u =
  // 0.75 * 0.98 = 0.74 N; the PI velocity loop passes a force to a velocity error with a gain of
  // at most 1 / K_v = 0.083 (m/s)/N, so 0.06 m/s RMS if all the turbulence sat at the loop's
  // corner. Most of the u power lies below it (its own corner is V / L_u = 0.22 rad/s, the
  // loop's 3 rad/s): we measure 0.03-0.037 m/s over seeds and masses and assert 0.05.
  EXPECT_LT(max_e, 0.1);
  EXPECT_LT(std::sqrt(sum_e2 / n), 0.05);
  EXPECT_LT((sum_e / n).norm(), 0.02);
  EXPECT_NEAR((loop.plant().state().p_W_D - p0).dot(v_des.normalized()), 1.0, 0.15);
}

INSTANTIATE_TEST_SUITE_P(EachAxis, VelocityStepInWind,
                         ::testing::Values(StepCase{"AlongX", {0.1, 0.0, 0.0}},
                                           StepCase{"AlongY", {0.0, 0.1, 0.0}},
                                           StepCase{"Climb", {0.0, 0.0, -0.1}},
                                           StepCase{"Descend", {0.0, 0.0, 0.1}}),
                         [](const auto& info) { return info.param.name; });

// --- Faults -------------------------------------------------------------------------------------

TEST(ClosedLoopFaults, NanFromTheImuNeverReachesTheMotors) {
  // GIVEN a converged hover; WHEN the IMU reports NaN velocity and attitude for 50 ms
  ClosedLoop loop(CalmConfig(), core::FlightControllerParams::Tuned(), InFreeAir());
  loop.Run(10.0, Eigen::Vector3d::Zero());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double t_fault = loop.plant().time_s();
  loop.corrupt_sample = [&](core::ImuSample* s) {
    if (s->stamp_s >= t_fault && s->stamp_s < t_fault + 0.05) {
      s->v_N->x() = nan;
      s->q_N_D.coeffs().setConstant(nan);
    }
  };
  bool flagged = false;
  bool finite = true;
  loop.Run(3.0, Eigen::Vector3d::Zero(), [&](const ClosedLoop& l) {
    flagged = flagged || l.command().input_invalid();
    finite = finite && l.command().rotors.speed_radps.allFinite();
  });
  // THEN the navigator rejected every broken sample (the last good one stood for the loops, so
  // the controller never saw one), the rotors stayed finite, and the hover recovered.
  EXPECT_NEAR(loop.navigator().rejected_imu_count(), 50, 1);
  EXPECT_FALSE(flagged);
  EXPECT_TRUE(finite);
  EXPECT_EQ(loop.plant().invalid_command_count(), 0);
  EXPECT_LT(loop.plant().state().v_W.norm(), 0.01);
}

}  // namespace
}  // namespace cbfnav::sim::testing
