// What `montecarlo merge` refuses (issue 10): a set of shards that is not exactly 0..n-1 of one
// campaign, or whose runs are missing, doubled or foreign; and runs.csv's text, old and new.
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cbfnav/sim/campaign/campaign.h"

namespace cbfnav::sim {
namespace {

ShardIdentity Identity(int shard, int shards) {
  ShardIdentity id;
  id.campaign_file = "campaign.yaml";
  id.campaign_sha256 = "c0ffee";
  id.mission_sha256 = "feed";
  id.seed = 2;
  id.runs = 10;
  id.sensing = "ideal";
  id.filter = "cbf_qp";
  id.backend = "analytic";
  id.fallback_backend = "analytic";
  id.ascending_barrier = "visual_locking";
  id.descending_barrier = "descending";
  id.shard = shard;
  id.shards = shards;
  return id;
}

// Shard i of n as it was written: the runs ShardIndices gives it.
ShardFolder Shard(int shard, int shards) {
  ShardFolder s;
  s.folder = "out/mc" + std::to_string(shard);
  s.identity = Identity(shard, shards);
  for (const int i : ShardIndices(s.identity.runs, shard, shards)) {
    RunOutcome r;
    r.index = i;
    s.runs.push_back(r);
  }
  return s;
}

std::vector<ShardFolder> Complete(int n) {
  std::vector<ShardFolder> shards;
  for (int i = 0; i < n; ++i) shards.push_back(Shard(i, n));
  return shards;
}

// The message, which must name every one of `words`.
void ExpectRefused(const std::vector<ShardFolder>& shards, const std::vector<std::string>& words) {
  const std::string why = CheckShards(shards);
  ASSERT_FALSE(why.empty()) << "accepted";
  for (const std::string& w : words) EXPECT_NE(why.find(w), std::string::npos) << why;
}

TEST(CheckShardsTest, AcceptsExactlyTheShardsOfOneCampaignInAnyOrder) {
  EXPECT_EQ(CheckShards(Complete(3)), "");
  EXPECT_EQ(CheckShards(Complete(1)), "");
  std::vector<ShardFolder> reversed = Complete(3);
  std::swap(reversed[0], reversed[2]);
  EXPECT_EQ(CheckShards(reversed), "");
}

TEST(CheckShardsTest, AMissingShardIsNamed) {
  std::vector<ShardFolder> shards = Complete(4);
  shards.erase(shards.begin() + 2);
  ExpectRefused(shards, {"shard(s) 2/4 missing"});
  ExpectRefused({}, {"no shards"});
}

TEST(CheckShardsTest, AShardGivenTwiceIsNamed) {
  std::vector<ShardFolder> shards = Complete(2);
  ShardFolder again = Shard(1, 2);
  again.folder = "copy/mc1";
  shards.push_back(again);
  ExpectRefused(shards, {"shard 1/2 is given 2 times", "out/mc1", "copy/mc1"});
}

TEST(CheckShardsTest, MixedCampaignsAreNamedWithTheirFolders) {
  const auto refused_when = [](auto change, const std::vector<std::string>& words) {
    std::vector<ShardFolder> shards = Complete(2);
    change(&shards[1].identity);
    ExpectRefused(shards, words);
  };
  refused_when([](ShardIdentity* i) { i->campaign_sha256 = "decaf"; },
               {"campaign files", "c0ffee", "decaf", "out/mc1"});
  refused_when([](ShardIdentity* i) { i->mission_sha256 = "beef"; }, {"mission files"});
  refused_when([](ShardIdentity* i) { i->seed = 3; }, {"seeds", "'2' (out/mc0)", "'3' (out/mc1)"});
  refused_when([](ShardIdentity* i) { i->runs = 20; }, {"run counts"});
  refused_when([](ShardIdentity* i) { i->sensing = "camera"; }, {"sensing"});
  refused_when([](ShardIdentity* i) { i->backend = "ipopt"; }, {"backends", "ipopt"});
  refused_when([](ShardIdentity* i) { i->fallback_backend = ""; }, {"fallback backends"});
  refused_when([](ShardIdentity* i) { i->filter = "passthrough"; }, {"filters"});
  refused_when([](ShardIdentity* i) { i->robust_lock = true; }, {"robust locks"});
  refused_when([](ShardIdentity* i) { i->descending_barrier = "flat"; },
               {"barriers", "visual_locking / flat"});
  // Shards of 2 and of 3 of the same campaign.
  std::vector<ShardFolder> shards = {Shard(0, 2), Shard(1, 3), Shard(2, 3)};
  ExpectRefused(shards, {"shard counts n"});
}

TEST(CheckShardsTest, RunsMissingDoubledOrForeignAreNamed) {
  std::vector<ShardFolder> shards = Complete(2);
  shards[0].runs.erase(shards[0].runs.begin() + 1);  // run 2
  ExpectRefused(shards, {"out/mc0 (shard 0/2): runs.csv lacks run(s) 2"});
  shards = Complete(2);
  shards[1].runs.push_back(shards[1].runs.front());  // run 1 twice
  ExpectRefused(shards, {"out/mc1 (shard 1/2): run(s) 1 twice"});
  shards = Complete(2);
  shards[1].runs.push_back(shards[0].runs.front());  // run 0 in shard 1 too
  ExpectRefused(shards, {"run(s) 0 are not runs of this shard"});
}

std::string Csv(const std::vector<RunOutcome>& runs) {
  std::ostringstream out;
  WriteRunsCsv(runs, out);
  return out.str();
}

std::vector<RunOutcome> Read(const std::string& csv) {
  std::istringstream in(csv);
  return ReadRunsCsv(in, "runs.csv");
}

TEST(RunsCsvTest, TheErrorTextRoundTripsWithCommasQuotesAndLineBreaks) {
  std::vector<RunOutcome> runs(3);
  runs[0].index = 0;
  runs[0].outcome = runs[0].cause = "error";
  runs[0].error = "camera sensing: latency_s = 0.6, \"too long\"\nsecond line";
  runs[1].index = 1;
  runs[1].outcome = "landed";
  runs[1].success = true;
  runs[1].target_reachable = true;
  runs[1].max_altitude_m = 1.8125;
  runs[1].markers_out_s = {{"base_takeoff", 4.25}, {"target_landing", 0.0}};
  runs[1].pose_lost_by_phase_s = {{"takeoff", 3.5}, {"approaching", 0.0}};
  runs[2].index = 2;
  runs[2].outcome = "returned_to_base";
  runs[2].target_reachable = false;
  const std::string csv = Csv(runs);
  EXPECT_NE(csv.find("\"camera sensing: latency_s = 0.6, \"\"too long\"\"\nsecond line\""),
            std::string::npos)
      << csv;
  const std::vector<RunOutcome> back = Read(csv);
  ASSERT_EQ(back.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(back[k], runs[k]) << "run " << k;
  EXPECT_EQ(back[0].error, runs[0].error);
  EXPECT_FALSE(back[0].target_reachable.has_value());
  EXPECT_EQ(back[2].target_reachable, std::optional<bool>(false));
  EXPECT_EQ(Csv(back), csv);
}

TEST(RunsCsvTest, AFileOfBeforeIssue10StillReads) {
  // The header and a row of the previous version: no geometry, altitude, marker or error
  // columns, and its one barrier cause `barrier_violation` (the landing's DCBF).
  const std::string old_csv =
      "index,seed,wind_speed_mps,wind_direction_rad,mass_scale,inertia_scale,drag_scale,"
      "noise_sigma_dn,latency_s,exposure_s,optics_blur_px,focal_length_error,principal_dx_px,"
      "principal_dy_px,camera_dx_D_m,camera_dy_D_m,camera_dz_D_m,camera_rotx_D_rad,"
      "camera_roty_D_rad,camera_rotz_D_rad,frame_drop_probability,target_dx_W_m,target_dy_W_m,"
      "target_dyaw_rad,start_x_W_m,start_y_W_m,landing_error_m,touchdown_speed_mps,"
      "mission_time_s,min_h_v_takeoff,min_h_v_ascending,min_h_d_approaching,min_h_d_landing,"
      "time_takeoff_s,time_ascending_s,time_approaching_s,time_landing_s,time_touchdown_s,"
      "outcome,success,cause\n"
      "4,77,3.5,0.25,1,1,1,2,0.05,0,0.5,0,0,0,0,0,0,0,0,0,0,0.01,0,0.1,0,0,0.012,0.08,40,"
      "-0.9,-0.02,-0.8,-0.07,10,5,7,13,3,landed,0,barrier_violation\n";
  const std::vector<RunOutcome> back = Read(old_csv);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].index, 4);
  EXPECT_EQ(back[0].inputs.wind_speed_mps, 3.5);
  EXPECT_EQ(back[0].min_h.at("h_d_landing"), -0.07);
  EXPECT_EQ(back[0].cause, "dcbf_violation");
  EXPECT_EQ(back[0].error, "");
  EXPECT_TRUE(back[0].markers_out_s.empty());
  EXPECT_TRUE(back[0].pose_lost_by_phase_s.empty());
  EXPECT_FALSE(back[0].target_reachable.has_value());
  EXPECT_EQ(back[0].inputs.target_distance_m, 0.0);
}

TEST(RunsCsvTest, AnOpenQuoteIsNamed) {
  const std::string csv = Csv({RunOutcome{}});
  const std::string broken = csv.substr(0, csv.size() - 1) + "\"never closed\n";
  try {
    Read(broken);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("runs.csv: line 2: a quoted field is not closed"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace cbfnav::sim
