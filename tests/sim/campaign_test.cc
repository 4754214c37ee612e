// The Monte Carlo campaign (issue 6): reproducible sampling within the ranges, shards that
// reproduce the unsharded campaign, the failure rules, the statistics and the runs.csv round trip.
#include "cbfnav/sim/campaign/campaign.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "cbfnav/sim/mission/camera_pose_source.h"
#include "cbfnav/sim/mission/mission_config.h"

namespace cbfnav::sim {
namespace {

const std::string kConfigs = std::string(CBFNAV_SOURCE_DIR) + "/configs/";

CampaignConfig Nominal() { return LoadCampaignConfig(kConfigs + "campaign_nominal.yaml"); }

// A campaign file on setting 1 with this `campaign:` section, named after the test: ctest -j2
// runs the tests as parallel processes, which must not write each other's file.
std::string CampaignFile(const std::string& section) {
  const std::string path = testing::TempDir() + "/campaign_test_" +
                           testing::UnitTest::GetInstance()->current_test_info()->name() + ".yaml";
  std::ofstream(path) << "mission: " << kConfigs << "setting1.yaml\ncampaign:\n" << section;
  return path;
}

// The message LoadCampaignConfig throws for the section ("accepted" when it loads).
std::string LoadError(const std::string& section) {
  try {
    LoadCampaignConfig(CampaignFile(section));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

TEST(CampaignConfigTest, ReadsTheNominalEnvelope) {
  const CampaignConfig c = Nominal();
  EXPECT_EQ(c.base.sensing, Sensing::kIdeal);
  EXPECT_EQ(c.spec.runs, 500);
  EXPECT_DOUBLE_EQ(c.spec.mass_scale.min, 0.8);
  EXPECT_DOUBLE_EQ(c.spec.mass_scale.max, 1.2);
  EXPECT_DOUBLE_EQ(c.spec.wind_speed_mps.max, 6.0);
  EXPECT_NEAR(c.spec.wind_direction_rad.min, -std::numbers::pi, 1e-12);
  EXPECT_TRUE(c.spec.turbulence);
}

TEST(CampaignConfigTest, ABadKeyIsNamed) {
  const std::string inverted = LoadError("  mass_scale: [1.3, 0.7]\n");
  EXPECT_NE(inverted.find("campaign.mass_scale"), std::string::npos) << inverted;
  const std::string unknown = LoadError("  wind_speeds: [0, 1]\n");
  EXPECT_NE(unknown.find("wind_speeds"), std::string::npos) << unknown;
}

TEST(SampleScenarioTest, IsReproducibleAndWithinTheRanges) {
  CampaignConfig c = Nominal();
  c.spec.latency_s = {0.02, 0.08};
  c.spec.noise_sigma_dn = {1.0, 4.0};
  std::set<std::uint64_t> seeds;
  for (int i = 0; i < 200; ++i) {
    SampledInputs a, b;
    const MissionScenario s = SampleScenario(c.base, c.spec, i, &a);
    SampleScenario(c.base, c.spec, i, &b);
    ASSERT_EQ(a, b) << "run " << i;
    seeds.insert(a.seed);
    EXPECT_GE(a.wind_speed_mps, 0.0);
    EXPECT_LE(a.wind_speed_mps, 6.0);
    EXPECT_GE(a.mass_scale, 0.8);
    EXPECT_LE(a.mass_scale, 1.2);
    EXPECT_GE(a.latency_s, 0.02);
    EXPECT_LE(a.latency_s, 0.08);
    EXPECT_LE(a.target_offset_W_m.norm(), c.spec.target_offset_m);
    EXPECT_LE(std::abs(a.target_yaw_offset_rad), c.spec.target_yaw_offset_rad);
    EXPECT_LE((a.start_xy_W_m - c.base.start_xy_W_m).norm(), c.spec.start_offset_m);
    // The drawn offset is the operator's placing error: the navigator is told the nominal place
    EXPECT_EQ(s.start_xy_W_m, a.start_xy_W_m);
    EXPECT_EQ(s.autopilot.start_on_base.p_W_D_m.head<2>(), c.base.start_xy_W_m);
    // The scenario carries what was sampled.
    EXPECT_DOUBLE_EQ(s.sim.plant.mass_kg, c.base.sim.plant.mass_kg * a.mass_scale);
    EXPECT_DOUBLE_EQ(s.sim.wind.mean_speed_mps, a.wind_speed_mps);
    EXPECT_DOUBLE_EQ(s.sim.pose_sensor.latency_s, a.latency_s);
    EXPECT_DOUBLE_EQ(s.sim.world.target_yaw_rad,
                     c.base.sim.world.target_yaw_rad + a.target_yaw_offset_rad);
    EXPECT_EQ(s.seed, a.seed);
    EXPECT_EQ(s.autopilot.flight.velocity.m0_kg, c.base.autopilot.flight.velocity.m0_kg);
  }
  EXPECT_EQ(seeds.size(), 200u) << "runs share a seed";
}

// Every camera-error range set to something non-trivial.
CampaignSpec WithCameraErrors(CampaignSpec spec) {
  spec.exposure_s = Range{0.002, 0.01};
  spec.optics_blur_px = Range{0.3, 1.2};
  spec.focal_length_error = {-0.03, 0.02};
  spec.principal_point_offset_px = {1.0, 4.0};
  spec.camera_position_error_m = {0.002, 0.02};
  spec.camera_rotation_error_rad = {0.1 * std::numbers::pi / 180, 2 * std::numbers::pi / 180};
  spec.frame_drop_probability = Range{0.05, 0.2};
  return spec;
}

// The angle of R_a^T R_b, rad.
double AngleBetween(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

TEST(SampleScenarioTest, CameraErrorsAreWithinTheirRangesAndReproducible) {
  CampaignConfig c = Nominal();
  const CampaignSpec spec = WithCameraErrors(c.spec);
  const estimation::CameraModel& believed = c.base.camera.camera;
  for (int i = 0; i < 200; ++i) {
    SampledInputs a, b, old;
    const MissionScenario s = SampleScenario(c.base, spec, i, &a);
    SampleScenario(c.base, spec, i, &b);
    ASSERT_EQ(a, b) << "run " << i;
    EXPECT_GE(a.exposure_s, 0.002);
    EXPECT_LE(a.exposure_s, 0.01);
    EXPECT_GE(a.optics_blur_px, 0.3);
    EXPECT_LE(a.optics_blur_px, 1.2);
    EXPECT_GE(a.focal_length_error, -0.03);
    EXPECT_LE(a.focal_length_error, 0.02);
    EXPECT_GE(a.principal_point_offset_px.norm(), 1.0 - 1e-12);
    EXPECT_LE(a.principal_point_offset_px.norm(), 4.0 + 1e-12);
    EXPECT_GE(a.camera_position_error_D_m.norm(), 0.002 - 1e-12);
    EXPECT_LE(a.camera_position_error_D_m.norm(), 0.02 + 1e-12);
    EXPECT_GE(a.camera_rotation_error_D_rad.norm(), spec.camera_rotation_error_rad.min - 1e-12);
    EXPECT_LE(a.camera_rotation_error_D_rad.norm(), spec.camera_rotation_error_rad.max + 1e-12);
    EXPECT_GE(a.frame_drop_probability, 0.05);
    EXPECT_LE(a.frame_drop_probability, 0.2);
    // What was sampled is what the scenario flies.
    EXPECT_DOUBLE_EQ(s.camera.exposure_s, a.exposure_s);
    EXPECT_DOUBLE_EQ(s.camera.render.optics_blur_px, a.optics_blur_px);
    EXPECT_DOUBLE_EQ(s.faults.frame_drop_probability, a.frame_drop_probability);
    ASSERT_TRUE(s.camera.true_camera.has_value());
    EXPECT_NEAR(s.camera.true_camera->intrinsics().fx_px,
                believed.intrinsics().fx_px * (1 + a.focal_length_error), 1e-9);
    EXPECT_NEAR(AngleBetween(s.camera.true_camera->mount().R_D_Copt, believed.mount().R_D_Copt),
                a.camera_rotation_error_D_rad.norm(), 1e-9);
    // The camera errors draw after the older inputs, which therefore keep their values.
    SampleScenario(c.base, c.spec, i, &old);
    EXPECT_EQ(old.seed, a.seed);
    EXPECT_EQ(old.wind_speed_mps, a.wind_speed_mps);
    EXPECT_EQ(old.start_xy_W_m, a.start_xy_W_m);
  }
  // Another campaign seed, other errors.
  CampaignSpec reseeded = spec;
  reseeded.seed = spec.seed + 1;
  SampledInputs a, b;
  SampleScenario(c.base, spec, 3, &a);
  SampleScenario(c.base, reseeded, 3, &b);
  EXPECT_NE(a.camera_position_error_D_m, b.camera_position_error_D_m);
  EXPECT_NE(a.focal_length_error, b.focal_length_error);
}

TEST(SampleScenarioTest, UnsetCameraRangesKeepTheMissionsValuesAndNoError) {
  CampaignConfig c = Nominal();
  c.base.camera.exposure_s = 0.004;
  c.base.camera.render.optics_blur_px = 0.8;
  c.base.faults.frame_drop_probability = 0.1;
  CampaignSpec spec;  // every camera range unset or zero
  SampledInputs in;
  const MissionScenario s = SampleScenario(c.base, spec, 7, &in);
  EXPECT_EQ(s.camera.exposure_s, 0.004);
  EXPECT_EQ(s.camera.render.optics_blur_px, 0.8);
  EXPECT_EQ(s.faults.frame_drop_probability, 0.1);
  EXPECT_EQ(in.exposure_s, 0.004);
  EXPECT_EQ(s.camera.true_camera->intrinsics().fx_px, c.base.camera.camera.intrinsics().fx_px);
  EXPECT_EQ(s.camera.true_camera->intrinsics().cx_px, c.base.camera.camera.intrinsics().cx_px);
  EXPECT_EQ(s.camera.true_camera->mount().p_D_C, c.base.camera.camera.mount().p_D_C);
  EXPECT_EQ(s.camera.true_camera->mount().R_D_Copt, c.base.camera.camera.mount().R_D_Copt);
}

TEST(SampleScenarioTest, CalibrationErrorsReachTheTruthNotTheBelief) {
  CampaignConfig c = Nominal();
  c.spec.focal_length_error = {0.01, 0.01};
  c.spec.principal_point_offset_px = {2.0, 2.0};
  c.spec.camera_position_error_m = {0.005, 0.005};
  c.spec.camera_rotation_error_rad = {0.5 * std::numbers::pi / 180, 0.5 * std::numbers::pi / 180};
  SampledInputs in;
  const MissionScenario s = SampleScenario(c.base, c.spec, 11, &in);
  const estimation::CameraModel& believed = c.base.camera.camera;
  // The belief: the estimator's camera and the controller's p_D^C are the mission's.
  EXPECT_EQ(s.camera.camera.intrinsics().fx_px, believed.intrinsics().fx_px);
  EXPECT_EQ(s.camera.camera.intrinsics().cx_px, believed.intrinsics().cx_px);
  EXPECT_EQ(s.camera.camera.mount().p_D_C, believed.mount().p_D_C);
  EXPECT_EQ(s.camera.camera.mount().R_D_Copt, believed.mount().R_D_Copt);
  EXPECT_EQ(s.autopilot.mission.vcbf.p_D_C, c.base.autopilot.mission.vcbf.p_D_C);
  // The truth: 1 % longer focal length, the principal point 2 px off, the mount 5 mm and
  // 0.5 degrees off.
  ASSERT_TRUE(s.camera.true_camera.has_value());
  const estimation::CameraModel& truth = *s.camera.true_camera;
  EXPECT_NEAR(truth.intrinsics().fx_px, 1.01 * believed.intrinsics().fx_px, 1e-9);
  EXPECT_NEAR(truth.intrinsics().fy_px, 1.01 * believed.intrinsics().fy_px, 1e-9);
  EXPECT_NEAR(Eigen::Vector2d(truth.intrinsics().cx_px - believed.intrinsics().cx_px,
                              truth.intrinsics().cy_px - believed.intrinsics().cy_px)
                  .norm(),
              2.0, 1e-9);
  EXPECT_NEAR((truth.mount().p_D_C - believed.mount().p_D_C).norm(), 0.005, 1e-12);
  EXPECT_NEAR(AngleBetween(truth.mount().R_D_Copt, believed.mount().R_D_Copt),
              0.5 * std::numbers::pi / 180, 1e-9);
}

// The base's position in D estimated from one rendered frame, the drone hovering 1 m above W.
Eigen::Vector3d EstimatedBaseInD(const CameraSensingParams& params, const World& world) {
  CameraPoseSource source(params, world);
  PlantState truth;
  truth.p_W_D = {0.05, 0.02, -1.0};
  for (double t = 0.0; t < 0.2; t += 0.005) {
    if (const auto m = source.Poll(t, truth); m && m->base.valid) return m->base.p_D_F;
  }
  ADD_FAILURE() << "the base was not seen";
  return Eigen::Vector3d::Zero();
}

TEST(CameraPoseSourceTest, TheRendererSeesTheTrueCameraTheEstimatorTheBelievedOne) {
  const MissionScenario base = LoadMissionScenario(kConfigs + "setting1.yaml");
  const World world(base.sim.world);
  CameraSensingParams params = base.camera;
  params.render.parallel = false;
  const Eigen::Vector3d p_D_W_true = -(Eigen::Vector3d(0.05, 0.02, -1.0));
  const Eigen::Vector3d calibrated = EstimatedBaseInD(params, world);
  EXPECT_LT((calibrated - p_D_W_true).norm(), 0.01) << calibrated.transpose();

  // The true camera sits 3 cm further forward than the estimator believes: the base seems 3 cm
  // further aft, in D.
  estimation::CameraMount mount = params.camera.mount();
  mount.p_D_C.x() += 0.03;
  params.true_camera = estimation::CameraModel(params.camera.intrinsics(), mount);
  const Eigen::Vector3d shifted = EstimatedBaseInD(params, world);
  EXPECT_NEAR(shifted.x() - calibrated.x(), -0.03, 0.005) << shifted.transpose();
  EXPECT_NEAR(shifted.y() - calibrated.y(), 0.0, 0.005) << shifted.transpose();

  // A 5 % longer true focal length magnifies the image: the base seems 5 % closer to the camera.
  estimation::CameraIntrinsics k = params.camera.intrinsics();
  k.fx_px *= 1.05;
  k.fy_px *= 1.05;
  params.true_camera = estimation::CameraModel(k, params.camera.mount());
  const Eigen::Vector3d zoomed = EstimatedBaseInD(params, world);
  const double depth = calibrated.z() - params.camera.mount().p_D_C.z();
  EXPECT_NEAR(zoomed.z() - params.camera.mount().p_D_C.z(), depth / 1.05, 0.01)
      << zoomed.transpose();

  // A true camera of another size is refused.
  params.true_camera = estimation::CameraModel::D455Default(1280, 800);
  EXPECT_THROW(CameraPoseSource(params, world), std::invalid_argument);
}

TEST(StatisticsTest, WilsonIntervalByHand) {
  // 9 of 10, z = 1.96: centre (0.9 + 0.19208) / 1.38416 = 0.78898, half-width
  // 1.96 / 1.38416 * sqrt(0.009 + 0.009604) = 0.19314.
  const Interval ci = WilsonInterval(9, 10);
  EXPECT_NEAR(ci.low, 0.59584, 1e-4);
  EXPECT_NEAR(ci.high, 0.98212, 1e-4);
  // All successes: the upper end is 1, the lower n / (n + z^2) = 500 / 503.8416.
  const Interval all = WilsonInterval(500, 500);
  EXPECT_NEAR(all.high, 1.0, 1e-12);
  EXPECT_NEAR(all.low, 500.0 / 503.8416, 1e-9);
  EXPECT_DOUBLE_EQ(Quantile({4, 1, 3, 2}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(Quantile({4, 1, 3, 2}, 1.0), 4.0);
}

std::string Csv(const std::vector<RunOutcome>& runs) {
  std::ostringstream out;
  WriteRunsCsv(runs, out);
  return out.str();
}

// The message ReadRunsCsv throws for the text ("accepted" when it reads).
std::string ReadError(const std::string& csv, const std::string& source) {
  std::istringstream in(csv);
  try {
    ReadRunsCsv(in, source);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

TEST(CampaignTest, SixIdealRunsLandAndShardsReproduceThem) {
  CampaignConfig c = Nominal();
  c.spec.runs = 6;
  const std::vector<RunOutcome> all =
      RunCampaign(c.base, c.spec, ShardIndices(6, 0, 1), /*jobs=*/2);
  ASSERT_EQ(all.size(), 6u);
  const CampaignSummary summary = Summarize(all);
  // All six land on the target; whether each succeeds is the judge's barrier verdict (the
  // ascending VCBF is violated in about a quarter of the nominal runs: docs/montecarlo.md).
  EXPECT_EQ(summary.landed, 6) << Csv(all);
  EXPECT_LE(summary.landing_error_max_m, 0.02);
  for (const RunOutcome& r : all) {
    EXPECT_EQ(r.outcome, "landed") << "run " << r.index;
    const bool barriers_held = r.min_h.at("h_v_ascending") >= -c.spec.barrier_margin &&
                               r.min_h.at("h_d_landing") >= -c.spec.barrier_margin;
    EXPECT_EQ(r.success, barriers_held) << "run " << r.index << ": " << r.cause;
  }

  const std::vector<RunOutcome> shard0 = RunCampaign(c.base, c.spec, ShardIndices(6, 0, 2), 1);
  const std::vector<RunOutcome> shard1 = RunCampaign(c.base, c.spec, ShardIndices(6, 1, 2), 2);
  ASSERT_EQ(shard0.size() + shard1.size(), 6u);
  for (const RunOutcome& r : shard0) {
    EXPECT_EQ(r.index % 2, 0);
    EXPECT_EQ(r, all[r.index]) << "run " << r.index;
  }
  for (const RunOutcome& r : shard1) {
    EXPECT_EQ(r.index % 2, 1);
    EXPECT_EQ(r, all[r.index]) << "run " << r.index;
  }

  // Merge: the shards' CSVs read back and combined give the unsharded CSV and summary.
  std::istringstream in0(Csv(shard0)), in1(Csv(shard1));
  std::vector<RunOutcome> merged = ReadRunsCsv(in0, "shard0");
  for (RunOutcome& r : ReadRunsCsv(in1, "shard1")) merged.push_back(r);
  std::sort(merged.begin(), merged.end(),
            [](const RunOutcome& a, const RunOutcome& b) { return a.index < b.index; });
  EXPECT_EQ(Csv(merged), Csv(all));
  std::istringstream in_all(Csv(all));
  const std::vector<RunOutcome> all_read = ReadRunsCsv(in_all, "all");
  ASSERT_EQ(all_read.size(), all.size());
  for (std::size_t k = 0; k < all.size(); ++k) EXPECT_EQ(merged[k], all_read[k]) << "run " << k;
  const CampaignSummary again = Summarize(merged);
  EXPECT_EQ(again.successes, summary.successes);
  EXPECT_DOUBLE_EQ(again.landing_error_p90_m, summary.landing_error_p90_m);
  EXPECT_DOUBLE_EQ(again.min_h.at("h_d_landing").worst, summary.min_h.at("h_d_landing").worst);
  EXPECT_DOUBLE_EQ(again.min_h.at("h_v_ascending").p90, summary.min_h.at("h_v_ascending").p90);
  EXPECT_DOUBLE_EQ(again.markers_out_s.at("base_ascending").p99,
                   summary.markers_out_s.at("base_ascending").p99);
}

TEST(CampaignSpecTest, ValidateNamesTheBadRange) {
  const auto rejects = [](CampaignSpec spec, const std::string& key) {
    const std::string why = spec.Validate();
    EXPECT_NE(why.find(key), std::string::npos) << "'" << why << "' does not name " << key;
  };
  const CampaignSpec ok = WithCameraErrors({});
  EXPECT_EQ(ok.Validate(), "");
  CampaignSpec s = ok;
  s.exposure_s = Range{0.01, 0.002};
  rejects(s, "exposure_s");
  s = ok;
  s.optics_blur_px = Range{-0.1, 1.0};
  rejects(s, "optics_blur_px");
  s = ok;
  s.focal_length_error = {-0.6, 0.0};
  rejects(s, "focal_length_error");
  s = ok;
  s.principal_point_offset_px = {-1.0, 2.0};
  rejects(s, "principal_point_offset_px");
  s = ok;
  s.camera_position_error_m = {0.0, std::nan("")};
  rejects(s, "camera_position_error_m");
  s = ok;
  s.camera_rotation_error_rad = {0.0, 1.0};  // 57 degrees
  rejects(s, "camera_rotation_error_deg");
  s = ok;
  s.frame_drop_probability = Range{0.5, 1.5};
  rejects(s, "frame_drop_probability");

  // The mission-dependent limits: an exposure over one 30 Hz frame, a latency beyond the
  // sensors' 15 frames in flight.
  const CampaignConfig c = Nominal();
  s = ok;
  s.exposure_s = Range{0.0, 0.04};
  EXPECT_NE(s.ValidateFor(c.base).find("exposure_s"), std::string::npos);
  s = ok;
  s.latency_s = {0.0, 0.6};
  EXPECT_NE(s.ValidateFor(c.base).find("latency_s"), std::string::npos);
  EXPECT_EQ(ok.ValidateFor(c.base), "");
}

TEST(CampaignConfigTest, ReadsTheCameraErrorKeys) {
  const CampaignConfig c = LoadCampaignConfig(CampaignFile(
      "  exposure_s: [0.001, 0.004]\n  focal_length_error: [-0.01, 0.01]\n"
      "  camera_rotation_error_deg: [0, 0.5]\n  frame_drop_probability: [0, 0.1]\n"));
  ASSERT_TRUE(c.spec.exposure_s.has_value());
  EXPECT_DOUBLE_EQ(c.spec.exposure_s->max, 0.004);
  EXPECT_FALSE(c.spec.optics_blur_px.has_value()) << "an absent key keeps the mission's value";
  EXPECT_DOUBLE_EQ(c.spec.focal_length_error.min, -0.01);
  EXPECT_NEAR(c.spec.camera_rotation_error_rad.max, 0.5 * std::numbers::pi / 180, 1e-15);
  ASSERT_TRUE(c.spec.frame_drop_probability.has_value());
  EXPECT_DOUBLE_EQ(c.spec.frame_drop_probability->max, 0.1);

  const std::string rotation = LoadError("  camera_rotation_error_deg: [0, 90]\n");
  EXPECT_NE(rotation.find("campaign.camera_rotation_error_deg"), std::string::npos) << rotation;
  const std::string exposure = LoadError("  exposure_s: [0, 0.05]\n");  // over one 30 Hz frame
  EXPECT_NE(exposure.find("campaign.exposure_s"), std::string::npos) << exposure;
}

TEST(ConfigFilesTest, TheWideEnvelopeSamplesEveryInput) {
  const CampaignConfig c = LoadCampaignConfig(kConfigs + "campaign_wide.yaml");
  EXPECT_DOUBLE_EQ(c.spec.wind_speed_mps.max, 8.0);
  EXPECT_DOUBLE_EQ(c.spec.mass_scale.min, 0.7);
  EXPECT_DOUBLE_EQ(c.spec.latency_s.min, 0.03);
  EXPECT_DOUBLE_EQ(c.spec.latency_s.max, 0.1);
  ASSERT_TRUE(c.spec.frame_drop_probability.has_value());
  EXPECT_GT(c.spec.frame_drop_probability->max, 0.0);
  ASSERT_TRUE(c.spec.exposure_s.has_value());
  EXPECT_GT(c.spec.camera_position_error_m.max, 0.005);
  const CampaignConfig nominal = Nominal();
  EXPECT_DOUBLE_EQ(nominal.spec.focal_length_error.max, 0.01);
  EXPECT_DOUBLE_EQ(nominal.spec.principal_point_offset_px.max, 2.0);
  EXPECT_DOUBLE_EQ(nominal.spec.camera_position_error_m.max, 0.005);
}

// Runs with every input sampled and made-up outcomes (nothing flown).
std::vector<RunOutcome> SampledRuns(int count) {
  const CampaignConfig c = Nominal();
  const CampaignSpec spec = WithCameraErrors(c.spec);
  std::vector<RunOutcome> runs;
  for (int i = 0; i < count; ++i) {
    RunOutcome r;
    r.index = i;
    SampleScenario(c.base, spec, i, &r.inputs);
    r.outcome = i % 3 == 0 ? "crashed" : "landed";
    r.success = i % 3 != 0 && i % 4 != 0;
    r.cause = i % 3 == 0 ? "crashed" : (r.success ? "" : "landing_error");
    r.landing_error_m = 0.001 * std::sqrt(i + 1.0) / 3.0;
    r.mission_time_s = 20.0 + i / 7.0;
    if (i % 3 != 0) {  // a crash has no touchdown: its navigator errors stay NaN
      r.nav_position_error_m = 0.003 * std::sqrt(i + 2.0) / 7.0;
      r.nav_velocity_error_mps = 0.01 / (i + 3.0);
    }
    r.pose_lost_s = i % 2 == 0 ? 0.0 : 0.02 * i / 3.0;
    r.min_h["h_d_landing"] = -0.01 * i / 3.0;
    r.phase_time_s["landing"] = 3.0 + i / 9.0;
    runs.push_back(r);
  }
  return runs;
}

TEST(RunsCsvTest, RoundTripsEveryInputExactly) {
  const std::vector<RunOutcome> runs = SampledRuns(12);
  const std::string csv = Csv(runs);
  for (const char* column : {"exposure_s", "optics_blur_px", "focal_length_error",
                             "principal_dx_px", "camera_dz_D_m", "camera_roty_D_rad",
                             "frame_drop_probability", "nav_position_error_m",
                             "nav_velocity_error_mps", "pose_lost_s"}) {
    EXPECT_NE(csv.substr(0, csv.find('\n')).find(column), std::string::npos) << column;
  }
  std::istringstream in(csv);
  const std::vector<RunOutcome> back = ReadRunsCsv(in, "runs.csv");
  ASSERT_EQ(back.size(), runs.size());
  for (std::size_t k = 0; k < runs.size(); ++k) {
    EXPECT_EQ(back[k], runs[k]) << "run " << k;
    EXPECT_EQ(back[k].inputs.wind_direction_rad, runs[k].inputs.wind_direction_rad) << k;
    EXPECT_EQ(back[k].inputs.target_yaw_offset_rad, runs[k].inputs.target_yaw_offset_rad) << k;
  }
  EXPECT_EQ(Csv(back), csv);
}

// A runs.csv of an older version: without the `drop` columns, and the angle columns
// wind_direction_rad and target_dyaw_rad in degrees under their older _deg names.
std::string OlderCsv(const std::string& csv, const std::set<std::string>& drop) {
  std::istringstream in(csv);
  std::ostringstream out;
  out.precision(17);
  std::vector<std::string> header;
  for (std::string line; std::getline(in, line);) {
    const bool header_line = header.empty();
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    if (line.back() == ',') cells.emplace_back();
    if (header.empty()) header = cells;
    const char* separator = "";
    for (std::size_t k = 0; k < cells.size(); ++k) {
      if (drop.count(header[k])) continue;
      out << separator;
      separator = ",";
      const bool angle = header[k] == "wind_direction_rad" || header[k] == "target_dyaw_rad";
      if (!angle) {
        out << cells[k];
      } else if (header_line) {
        out << header[k].substr(0, header[k].size() - 3) << "deg";
      } else {
        out << std::stod(cells[k]) * 180 / std::numbers::pi;
      }
    }
    out << "\n";
  }
  return out.str();
}

TEST(RunsCsvTest, ReadsOlderFilesWithoutTheCameraColumns) {
  const std::vector<RunOutcome> runs = SampledRuns(5);
  const std::set<std::string> camera_columns = {
      "exposure_s",     "optics_blur_px", "focal_length_error", "principal_dx_px",
      "principal_dy_px", "camera_dx_D_m", "camera_dy_D_m",      "camera_dz_D_m",
      "camera_rotx_D_rad", "camera_roty_D_rad", "camera_rotz_D_rad", "frame_drop_probability"};
  const std::string old_csv = OlderCsv(Csv(runs), camera_columns);
  ASSERT_NE(old_csv.find("wind_direction_deg"), std::string::npos);
  ASSERT_EQ(old_csv.find("focal_length_error"), std::string::npos);
  std::istringstream in(old_csv);
  const std::vector<RunOutcome> back = ReadRunsCsv(in, "old.csv");
  ASSERT_EQ(back.size(), runs.size());
  const SampledInputs defaults;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    EXPECT_EQ(back[k].inputs.wind_speed_mps, runs[k].inputs.wind_speed_mps);
    EXPECT_NEAR(back[k].inputs.wind_direction_rad, runs[k].inputs.wind_direction_rad, 1e-15);
    EXPECT_NEAR(back[k].inputs.target_yaw_offset_rad, runs[k].inputs.target_yaw_offset_rad, 1e-15);
    EXPECT_EQ(back[k].inputs.start_xy_W_m, runs[k].inputs.start_xy_W_m);
    EXPECT_EQ(back[k].landing_error_m, runs[k].landing_error_m);
    EXPECT_EQ(back[k].cause, runs[k].cause);
    EXPECT_EQ(back[k].inputs.focal_length_error, defaults.focal_length_error);
    EXPECT_EQ(back[k].inputs.optics_blur_px, defaults.optics_blur_px);
  }
  // An older file still needs the older columns; an unknown column is named.
  const std::string no_wind = ReadError(OlderCsv(Csv(runs), {"wind_speed_mps"}), "old.csv");
  EXPECT_NE(no_wind.find("old.csv: line 1: no column 'wind_speed_mps'"), std::string::npos)
      << no_wind;
  std::string renamed = Csv(runs);
  renamed.replace(renamed.find("mass_scale"), 10, "mass_scales");
  const std::string unknown = ReadError(renamed, "bad.csv");
  EXPECT_NE(unknown.find("unknown column 'mass_scales'"), std::string::npos) << unknown;
}

TEST(WorstRunsTest, FailuresFirstThenTheLargestLandingErrors) {
  std::vector<RunOutcome> runs(5);
  const double errors[] = {0.005, 0.03, 0.012, 0.001, 0.012};
  const bool success[] = {true, false, true, false, true};
  for (int i = 0; i < 5; ++i) {
    runs[i].index = i;
    runs[i].landing_error_m = errors[i];
    runs[i].success = success[i];
  }
  EXPECT_EQ(WorstRuns(runs, 4), (std::vector<int>{1, 3, 2, 4}));
  EXPECT_EQ(WorstRuns(runs, 10).size(), 5u);
}

TEST(RunsCsvTest, ABadRowIsNamed) {
  const std::string short_row = ReadError(Csv({}) + "0,1,2\n", "runs.csv");
  EXPECT_NE(short_row.find("runs.csv: line 2"), std::string::npos) << short_row;
  std::string bad_cell = Csv(SampledRuns(1));
  bad_cell.replace(bad_cell.find('\n') + 1, 1, "x");
  const std::string not_a_number = ReadError(bad_cell, "runs.csv");
  EXPECT_NE(not_a_number.find("runs.csv: line 2: index or seed"), std::string::npos)
      << not_a_number;
}

}  // namespace
}  // namespace cbfnav::sim

namespace cbfnav::sim {
namespace {

TEST(StatisticsTest, TailsReadOnTheWorseSideByHand) {
  // Minima of four runs, lower is worse: sorted -0.3 (run 3), -0.1 (run 0), 0, 0.2. The 50 %
  // quantile is -0.05; "p90" (90 % of runs stay above) is the 10 % quantile, at position 0.3:
  // -0.3 + 0.3 * 0.2 = -0.24; p99 at 0.03: -0.3 + 0.03 * 0.2 = -0.294.
  const Tail minima = TailOf({{0, -0.1}, {1, 0.0}, {2, 0.2}, {3, -0.3}}, true);
  EXPECT_EQ(minima.runs, 4);
  EXPECT_NEAR(minima.p50, -0.05, 1e-15);
  EXPECT_NEAR(minima.p90, -0.24, 1e-15);
  EXPECT_NEAR(minima.p99, -0.294, 1e-15);
  EXPECT_EQ(minima.worst, -0.3);
  EXPECT_EQ(minima.worst_run, 3);
  EXPECT_EQ(minima.past_zero, 2);
  // Times out of view, higher is worse: 0, 0, 1, 3 s: p90 at position 2.7 is 1 + 0.7 * 2 = 2.4.
  const Tail out = TailOf({{5, 0.0}, {6, 3.0}, {7, 1.0}, {8, 0.0}}, false);
  EXPECT_NEAR(out.p50, 0.5, 1e-15);
  EXPECT_NEAR(out.p90, 2.4, 1e-15);
  EXPECT_EQ(out.worst, 3.0);
  EXPECT_EQ(out.worst_run, 6);
  EXPECT_EQ(out.past_zero, 2);
  EXPECT_TRUE(std::isnan(TailOf({}, true).p50));
  EXPECT_EQ(TailOf({}, true).worst_run, -1);
}

TEST(StatisticsTest, TheNavigatorsErrorAtTouchdownCountsOnlyTheRunsThatTouchedDown) {
  // Three runs: two touched down with navigator errors 0.01 and 0.03 m (0.1 and 0.2 m/s), one
  // crashed without a touchdown (NaN). Blind for 0, 2 and 5 s.
  std::vector<RunOutcome> runs(3);
  for (int i = 0; i < 3; ++i) runs[i].index = i;
  runs[0].nav_position_error_m = 0.01;
  runs[0].nav_velocity_error_mps = 0.1;
  runs[1].nav_position_error_m = 0.03;
  runs[1].nav_velocity_error_mps = 0.2;
  runs[0].pose_lost_s = 0.0;
  runs[1].pose_lost_s = 2.0;
  runs[2].pose_lost_s = 5.0;
  const CampaignSummary s = Summarize(runs);
  EXPECT_EQ(s.nav_position_error_m.runs, 2);
  EXPECT_NEAR(s.nav_position_error_m.p50, 0.02, 1e-15);
  EXPECT_EQ(s.nav_position_error_m.worst, 0.03);
  EXPECT_EQ(s.nav_position_error_m.worst_run, 1);
  EXPECT_NEAR(s.nav_velocity_error_mps.p50, 0.15, 1e-15);
  EXPECT_EQ(s.pose_lost_s.runs, 3);
  EXPECT_EQ(s.pose_lost_s.p50, 2.0);
  EXPECT_EQ(s.pose_lost_s.worst_run, 2);
  EXPECT_EQ(s.pose_lost_s.past_zero, 2);
}

TEST(StatisticsTest, ThePoseLostTimeIsSummarizedPerPhaseOverTheRunsThatEnteredIt) {
  // Three runs approached, without a pose for 0, 0 and 0.3 s; one of them also landed, blind for
  // 1 s.
  std::vector<RunOutcome> runs(3);
  for (int i = 0; i < 3; ++i) runs[i].index = i;
  runs[0].pose_lost_by_phase_s = {{"approaching", 0.0}, {"landing", 1.0}};
  runs[1].pose_lost_by_phase_s = {{"approaching", 0.0}};
  runs[2].pose_lost_by_phase_s = {{"approaching", 0.3}};
  const CampaignSummary s = Summarize(runs);
  ASSERT_EQ(s.pose_lost_by_phase_s.count("approaching"), 1u);
  EXPECT_EQ(s.pose_lost_by_phase_s.at("approaching").runs, 3);
  EXPECT_EQ(s.pose_lost_by_phase_s.at("approaching").past_zero, 1);
  EXPECT_EQ(s.pose_lost_by_phase_s.at("approaching").worst_run, 2);
  EXPECT_EQ(s.pose_lost_by_phase_s.at("landing").runs, 1);
  EXPECT_EQ(s.pose_lost_by_phase_s.at("landing").worst, 1.0);
}

CampaignConfig Far() { return LoadCampaignConfig(kConfigs + "campaign_far.yaml"); }

TEST(FarTargetTest, TheFileSamplesTargetsAllAroundAtOneAndAHalfToThreeAndAHalfMetres) {
  const CampaignConfig c = Far();
  ASSERT_TRUE(c.spec.target_distance_m.has_value());
  ASSERT_TRUE(c.spec.target_bearing_rad.has_value());
  EXPECT_DOUBLE_EQ(c.spec.target_distance_m->min, 1.5);
  EXPECT_DOUBLE_EQ(c.spec.target_distance_m->max, 3.5);
  EXPECT_NEAR(c.spec.target_bearing_rad->min, -std::numbers::pi, 1e-12);
  EXPECT_NEAR(c.spec.target_bearing_rad->max, std::numbers::pi, 1e-12);
  // The nominal envelope otherwise.
  const CampaignConfig nominal = Nominal();
  EXPECT_DOUBLE_EQ(c.spec.wind_speed_mps.max, nominal.spec.wind_speed_mps.max);
  EXPECT_DOUBLE_EQ(c.spec.mass_scale.min, nominal.spec.mass_scale.min);
  EXPECT_DOUBLE_EQ(c.spec.focal_length_error.max, nominal.spec.focal_length_error.max);
  EXPECT_DOUBLE_EQ(c.spec.target_yaw_offset_rad, nominal.spec.target_yaw_offset_rad);
}

TEST(FarTargetTest, TheTargetSitsAtTheSampledDistanceAndBearingAndUdPointsAtIt) {
  const CampaignConfig c = Far();
  const core::MissionParams& mission = c.base.autopilot.mission;
  int left = 0, behind = 0;
  for (int i = 0; i < 300; ++i) {
    SampledInputs in;
    const MissionScenario s = SampleScenario(c.base, c.spec, i, &in);
    const Eigen::Vector3d& p_W_T = s.sim.world.p_W_T_m;
    EXPECT_GE(in.target_distance_m, 1.5);
    EXPECT_LE(in.target_distance_m, 3.5);
    EXPECT_NEAR(p_W_T.head<2>().norm(), in.target_distance_m, 1e-12);
    EXPECT_NEAR(std::atan2(p_W_T.y(), p_W_T.x()), in.target_bearing_rad, 1e-12);
    EXPECT_EQ(p_W_T.z(), c.base.sim.world.p_W_T_m.z()) << "the mission's height is kept";
    EXPECT_EQ(in.target_offset_W_m, p_W_T.head<2>() - c.base.sim.world.p_W_T_m.head<2>());
    // u_D toward the bearing within the sampled error, inside the velocity box.
    const Eigen::Vector3d& u_D = s.autopilot.mission.u_D_apriori;
    const double off = std::remainder(in.apriori_direction_rad - in.target_bearing_rad,
                                      2 * std::numbers::pi);
    EXPECT_LE(std::abs(off), c.spec.apriori_direction_error_rad + 1e-12) << "run " << i;
    EXPECT_NEAR(std::atan2(u_D.y(), u_D.x()), in.apriori_direction_rad, 1e-12);
    EXPECT_LE(std::abs(u_D.x()), mission.v_max_mps.x() + 1e-15);
    EXPECT_LE(std::abs(u_D.y()), mission.v_max_mps.y() + 1e-15);
    EXPECT_NEAR(std::max(std::abs(u_D.x()), std::abs(u_D.y())), 0.1, 1e-12)
        << "as fast as the box allows in that direction";
    EXPECT_EQ(u_D.z(), mission.u_D_apriori.z());
    left += in.target_bearing_rad < 0.0;
    behind += std::abs(in.target_bearing_rad) > std::numbers::pi / 2;
  }
  // Every direction: about half to the left, half behind.
  EXPECT_GT(left, 120);
  EXPECT_GT(behind, 120);
}

TEST(FarTargetTest, AddingTheFamilyKeepsEveryOtherInput) {
  CampaignConfig c = Nominal();
  CampaignSpec far = c.spec;
  far.target_offset_m = 0.0;
  far.target_distance_m = Range{2.0, 3.0};
  far.target_bearing_rad = Range{-1.0, 1.0};
  far.apriori_direction_error_rad = 0.05;
  CampaignSpec near = c.spec;
  near.target_offset_m = 0.0;
  for (int i = 0; i < 20; ++i) {
    SampledInputs a, b;
    SampleScenario(c.base, far, i, &a);
    const MissionScenario s = SampleScenario(c.base, near, i, &b);
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_EQ(a.wind_speed_mps, b.wind_speed_mps);
    EXPECT_EQ(a.camera_rotation_error_D_rad, b.camera_rotation_error_D_rad);
    EXPECT_EQ(a.target_yaw_offset_rad, b.target_yaw_offset_rad);
    // Without the family the mission's target and u_D fly, and the geometry records them.
    EXPECT_EQ(s.autopilot.mission.u_D_apriori, c.base.autopilot.mission.u_D_apriori);
    EXPECT_NEAR(b.target_distance_m, c.base.sim.world.p_W_T_m.head<2>().norm(), 1e-15);
    EXPECT_EQ(b.apriori_direction_rad, 0.0);
  }
}

TEST(FarTargetTest, TheKeysAreCheckedTogether) {
  const std::string alone = LoadError("  target_distance_m: [1.5, 3.5]\n");
  EXPECT_NE(alone.find("target_distance_m and target_bearing_deg"), std::string::npos) << alone;
  const std::string both = LoadError(
      "  target_distance_m: [1.5, 3.5]\n  target_bearing_deg: [-180, 180]\n"
      "  target_offset_m: 0.05\n");
  EXPECT_NE(both.find("campaign.target_offset_m"), std::string::npos) << both;
  const std::string error =
      LoadError("  apriori_direction_error_deg: 5\n");  // no bearing to perturb
  EXPECT_NE(error.find("apriori_direction_error_deg"), std::string::npos) << error;
  const std::string far = LoadError(
      "  target_distance_m: [1.5, 30]\n  target_bearing_deg: [-180, 180]\n");
  EXPECT_NE(far.find("campaign.target_distance_m"), std::string::npos) << far;
  EXPECT_EQ(LoadError("  target_distance_m: [1.5, 3.5]\n  target_bearing_deg: [-180, 180]\n"
                      "  apriori_direction_error_deg: 5\n  altitude_tolerance_m: 0.1\n"),
            "accepted");
}

TEST(FunnelFamilyTest, TheFileSamplesAGustDuringTheLandingWithinItsRanges) {
  const CampaignConfig c = LoadCampaignConfig(kConfigs + "campaign_funnel.yaml");
  ASSERT_TRUE(c.spec.landing_gust_peak_mps.has_value());
  EXPECT_EQ(c.spec.target_offset_m, 0.25);
  double lowest = 1e9, highest = 0.0;
  for (int i = 0; i < 200; ++i) {
    SampledInputs in;
    const MissionScenario s = SampleScenario(c.base, c.spec, i, &in);
    EXPECT_GE(in.gust_peak_mps, 3.0);
    EXPECT_LE(in.gust_peak_mps, 7.0);
    EXPECT_GE(in.gust_duration_s, 1.0);
    EXPECT_LE(in.gust_duration_s, 3.0);
    EXPECT_GE(in.gust_delay_s, 6.0);
    EXPECT_LE(in.gust_delay_s, 12.0);
    EXPECT_LE(std::abs(in.gust_direction_rad), std::numbers::pi);
    EXPECT_LE(in.target_offset_W_m.norm(), 0.25);
    // What was drawn is what flies.
    EXPECT_EQ(s.sim.wind.landing_gust.peak_speed_mps, in.gust_peak_mps);
    EXPECT_EQ(s.sim.wind.landing_gust.duration_s, in.gust_duration_s);
    EXPECT_EQ(s.sim.wind.landing_gust.delay_s, in.gust_delay_s);
    EXPECT_EQ(s.sim.wind.landing_gust.direction_rad, in.gust_direction_rad);
    lowest = std::min(lowest, in.gust_peak_mps);
    highest = std::max(highest, in.gust_peak_mps);
  }
  EXPECT_LT(lowest, 3.2);  // the range is covered, not one value
  EXPECT_GT(highest, 6.8);
}

TEST(FunnelFamilyTest, AddingTheGustKeepsEveryOtherInputAndWithoutItNoneFlies) {
  const CampaignConfig c = Nominal();
  CampaignSpec gusty = c.spec;
  gusty.landing_gust_peak_mps = Range{2.0, 5.0};
  gusty.landing_gust_delay_s = Range{0.0, 2.0};
  for (int i = 0; i < 20; ++i) {
    SampledInputs a, b;
    SampleScenario(c.base, gusty, i, &a);
    const MissionScenario calm = SampleScenario(c.base, c.spec, i, &b);
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_EQ(a.wind_speed_mps, b.wind_speed_mps);
    EXPECT_EQ(a.target_offset_W_m, b.target_offset_W_m);
    EXPECT_EQ(a.apriori_direction_rad, b.apriori_direction_rad);
    EXPECT_GT(a.gust_peak_mps, 0.0);
    EXPECT_EQ(b.gust_peak_mps, 0.0);
    EXPECT_FALSE(calm.sim.wind.landing_gust.enabled());
  }
  gusty.landing_gust_duration_s = Range{0.0, 1.0};
  EXPECT_NE(gusty.Validate().find("landing_gust_duration_s = [0, 1]"), std::string::npos)
      << gusty.Validate();
}

}  // namespace
}  // namespace cbfnav::sim
