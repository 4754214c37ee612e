// Mission files: the shipped settings load with the paper's values, and bad input is an error
// that names the file, the key, the value and what was expected.
#include "cbfnav/sim/mission/mission_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <numbers>
#include <string>

#include "mission_config_error.h"

namespace cbfnav::sim {
namespace {

using ::testing::HasSubstr;

TEST(MissionConfig, TheSettingsCarryThePapersValues) {
  const MissionScenario s1 = LoadMissionScenario(kConfigsDir + "/setting1.yaml");
  EXPECT_EQ(s1.name, "setting1");
  EXPECT_EQ(s1.sim.world.p_W_T_m, Eigen::Vector3d(1.1, -0.1, -0.07));
  EXPECT_NEAR(s1.sim.world.target_yaw_rad, -std::numbers::pi / 2.0, 1e-12);
  EXPECT_EQ(s1.autopilot.mission.u_D_apriori, Eigen::Vector3d(1.0, 0.0, 0.0));
  EXPECT_NEAR(s1.autopilot.mission.vcbf.theta_f_rad, 50.0 * std::numbers::pi / 180.0, 1e-12);
  EXPECT_EQ(s1.autopilot.mission.alpha_v, 5.0);
  EXPECT_EQ(s1.autopilot.mission.alpha_d, 3.5);
  EXPECT_EQ(s1.sim.wind.mean_speed_mps, 5.0);
  EXPECT_EQ(s1.camera.base_layout.frame, "W");
  EXPECT_EQ(s1.camera.target_layout.frame, "T");
  const MissionScenario s2 = LoadMissionScenario(kConfigsDir + "/setting2.yaml");
  EXPECT_EQ(s2.sim.world.p_W_T_m, Eigen::Vector3d(-1.0, -0.5, -0.07));
  EXPECT_EQ(s2.autopilot.mission.u_D_apriori, Eigen::Vector3d(-1.0, 0.0, 0.0));
  // R_W^T2's first column is [-0.76, 0.65]: a yaw of 139.46 degrees
  EXPECT_NEAR(std::cos(s2.sim.world.target_yaw_rad), -0.76, 0.005);
  EXPECT_NEAR(std::sin(s2.sim.world.target_yaw_rad), 0.65, 0.005);
}

TEST(MissionConfig, ThePoseSensorSeesTheConeOrTheImagesRectangle) {
  const auto sensor = [](const std::string& yaml) {
    const MissionScenario s = ParseMissionScenario("sensing: ideal\n" + yaml, "test.yaml",
                                                   kConfigsDir);
    return s.sim.pose_sensor;
  };
  EXPECT_LT(sensor("").visibility_half_width_rad, 0.0);  // the cone
  const IdealPoseSensorParams rectangle =
      sensor("pose_sensor: {visibility_half_angle_deg: 32, visibility_half_width_deg: 45}\n");
  EXPECT_NEAR(rectangle.visibility_half_width_rad, std::numbers::pi / 4.0, 1e-15);
  EXPECT_THAT(MissionConfigError("pose_sensor: {visibility_half_width_deg: 95}"),
              HasSubstr("pose_sensor.visibility_half_width_deg = 95: expected degrees in "
                        "[-1, 89.9]"));
}

TEST(MissionConfig, TheTunedAttitudeGainsFollowTheConfiguredInertia) {
  const auto gains = [](const std::string& yaml) {
    return ParseMissionScenario("sensing: ideal\n" + yaml, "test.yaml", kConfigsDir)
        .autopilot.flight.attitude;
  };
  const core::AttitudeParams x500 = gains("");
  EXPECT_EQ(x500.K_p_Nm_per_rad, core::AttitudeParams::Tuned().K_p_Nm_per_rad);
  const core::AttitudeParams heavy =
      gains("controller: {attitude: {inertia_kgm2: [0.0434, 0.0434, 0.08]}}");
  EXPECT_EQ(heavy.K_p_Nm_per_rad, 2.0 * x500.K_p_Nm_per_rad);
  EXPECT_EQ(heavy.K_d_Nms_per_rad, 2.0 * x500.K_d_Nms_per_rad);
  // Gains given explicitly still win over the derived ones.
  EXPECT_EQ(gains("controller: {attitude: {inertia_kgm2: [1, 1, 1], K_p_Nm_per_rad: [1, 2, 3]}}")
                .K_p_Nm_per_rad,
            Eigen::Vector3d(1, 2, 3));
  EXPECT_THAT(MissionConfigError("controller: {attitude: {bandwidth_radps: [15, 15, -5]}}"),
              HasSubstr("test.yaml: controller.attitude.bandwidth_radps = [15, 15, -5]"));
  EXPECT_THAT(MissionConfigError("controller: {preset: paper, attitude: {damping_ratio: 1}}"),
              HasSubstr("controller.attitude: inertia_kgm2, bandwidth_radps and damping_ratio "
                        "tune preset tuned"));
}

TEST(MissionConfig, BadInputNamesTheKey) {
  EXPECT_THAT(MissionConfigError("mission: {focus_altitude_m: 0.2}"),
              HasSubstr("test.yaml: mission.focus_altitude_m = 0.2: expected a number in [0.35"));
  EXPECT_THAT(MissionConfigError("mission: {theta_f_deg: 200}"),
              HasSubstr("mission.theta_f_deg = 200: expected degrees in [1, 179]"));
  EXPECT_THAT(MissionConfigError("mission: {alpha_v_per_s: fast}"),
              HasSubstr("mission.alpha_v_per_s = fast: expected a number"));
  EXPECT_THAT(MissionConfigError("mission: {u_D_apriori_mps: [1, 0]}"),
              HasSubstr("mission.u_D_apriori_mps = [1, 0]: expected a list of 3 numbers"));
  EXPECT_THAT(MissionConfigError("mission: {ascending_heading: sideways}"),
              HasSubstr("mission.ascending_heading = sideways: expected one of base, "
                        "wide_image_axis"));
  EXPECT_THAT(MissionConfigError("mision: {}"), HasSubstr("mision: unknown key"));
  EXPECT_THAT(MissionConfigError("mission: {K4: 1}"), HasSubstr("mission.K4: unknown key"));
  EXPECT_THAT(MissionConfigError("mission: {switch_held_within_s: 20}"),
              HasSubstr("switch_held_within_s = 20: expected a number in [-1, 10]"));
  // The failsafe's descent is never slower than the landing's touchdown speed.
  EXPECT_THAT(MissionConfigError("mission: {failsafe_descent_speed_mps: 0.05}"),
              HasSubstr("failsafe_descent_speed_mps = 0.05: expected a number in [0.1, 2]"));
  EXPECT_THAT(MissionConfigError("controller: {velocity: {gain_scale_min: 0}}"),
              HasSubstr("gain_scale_min = 0"));
  EXPECT_THAT(MissionConfigError("controller: {velocity: {gain_reference_mass_kg: -2}}"),
              HasSubstr("gain_reference_mass_kg = -2"));
  EXPECT_THAT(MissionConfigError("sensing: sonar"),
              HasSubstr("sensing = sonar: expected one of camera, ideal"));
  EXPECT_THAT(MissionConfigError("controller: {preset: fast}"),
              HasSubstr("controller.preset = fast: expected one of paper, tuned"));
  EXPECT_THAT(MissionConfigError("camera: {intrinsics: no_such_camera.yaml}"),
              HasSubstr("camera.intrinsics: " + kConfigsDir + "/no_such_camera.yaml"));
  EXPECT_THAT(MissionConfigError("sensing: camera"),
              HasSubstr("camera.base_layout and target_layout: both marker layout files"));
  EXPECT_THAT(MissionConfigError("world: {ground_depth_m: -1}"), HasSubstr("ground_depth_m"));
  EXPECT_THAT(MissionConfigError("run: {max_time_s: 0}"), HasSubstr("run.max_time_s = 0"));
  EXPECT_THAT(MissionConfigError("mission: [1, 2"), HasSubstr("not valid YAML"));
}

TEST(MissionConfig, TheSwitchingGuardsTrackingTestIsReadAndChecked) {
  const MissionScenario off = ParseMissionScenario("sensing: ideal\n", "test.yaml", kConfigsDir);
  EXPECT_LT(off.autopilot.mission.switch_max_tracking_error_mps, 0.0);  // the paper's rule
  const MissionScenario on = ParseMissionScenario(
      "sensing: ideal\nmission: {switch_max_tracking_error_mps: 0.02, "
      "switch_max_tracking_wait_s: 0.75}\n",
      "test.yaml", kConfigsDir);
  EXPECT_EQ(on.autopilot.mission.switch_max_tracking_error_mps, 0.02);
  EXPECT_EQ(on.autopilot.mission.switch_max_tracking_wait_s, 0.75);
  EXPECT_THAT(MissionConfigError("mission: {switch_max_tracking_wait_s: 100}"),
              HasSubstr("switch_max_tracking_wait_s = 100"));
}

TEST(MissionConfig, TheSwitchAxisAndTheTiltPredictionAreReadAndChecked) {
  const MissionScenario off = ParseMissionScenario("sensing: ideal\n", "test.yaml", kConfigsDir);
  EXPECT_EQ(off.autopilot.mission.switch_off_axis_from, core::SwitchAxis::kBody);  // the paper's
  EXPECT_FALSE(off.autopilot.mission.tilt_prediction.enabled);
  const MissionScenario on = ParseMissionScenario(
      "sensing: ideal\nmission: {switch_off_axis_from: hover, "
      "tilt_prediction: {enabled: true, margin_deg: 3}}\n",
      "test.yaml", kConfigsDir);
  EXPECT_EQ(on.autopilot.mission.switch_off_axis_from, core::SwitchAxis::kHover);
  EXPECT_TRUE(on.autopilot.mission.tilt_prediction.enabled);
  EXPECT_NEAR(on.autopilot.mission.tilt_prediction.margin_rad, 3.0 * std::numbers::pi / 180.0,
              1e-12);
  EXPECT_EQ(ParseMissionScenario("sensing: ideal\nmission: {switch_off_axis_from: vertical}\n",
                                 "test.yaml", kConfigsDir)
                .autopilot.mission.switch_off_axis_from,
            core::SwitchAxis::kVertical);
  EXPECT_THAT(MissionConfigError("mission: {switch_off_axis_from: level}"),
              HasSubstr("switch_off_axis_from"));
  EXPECT_THAT(MissionConfigError("mission: {tilt_prediction: {margin_deg: 40}}"),
              HasSubstr("margin_deg"));
  EXPECT_THAT(MissionConfigError("mission: {tilt_prediction: {enable: true}}"),
              HasSubstr("enable"));
}

TEST(MissionConfig, TheFunnelsRingRatioIsReadAndChecked) {
  const auto mission = [](const std::string& yaml) {
    return ParseMissionScenario("sensing: ideal\n" + yaml, "test.yaml", kConfigsDir)
        .autopilot.mission;
  };
  EXPECT_EQ(mission("").funnel_ring_ratio, 1.25);
  EXPECT_EQ(mission("mission: {funnel_ring_ratio: 1}\n").funnel_ring_ratio, 1.0);  // the paper's
  EXPECT_THAT(MissionConfigError("mission: {funnel_ring_ratio: 0.8}"),
              HasSubstr("funnel_ring_ratio"));
}

TEST(MissionConfig, TheStartOnTheBaseIsTheStartsPlaceAndIsReadAndChecked) {
  const auto autopilot = [](const std::string& yaml) {
    return ParseMissionScenario("sensing: ideal\n" + yaml, "test.yaml", kConfigsDir).autopilot;
  };
  // On by default, at start.xy_W_m and start.yaw_deg, the body's origin the x500's 0.2 m of
  // landing gear above the pad (z-down: -0.2)
  const core::AutopilotParams p =
      autopilot("start: {xy_W_m: [0.05, -0.02], yaw_deg: 90}\n"
                "autopilot: {start_on_base: {position_sigma_m: 0.03, heading_sigma_deg: 10}}\n");
  EXPECT_TRUE(p.start_on_base.enabled);
  EXPECT_EQ(p.start_on_base.p_W_D_m, Eigen::Vector3d(0.05, -0.02, -0.2));
  EXPECT_NEAR(p.start_on_base.yaw_rad, std::numbers::pi / 2.0, 1e-12);
  EXPECT_EQ(p.start_on_base.position_sigma_m, 0.03);
  EXPECT_NEAR(p.start_on_base.heading_sigma_rad, 10.0 * std::numbers::pi / 180.0, 1e-12);
  EXPECT_FALSE(autopilot("autopilot: {start_on_base: {enabled: false}}\n").start_on_base.enabled);
  EXPECT_THAT(MissionConfigError("autopilot: {start_on_base: {position_sigma_m: 0}}"),
              HasSubstr("start_on_base.position_sigma_m = 0"));
  EXPECT_THAT(MissionConfigError("autopilot: {start_on_base: {place: 1}}"),
              HasSubstr("autopilot.start_on_base.place: unknown key"));
}

TEST(MissionConfig, TheBarometerIsReadAndChecked) {
  const auto imu = [](const std::string& yaml) {
    return ParseMissionScenario("sensing: ideal\n" + yaml, "test.yaml", kConfigsDir).sim.imu;
  };
  EXPECT_TRUE(imu("").barometer.enabled);  // on unless turned off (configs/plant/x500.yaml)
  EXPECT_FALSE(imu("imu: {barometer: {enabled: false}}\n").barometer.enabled);
  const ImuParams on = imu(
      "imu: {barometer: {enabled: true, rate_hz: 25, noise_m: 0.2, "
      "bias_random_walk_m_per_sqrt_s: 0.02}}\nnavigation: {filter: "
      "{baro_bias_random_walk_m_per_sqrt_s: 0.03}}\n");
  EXPECT_TRUE(on.barometer.enabled);
  EXPECT_EQ(on.barometer.rate_hz, 25.0);
  EXPECT_EQ(on.barometer.noise_m, 0.2);
  EXPECT_EQ(on.barometer.bias_random_walk, 0.02);
  EXPECT_EQ(ParseMissionScenario("sensing: ideal\nnavigation: {filter: "
                                 "{baro_bias_random_walk_m_per_sqrt_s: 0.03}}\n",
                                 "test.yaml", kConfigsDir)
                .autopilot.navigation.filter.baro_bias_random_walk,
            0.03);
  EXPECT_THAT(MissionConfigError("imu: {barometer: {noise_m: -1}}"),
              HasSubstr("barometer.noise_m = -1"));
  EXPECT_THAT(MissionConfigError("imu: {barometer: {altitude: 3}}"),
              HasSubstr("imu.barometer.altitude: unknown key"));
}

TEST(MissionConfig, TheNavigatorsTurnNoiseIsReadAndChecked) {
  const auto filter = [](const std::string& yaml) {
    return ParseMissionScenario("sensing: ideal\n" + yaml, "test.yaml", kConfigsDir)
        .autopilot.navigation.filter;
  };
  EXPECT_EQ(filter("").accel_bias_turn_walk, 0.15);
  EXPECT_EQ(filter("").turn_spread_time_s, 5.0);
  const core::InertialFilterParams read = filter(
      "navigation: {filter: {accel_bias_turn_walk_mps2_per_sqrt_rad: 0.2, "
      "turn_spread_time_s: 0}}\n");
  EXPECT_EQ(read.accel_bias_turn_walk, 0.2);
  EXPECT_EQ(read.turn_spread_time_s, 0.0);
  EXPECT_THAT(MissionConfigError("navigation: {filter: {accel_bias_turn_walk_mps2_per_sqrt_rad: -1}}"),
              HasSubstr("accel_bias_turn_walk = -1"));
  EXPECT_THAT(MissionConfigError("navigation: {filter: {turn_spread_time_s: 1000}}"),
              HasSubstr("turn_spread_time_s = 1000"));
  // and how often its covariance is propagated
  EXPECT_EQ(filter("").covariance_period_s, 0.01);
  EXPECT_EQ(filter("navigation: {filter: {covariance_period_s: 0}}\n").covariance_period_s, 0.0);
  EXPECT_THAT(MissionConfigError("navigation: {filter: {covariance_period_s: 0.5}}"),
              HasSubstr("covariance_period_s = 0.5"));
}

TEST(MissionConfig, AnUnknownFilterOrBackendIsAnErrorWhenTheMissionIsBuilt) {
  MissionScenario s =
      ParseMissionScenario("sensing: ideal\nfilter: {backend: gurobi}", "test.yaml", kConfigsDir);
  s.max_time_s = 0.01;
  EXPECT_THROW(MissionSimulation(s).Run(), std::invalid_argument);
}

}  // namespace
}  // namespace cbfnav::sim
