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

#include "cbfnav/sim/mission/mission_config.h"

namespace cbfnav::sim {
namespace {

const std::string kConfigs = std::string(CBFNAV_SOURCE_DIR) + "/configs/";

CampaignConfig Nominal() { return LoadCampaignConfig(kConfigs + "campaign_nominal.yaml"); }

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
  const std::string path = testing::TempDir() + "/bad_campaign.yaml";
  std::ofstream(path) << "mission: " << kConfigs << "setting1.yaml\n"
                      << "campaign:\n  mass_scale: [1.3, 0.7]\n";
  try {
    LoadCampaignConfig(path);
    FAIL() << "an inverted range was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mass_scale"), std::string::npos) << e.what();
  }
  std::ofstream(path) << "mission: " << kConfigs << "setting1.yaml\n"
                      << "campaign:\n  wind_speeds: [0, 1]\n";
  EXPECT_THROW(LoadCampaignConfig(path), std::invalid_argument);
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

TEST(JudgeRunTest, AppliesTheFailureRulesInOrder) {
  const CampaignSpec spec;
  MissionResult r;
  r.outcome = "landed";
  r.landed = true;
  r.landing_error_m = 0.01;
  r.min_h_d["landing"] = -0.01;
  r.min_h_d["approaching"] = -0.8;  // starts below the focus altitude: not judged
  EXPECT_TRUE(JudgeRun(0, {}, r, spec).success);
  r.landing_error_m = 0.03;
  EXPECT_EQ(JudgeRun(0, {}, r, spec).cause, "landing_error");
  r.min_h_d["landing"] = -0.06;
  EXPECT_EQ(JudgeRun(0, {}, r, spec).cause, "barrier_violation");
  r.outcome = "crashed";
  r.landed = false;
  EXPECT_EQ(JudgeRun(0, {}, r, spec).cause, "crashed");
  r.outcome = "timeout";
  EXPECT_EQ(JudgeRun(0, {}, r, spec).cause, "timeout");
  EXPECT_FALSE(JudgeRun(0, {}, r, spec).success);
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

TEST(CampaignTest, SixIdealRunsLandAndShardsReproduceThem) {
  CampaignConfig c = Nominal();
  c.spec.runs = 6;
  const std::vector<RunOutcome> all =
      RunCampaign(c.base, c.spec, ShardIndices(6, 0, 1), /*jobs=*/2);
  ASSERT_EQ(all.size(), 6u);
  const CampaignSummary summary = Summarize(all);
  EXPECT_EQ(summary.successes, 6) << Csv(all);
  EXPECT_LE(summary.landing_error_max_m, 0.02);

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
  EXPECT_DOUBLE_EQ(again.worst_min_h.at("h_d_landing").value,
                   summary.worst_min_h.at("h_d_landing").value);
}

TEST(RunsCsvTest, ABadRowIsNamed) {
  std::istringstream in(Csv({}) + "0,1,2\n");
  try {
    ReadRunsCsv(in, "runs.csv");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("runs.csv: line 2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cbfnav::sim
