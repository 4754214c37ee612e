// Loading the simulated world from YAML: the shipped file and every kind of bad input.
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cbfnav/sim/sim_config.h"

namespace cbfnav::sim {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(const std::string& yaml) {
  try {
    ParseSimConfig(yaml, "test.yaml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

TEST(SimConfig, TheShippedX500FileSpellsOutTheDefaults) {
  // Tests run in the source tree (cbfnav_add_test's WORKING_DIRECTORY).
  const SimConfig c = LoadSimConfig("configs/plant/x500.yaml");
  const SimConfig d;
  EXPECT_EQ(c.plant.mass_kg, 2.0);
  EXPECT_EQ(c.plant.inertia_kgm2, d.plant.inertia_kgm2);
  EXPECT_NEAR(c.plant.rotor.torque_coefficient_Nm_per_radps2,
              d.plant.rotor.torque_coefficient_Nm_per_radps2, 1e-15);
  EXPECT_EQ(c.plant.gear.feet_D[1], d.plant.gear.feet_D[1]);
  EXPECT_EQ(c.world.p_W_T_m, Eigen::Vector3d(1.1, -0.1, -0.07));
  EXPECT_NEAR(c.world.target_yaw_rad, -std::numbers::pi / 2, 1e-15);
  EXPECT_EQ(c.wind.mean_speed_mps, 5.0);
  EXPECT_TRUE(c.wind.turbulence);
  EXPECT_NEAR(c.imu.accel.noise_density, d.imu.accel.noise_density, 1e-9);
  EXPECT_NEAR(c.imu.gyro.noise_density, d.imu.gyro.noise_density, 1e-6);
  EXPECT_NEAR(c.imu.attitude.heading_offset_rad, d.imu.attitude.heading_offset_rad, 1e-3);
  EXPECT_EQ(c.imu.model, ImuModel::kMems);
  EXPECT_NEAR(c.pose_sensor.rotation_noise_rad, d.pose_sensor.rotation_noise_rad, 1e-6);
  EXPECT_EQ(c.pose_sensor.rate_hz, 30.0);
}

TEST(SimConfig, AbsentKeysKeepTheDefaults) {
  const SimConfig c = ParseSimConfig("wind:\n  mean_speed_mps: 3\n", "test.yaml");
  EXPECT_EQ(c.wind.mean_speed_mps, 3.0);
  EXPECT_EQ(c.plant.mass_kg, SimConfig{}.plant.mass_kg);
}

TEST(SimConfig, TheLandingGustIsReadFromTheWindSection) {
  const SimConfig c = ParseSimConfig(
      "wind:\n  landing_gust:\n    peak_speed_mps: 4\n    duration_s: 1.5\n    delay_s: 2\n"
      "    direction_deg: 90\n",
      "test.yaml");
  EXPECT_EQ(c.wind.landing_gust.peak_speed_mps, 4.0);
  EXPECT_EQ(c.wind.landing_gust.duration_s, 1.5);
  EXPECT_EQ(c.wind.landing_gust.delay_s, 2.0);
  EXPECT_NEAR(c.wind.landing_gust.direction_rad, std::numbers::pi / 2, 1e-15);
  EXPECT_FALSE(SimConfig{}.wind.landing_gust.enabled());
  EXPECT_THAT(ErrorOf("wind:\n  landing_gust:\n    duration_s: 0\n"),
              HasSubstr("wind.landing_gust.duration_s = 0"));
  EXPECT_THAT(ErrorOf("wind:\n  landing_gust:\n    peak: 3\n"),
              HasSubstr("wind.landing_gust.peak: unknown key"));
}

TEST(SimConfig, BadInputNamesTheKeyTheValueAndTheExpectation) {
  EXPECT_THAT(ErrorOf("plant:\n  mass_kg: -2\n"),
              HasSubstr("test.yaml: plant.mass_kg = -2: expected a number in [0.05, 100]"));
  EXPECT_THAT(ErrorOf("plant:\n  mas_kg: 2\n"), HasSubstr("plant.mas_kg: unknown key"));
  EXPECT_THAT(ErrorOf("wind:\n  mean_speed_mps: fast\n"),
              HasSubstr("wind.mean_speed_mps = fast: expected a number"));
  EXPECT_THAT(ErrorOf("wind:\n  direction_deg: 400\n"),
              HasSubstr("wind.direction_deg = 400: expected degrees in [-360, 360]"));
  EXPECT_THAT(ErrorOf("plant:\n  inertia_kgm2: [1, 2]\n"),
              HasSubstr("plant.inertia_kgm2 = [1, 2]: expected a list of 3 numbers"));
  EXPECT_THAT(ErrorOf("plant:\n  gear:\n    feet_D_m: [[0, 0, 0.2]]\n"),
              HasSubstr("plant.gear.feet_D_m"));
  EXPECT_THAT(ErrorOf("plant:\n  rotor:\n    max_speed_radps: 0\n"),
              HasSubstr("plant.rotor.max_speed_radps = 0"));
  EXPECT_THAT(ErrorOf("world:\n  target:\n    p_W_T_m: [0, 0, 1]\n"),
              HasSubstr("world.expected the target's top"));
  EXPECT_THAT(ErrorOf("wnd:\n  mean_speed_mps: 3\n"), HasSubstr("wnd: unknown key"));
  EXPECT_THAT(ErrorOf("plant: [1, 2]\n"), HasSubstr("plant = [1, 2]: expected a map"));
  EXPECT_THAT(ErrorOf("plant:\n  mass_kg: [\n"), HasSubstr("test.yaml: not valid YAML"));
}

TEST(SimConfig, OtherSectionsMayBeIgnoredOnRequest) {
  const std::string yaml = "mission:\n  anything: 1\nwind:\n  turbulence: false\n";
  EXPECT_THROW(ParseSimConfig(yaml, "m.yaml"), std::invalid_argument);
  EXPECT_FALSE(ParseSimConfig(yaml, "m.yaml", /*ignore_other_sections=*/true).wind.turbulence);
}

TEST(SimConfig, AMissingFileIsNamed) {
  EXPECT_THROW(
      {
        try {
          LoadSimConfig("configs/plant/no_such_file.yaml");
        } catch (const std::invalid_argument& e) {
          EXPECT_THAT(e.what(), HasSubstr("configs/plant/no_such_file.yaml"));
          throw;
        }
      },
      std::invalid_argument);
}

}  // namespace
}  // namespace cbfnav::sim
