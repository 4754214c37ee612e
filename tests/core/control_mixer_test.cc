// The X-configuration mixer: allocation signs, round trip and desaturation priorities.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "cbfnav/core/control/quad_x_mixer.h"

namespace cbfnav::core {
namespace {

constexpr double kKf = 8.54858e-6;

TEST(QuadXAllocation, MatchesTheLayoutByHand) {
  // r = 0.25 / sqrt(2) = 0.1767767; rotors FR, RL, FL, RR; spins CCW, CCW, CW, CW.
  const double r = 0.25 / std::sqrt(2.0);
  const Eigen::Matrix4d A = QuadXAllocation(0.25, 0.016);
  Eigen::Matrix4d expected;
  expected << 1, 1, 1, 1,  //
      -r, r, r, -r,        // roll: the left rotors (y < 0) lift the left side: +roll
      r, -r, r, -r,        // pitch: the front rotors (x > 0) lift the nose: +pitch
      0.016, 0.016, -0.016, -0.016;
  EXPECT_TRUE(A.isApprox(expected, 1e-15));
}

TEST(QuadXMixer, HoverGivesEqualRotorSpeeds) {
  const QuadXMixer mixer;
  // 2 kg: each rotor holds 19.62 / 4 N, w = sqrt(4.905 / 8.54858e-6) = 757.48 rad/s.
  const RotorCommand out = mixer.Mix(19.62, Eigen::Vector3d::Zero());
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(out.speed_radps[i], std::sqrt(4.905 / kKf), 1e-9);
  EXPECT_FALSE(out.saturated);
}

TEST(QuadXMixer, TorqueSignsSpinTheExpectedRotorsFaster) {
  const QuadXMixer mixer;
  const RotorCommand yaw = mixer.Mix(19.62, {0, 0, 0.1});  // yaw right: CCW rotors 0, 1 faster
  EXPECT_GT(yaw.speed_radps[0], yaw.speed_radps[2]);
  EXPECT_GT(yaw.speed_radps[1], yaw.speed_radps[3]);
  const RotorCommand roll = mixer.Mix(19.62, {0.5, 0, 0});  // roll right: left rotors 1, 2
  EXPECT_GT(roll.speed_radps[1], roll.speed_radps[0]);
  EXPECT_GT(roll.speed_radps[2], roll.speed_radps[3]);
  const RotorCommand pitch = mixer.Mix(19.62, {0, 0.5, 0});  // nose up: front rotors 0, 2
  EXPECT_GT(pitch.speed_radps[0], pitch.speed_radps[1]);
  EXPECT_GT(pitch.speed_radps[2], pitch.speed_radps[3]);
}

TEST(QuadXMixer, FeasibleWrenchesRoundTrip) {
  const QuadXMixer mixer;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> thrust(12.0, 22.0);
  std::uniform_real_distribution<double> roll_pitch(-0.8, 0.8);
  std::uniform_real_distribution<double> yaw(-0.05, 0.05);
  for (int i = 0; i < 2000; ++i) {
    const double T = thrust(rng);
    const Eigen::Vector3d tau(roll_pitch(rng), roll_pitch(rng), yaw(rng));
    const RotorCommand out = mixer.Mix(T, tau);
    ASSERT_FALSE(out.saturated);
    // Rebuild the wrench from the speeds independently of out.wrench.
    const Eigen::Vector4d f = kKf * out.speed_radps.cwiseAbs2();
    const Eigen::Vector4d w = QuadXAllocation(0.25, 0.016) * f;
    ASSERT_NEAR(w[0], T, 1e-9);
    ASSERT_TRUE(w.tail<3>().isApprox(tau, 1e-9));
  }
}

TEST(QuadXMixer, KeepsRollAndPitchThenThrustThenYaw) {
  const QuadXMixer mixer;
  // Full roll authority at hover is 2 r (f_max - f_hover) per side; ask a large yaw too.
  const RotorCommand out = mixer.Mix(19.62, {1.0, 0.0, 2.0});
  EXPECT_TRUE(out.saturated);
  EXPECT_NEAR(out.wrench[1], 1.0, 1e-9);  // roll kept exactly
  EXPECT_NEAR(out.wrench[2], 0.0, 1e-9);
  EXPECT_NEAR(out.wrench[0], 19.62, 1e-9);  // thrust untouched
  EXPECT_GT(out.wrench[3], 0.0);            // yaw kept in sign, cut in size
  EXPECT_LT(out.wrench[3], 2.0);
  const Eigen::Vector4d f = kKf * out.speed_radps.cwiseAbs2();
  EXPECT_NEAR(f.maxCoeff(), mixer.max_rotor_thrust_N(), 1e-9);  // as much yaw as fits

  const RotorCommand full = mixer.Mix(100.0, {0.3, 0.0, 0.0});  // more than 4 f_max
  EXPECT_TRUE(full.saturated);
  EXPECT_NEAR(full.wrench[1], 0.3, 1e-9);  // torque kept, thrust shifted down
  EXPECT_LT(full.wrench[0], 4.0 * mixer.max_rotor_thrust_N());
}

TEST(QuadXMixer, AnyRequestGivesSpeedsWithinTheRotorRange) {
  const QuadXMixer mixer;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> any(-200.0, 200.0);
  for (int i = 0; i < 5000; ++i) {
    const RotorCommand out = mixer.Mix(any(rng), {any(rng), any(rng), any(rng)});
    ASSERT_TRUE(out.speed_radps.allFinite());
    ASSERT_GE(out.speed_radps.minCoeff(), 0.0);
    ASSERT_LE(out.speed_radps.maxCoeff(), 1000.0 + 1e-9);
  }
  const RotorCommand nan = mixer.Mix(std::nan(""), {0, 1, 0});
  EXPECT_TRUE(nan.input_invalid);
  EXPECT_EQ(nan.speed_radps, Eigen::Vector4d::Zero());
}

}  // namespace
}  // namespace cbfnav::core
