// The landing gear against the ground and the robots' platforms.
#include <cmath>

#include <gtest/gtest.h>

#include "cbfnav/sim/plant/quadrotor_plant.h"

namespace cbfnav::sim {
namespace {

constexpr double kG = 9.81;
// Static sag: m g / (4 k) = 2 * 9.81 / (4 * 5000) = 0.981 mm.
constexpr double kSag_m = 2.0 * kG / (4.0 * 5000.0);

QuadrotorParams WithoutDrag() {  // so forces and speeds can be checked by hand
  QuadrotorParams params;
  params.drag.linear_Ns_per_m.setZero();
  params.drag.quadratic_Ns2_per_m2.setZero();
  return params;
}

void RunFor(QuadrotorPlant* plant, double seconds,
            const Eigen::Vector3d& wind = Eigen::Vector3d::Zero()) {
  const long steps = std::lround(seconds / plant->dt_s());
  for (long i = 0; i < steps; ++i) plant->Step(Eigen::Vector4d::Zero(), wind);
}

TEST(Contact, ARestingDroneStaysOnTheBaseInTheWind) {
  const World world;
  QuadrotorPlant plant(QuadrotorParams{}, world);
  plant.Reset(plant.RestingState(0.1, -0.05, 0.0));
  // 5 m/s of wind pushes with 2.5 N, well below mu N = 0.6 * 19.62 = 11.8 N; the stick springs
  // (4 x 5000 N/m) give way by 2.5 / 20000 = 0.125 mm.
  RunFor(&plant, 5.0, Eigen::Vector3d(5.0, 0.0, 0.0));
  const PlantState& s = plant.state();
  EXPECT_NEAR(s.p_W_D.z(), -0.2 + kSag_m, 5e-5);
  EXPECT_NEAR(s.p_W_D.x(), 0.1, 5e-4);
  EXPECT_NEAR(s.p_W_D.y(), -0.05, 1e-4);
  EXPECT_LT(s.v_W.norm(), 1e-6);
  EXPECT_EQ(plant.contact().feet_in_contact(), 4);
  for (int j = 0; j < 4; ++j) EXPECT_EQ(plant.contact().foot_surface(j), Surface::kBasePlatform);
  EXPECT_FALSE(plant.contact().first_touchdown());  // it never left
}

TEST(Contact, FrictionHoldsBelowMuNAndSlidesAbove) {
  const World world;
  QuadrotorPlant plant(WithoutDrag(), world);
  // 10 N < mu m g = 11.77 N: held. The force acts 0.2 m above the feet and unloads the rear
  // ones, which creep a little before the front ones hold it: a few mm, then at rest.
  plant.Reset(plant.RestingState(3.0, 3.0, 0.4));
  plant.SetExternalWrench({10.0, 0.0, 0.0}, Eigen::Vector3d::Zero());
  RunFor(&plant, 1.0);
  EXPECT_NEAR(plant.state().p_W_D.x(), 3.0, 5e-3);
  EXPECT_LT(plant.state().v_W.norm(), 1e-4);
  const double x_held = plant.state().p_W_D.x();
  RunFor(&plant, 2.0);
  EXPECT_NEAR(plant.state().p_W_D.x(), x_held, 1e-5);
  // 15 N > 11.77 N: slides at (15 - 11.77) / 2 = 1.61 m/s^2, so about 1.6 m/s after 1 s.
  plant.Reset(plant.RestingState(3.0, 3.0, 0.4));
  plant.SetExternalWrench({15.0, 0.0, 0.0}, Eigen::Vector3d::Zero());
  RunFor(&plant, 1.0);
  EXPECT_NEAR(plant.state().v_W.x(), (15.0 - 0.6 * 2.0 * kG) / 2.0 * 1.0, 0.1);
}

TEST(Contact, DropOntoTheTargetIsRecordedAndComesToRest) {
  const World world;  // the paper's setting 1: T at [1.1, -0.1, -0.07], yawed -90 degrees
  QuadrotorPlant plant(WithoutDrag(), world);
  // Feet 0.5 m above the target's landing platform, 5 cm off its centre along X_T.
  const Eigen::Vector3d p_T_start(0.05, 0.0, -0.2 - 0.5);
  PlantState s;
  s.p_W_D = world.p_W_T() + world.R_W_T() * p_T_start;
  s.q_W_D = world.q_W_T();
  plant.Reset(s);
  RunFor(&plant, 2.0);

  ASSERT_TRUE(plant.contact().first_touchdown());
  const Touchdown& td = *plant.contact().first_touchdown();
  EXPECT_EQ(td.surface, Surface::kTargetPlatform);
  // Falling 0.5 m: sqrt(2 g h) = 3.13 m/s, reached at t = sqrt(2 h / g) = 0.319 s.
  EXPECT_NEAR(td.vertical_speed_mps, std::sqrt(2.0 * kG * 0.5), 0.02);
  EXPECT_NEAR(td.t_s, std::sqrt(2.0 * 0.5 / kG), 0.002);
  EXPECT_NEAR(td.p_T_D.x(), 0.05, 1e-6);
  EXPECT_NEAR(td.p_T_D.z(), -0.2, 0.005);
  EXPECT_TRUE(td.p_W_D.isApprox(world.p_W_T() + world.R_W_T() * td.p_T_D, 1e-12));
  // At rest on the platform, T's top at z_W = -0.07.
  EXPECT_NEAR(world.ToTarget(plant.state().p_W_D).z(), -0.2 + kSag_m, 1e-4);
  EXPECT_LT(plant.state().v_W.norm(), 1e-4);
  for (int j = 0; j < 4; ++j) EXPECT_EQ(plant.contact().foot_surface(j), Surface::kTargetPlatform);
}

TEST(Contact, NothingTunnelsAtTenMetresPerSecond) {
  const World world;
  QuadrotorPlant plant(QuadrotorParams{}, world);
  PlantState s;
  s.p_W_D = {3.0, 3.0, 0.4 - 0.2 - 0.01};  // feet 1 cm above open ground
  s.v_W = {0.0, 0.0, 10.0};
  plant.Reset(s);
  double deepest = -1.0;
  for (int i = 0; i < 2000; ++i) {
    plant.Step(Eigen::Vector4d::Zero(), Eigen::Vector3d::Zero());
    deepest = std::max(deepest, plant.state().p_W_D.z());
  }
  // The vertical mode sqrt(4 k / m) = 100 rad/s stops 10 m/s within about v / w = 0.1 m.
  EXPECT_LT(deepest - (0.4 - 0.2), 0.1);
  EXPECT_NEAR(plant.state().p_W_D.z(), 0.4 - 0.2 + kSag_m, 1e-4);
  ASSERT_TRUE(plant.contact().first_touchdown());
  EXPECT_EQ(plant.contact().first_touchdown()->surface, Surface::kGround);
  EXPECT_NEAR(plant.contact().first_touchdown()->vertical_speed_mps, 10.0, 0.02);
}

TEST(Contact, FlyingIntoARobotsSidePushesOutward) {
  const World world;
  QuadrotorPlant plant(WithoutDrag(), world);
  // Feet 10 cm below the base's top, just outside its +X side (at x = 0.495), moving at it.
  PlantState s;
  s.p_W_D = {0.495 + 0.16, 0.0, 0.1 - 0.2};
  s.v_W = {-1.0, 0.0, 0.0};
  plant.Reset(s);
  plant.SetExternalWrench({0.0, 0.0, -2.0 * kG}, Eigen::Vector3d::Zero());  // hold the height
  RunFor(&plant, 0.3);
  EXPECT_GE(plant.state().v_W.x(), 0.0);                    // bounced back, not through
  EXPECT_GT(plant.state().p_W_D.x() - 0.15, 0.495 - 0.02);  // leading feet at the side face
}

}  // namespace
}  // namespace cbfnav::sim
