// cbfnav montecarlo end to end (issue 10), the built binary on short campaigns: every backend
// flies the same runs with --jobs 2 as with --jobs 1 (Ipopt in worker processes), merge refuses
// every incomplete or mixed set of shards with exit 2, and a failed write exits 3 naming the file.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cbfnav/solvers/qp_solver_registry.h"

namespace {

namespace fs = std::filesystem;

struct AppRun {
  int exit_code = -1;
  std::string out, err;
};

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A fresh folder of this test (ctest runs tests in parallel).
fs::path Folder() {
  const fs::path dir = fs::path(::testing::TempDir()) /
                       ("cbfnav_mc_" +
                        std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
                        "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A short campaign file in `dir`: `runs` runs of the nominal envelope on setting 1 that end after
// `max_time_s` (a timeout is a run like any other for these checks).
fs::path CampaignFile(const fs::path& dir, int runs, double max_time_s,
                      const std::string& name = "campaign.yaml") {
  const fs::path path = dir / name;
  std::ofstream(path) << "mission: " << CBFNAV_SOURCE_DIR << "/configs/setting1.yaml\n"
                      << "sensing: ideal\ncampaign:\n  runs: " << runs << "\n  seed: 3\n"
                      << "  wind_speed_mps: [0, 6]\n  mass_scale: [0.8, 1.2]\n"
                      << "  target_offset_m: 0.05\n  max_time_s: " << max_time_s << "\n";
  return path;
}

AppRun Cbfnav(const std::string& arguments, const fs::path& dir) {
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string command = std::string("'") + CBFNAV_PATH + "' " + arguments + " > '" +
                              out.string() + "' 2> '" + err.string() + "'";
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ReadFile(out), ReadFile(err)};
}

// `montecarlo --config FILE --no-plots --out DIR` plus `more`.
AppRun Campaign(const fs::path& file, const fs::path& out, const std::string& more,
             const fs::path& dir) {
  return Cbfnav("montecarlo --config '" + file.string() + "' --no-plots --out '" + out.string() +
                    "' " + more,
                dir);
}

AppRun Merge(const std::vector<fs::path>& shards, const fs::path& out, const fs::path& dir,
          const std::string& more = "") {
  std::string arguments = "montecarlo merge --no-plots --quiet --out '" + out.string() + "' " + more;
  for (const fs::path& s : shards) arguments += " '" + s.string() + "'";
  return Cbfnav(arguments, dir);
}

bool Finished(const AppRun& r) { return r.exit_code == 0 || r.exit_code == 1; }

class EveryBackend : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryBackend, TwoJobsLandTheRunsOfOne) {
  // GIVEN two 8 s runs (the take-off under the VCBF: some 400 solves a run; Ipopt takes 10 to
  // 50 times the others' solve time) on one job and on two.
  const fs::path dir = Folder();
  const fs::path file = CampaignFile(dir, 2, 8.0);
  const std::string backend = "--backend " + GetParam();
  const AppRun one = Campaign(file, dir / "one", backend + " --jobs 1", dir);
  const AppRun two = Campaign(file, dir / "two", backend + " --jobs 2", dir);
  ASSERT_TRUE(Finished(one)) << one.err;
  ASSERT_TRUE(Finished(two)) << two.err;
  const std::string csv = ReadFile(dir / "one" / "runs.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3) << csv;
  EXPECT_EQ(ReadFile(dir / "two" / "runs.csv"), csv);
  EXPECT_EQ(csv.find(",error,error,"), std::string::npos) << csv;
  // The backend that is not thread-safe flew in worker processes, the others on threads.
  const bool processes = !cbfnav::solvers::IsQpSolverThreadSafe(GetParam());
  EXPECT_NE(two.out.find(processes ? "2 worker processes" : "2 threads"), std::string::npos)
      << two.out;
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Backends, EveryBackend,
                         ::testing::ValuesIn(cbfnav::solvers::KnownQpSolverIds()));

TEST(RobustLock, ReachesTheWorkerProcessesAndTheManifest) {
  // GIVEN two 15 s runs (into the ascent, where the robust lock acts), flown with Ipopt (worker
  // processes) on two jobs and on one with --robust-lock, and with analytic with and without it
  const fs::path dir = Folder();
  const fs::path file = CampaignFile(dir, 2, 15.0);
  const AppRun two = Campaign(file, dir / "two", "--backend ipopt --robust-lock --jobs 2", dir);
  const AppRun one = Campaign(file, dir / "one", "--backend ipopt --robust-lock --jobs 1", dir);
  const AppRun robust = Campaign(file, dir / "robust", "--backend analytic --robust-lock", dir);
  const AppRun cone = Campaign(file, dir / "cone", "--backend analytic", dir);
  ASSERT_TRUE(Finished(two) && Finished(one) && Finished(robust) && Finished(cone))
      << two.err << one.err << robust.err << cone.err;
  EXPECT_NE(two.out.find("2 worker processes"), std::string::npos) << two.out;
  // THEN the workers flew the robust lock too, it changes the flights, and the manifest says
  // which it was (merge refuses to mix them)
  EXPECT_EQ(ReadFile(dir / "two" / "runs.csv"), ReadFile(dir / "one" / "runs.csv"));
  EXPECT_NE(ReadFile(dir / "cone" / "runs.csv"), ReadFile(dir / "robust" / "runs.csv"));
  EXPECT_NE(ReadFile(dir / "two" / "shard.json").find("\"robust_lock\": true"),
            std::string::npos);
  EXPECT_NE(ReadFile(dir / "cone" / "shard.json").find("\"robust_lock\": false"),
            std::string::npos);
  fs::remove_all(dir);
}

// Three shards of a six-run campaign, flown once for all the merge tests.
class MergeTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::path(::testing::TempDir()) /
                        ("cbfnav_mc_merge_" + std::to_string(getpid())));
    fs::remove_all(*dir_);
    fs::create_directories(*dir_);
    file_ = new fs::path(CampaignFile(*dir_, 6, 6.0));
    for (int i = 0; i < 3; ++i) {
      const AppRun r = Campaign(*file_, Shard(i), "--quiet --shard " + std::to_string(i) + "/3",
                             *dir_);
      ASSERT_TRUE(Finished(r)) << r.err;
    }
    const AppRun all = Campaign(*file_, *dir_ / "all", "--quiet", *dir_);
    ASSERT_TRUE(Finished(all)) << all.err;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete file_;
  }
  static fs::path Shard(int i) { return *dir_ / ("shard" + std::to_string(i)); }
  // A copy of shard i that a test may spoil.
  static fs::path Copy(int i, const std::string& name) {
    const fs::path copy = *dir_ / name;
    fs::remove_all(copy);
    fs::copy(Shard(i), copy, fs::copy_options::recursive);
    return copy;
  }
  static void ExpectRefused(const AppRun& r, const std::string& named) {
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(named), std::string::npos) << r.err;
  }
  static fs::path* dir_;
  static fs::path* file_;
};
fs::path* MergeTest::dir_ = nullptr;
fs::path* MergeTest::file_ = nullptr;

TEST_F(MergeTest, TheWholeSetMergesIntoTheUnshardedCampaign) {
  const AppRun r = Merge({Shard(2), Shard(0), Shard(1)}, *dir_ / "merged", *dir_);
  ASSERT_TRUE(Finished(r)) << r.err;
  EXPECT_EQ(ReadFile(*dir_ / "merged" / "runs.csv"), ReadFile(*dir_ / "all" / "runs.csv"));
  // The merged folder is the campaign's shard 0/1: it merges again.
  const AppRun again = Merge({*dir_ / "merged"}, *dir_ / "merged_again", *dir_);
  EXPECT_TRUE(Finished(again)) << again.err;
}

// The value of `column` in the runs.csv row of run `index`, as text.
std::string RunsCsvValue(const std::string& csv, int index, const std::string& column) {
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  const auto cells = [](const std::string& row) {
    std::vector<std::string> out;
    std::stringstream split(row);
    for (std::string cell; std::getline(split, cell, ',');) out.push_back(cell);
    return out;
  };
  const std::vector<std::string> header = cells(line);
  const auto at = std::find(header.begin(), header.end(), column) - header.begin();
  while (std::getline(lines, line)) {
    const std::vector<std::string> row = cells(line);
    if (!row.empty() && row[0] == std::to_string(index)) return row.at(at);
  }
  return "";
}

TEST_F(MergeTest, OnlyRunsReFliesTheChosenRunsAsTheCampaignFlewThem) {
  // GIVEN runs 4 and 1 of the six-run campaign re-flown alone
  const fs::path out = *dir_ / "only";
  const AppRun r = Cbfnav("montecarlo --config '" + file_->string() + "' --only-runs 4,1 " +
                              "--quiet --out '" + out.string() + "'",
                          *dir_);
  ASSERT_TRUE(Finished(r)) << r.err;
  // THEN each has its trajectory and summary, and is the campaign's run to the last digit
  const std::string csv = ReadFile(*dir_ / "all" / "runs.csv");
  for (const int index : {4, 1}) {
    SCOPED_TRACE("run " + std::to_string(index));
    const fs::path run = out / ("run_" + std::to_string(index));
    const std::string trajectory = ReadFile(run / "trajectory.csv");
    EXPECT_GT(std::count(trajectory.begin(), trajectory.end(), '\n'), 100);
    const nlohmann::json summary = nlohmann::json::parse(ReadFile(run / "summary.json"));
    EXPECT_EQ(summary["campaign"]["run"], index);
    EXPECT_EQ(summary["outcome"], RunsCsvValue(csv, index, "outcome"));
    EXPECT_EQ(summary["min_h_v"]["takeoff"].get<double>(),
              std::stod(RunsCsvValue(csv, index, "min_h_v_takeoff")));
  }
  EXPECT_FALSE(fs::exists(out / "run_0"));
  EXPECT_FALSE(fs::exists(out / "runs.csv"));  // not a campaign: nothing to merge by mistake
  // and a run the campaign does not have, or a shard beside it, is refused
  ExpectRefused(Cbfnav("montecarlo --config '" + file_->string() + "' --only-runs 6 --out '" +
                           out.string() + "'",
                       *dir_),
                "--only-runs 6: expected run indices in [0, 6)");
  ExpectRefused(Cbfnav("montecarlo --config '" + file_->string() +
                           "' --only-runs 1 --shard 0/2 --out '" + out.string() + "'",
                       *dir_),
                "--only-runs and --shard: give one");
}

TEST_F(MergeTest, AMissingShardIsRefused) {
  ExpectRefused(Merge({Shard(0), Shard(2)}, *dir_ / "m", *dir_), "shard(s) 1/3 missing");
}

TEST_F(MergeTest, AShardTwiceIsRefused) {
  ExpectRefused(Merge({Shard(0), Shard(1), Shard(2), Shard(1)}, *dir_ / "m", *dir_),
                "shard 1/3 is given 2 times");
}

TEST_F(MergeTest, AMissingOrDoubledRunIsRefused) {
  // Shard 1 holds runs 1 and 4: drop run 4's row, then double run 1's.
  const fs::path lacking = Copy(1, "lacking");
  std::string csv = ReadFile(lacking / "runs.csv");
  const std::size_t row4 = csv.find("\n4,");
  ASSERT_NE(row4, std::string::npos);
  std::ofstream(lacking / "runs.csv") << csv.substr(0, row4 + 1);
  ExpectRefused(Merge({Shard(0), lacking, Shard(2)}, *dir_ / "m", *dir_),
                "lacks run(s) 4");
  const fs::path doubled = Copy(1, "doubled");
  csv = ReadFile(doubled / "runs.csv");
  const std::size_t row1 = csv.find("\n1,") + 1;
  std::ofstream(doubled / "runs.csv") << csv << csv.substr(row1, csv.find('\n', row1) - row1 + 1);
  ExpectRefused(Merge({Shard(0), doubled, Shard(2)}, *dir_ / "m", *dir_), "run(s) 1 twice");
}

TEST_F(MergeTest, MixedSeedsCampaignFilesOrBackendsAreRefused) {
  const fs::path seed9 = *dir_ / "seed9";
  ASSERT_TRUE(Finished(Campaign(*file_, seed9, "--quiet --shard 2/3 --seed 9", *dir_)));
  ExpectRefused(Merge({Shard(0), Shard(1), seed9}, *dir_ / "m", *dir_), "the shards mix seeds");
  // The same keys with one more comment line: another file's content.
  const fs::path edited = *dir_ / "edited.yaml";
  std::ofstream(edited) << ReadFile(*file_) << "# edited\n";
  const fs::path other = *dir_ / "other_file";
  ASSERT_TRUE(Finished(Campaign(edited, other, "--quiet --shard 2/3", *dir_)));
  ExpectRefused(Merge({Shard(0), Shard(1), other}, *dir_ / "m", *dir_),
                "the shards mix campaign files");
  const fs::path nlopt = *dir_ / "nlopt";
  ASSERT_TRUE(Finished(Campaign(*file_, nlopt, "--quiet --shard 2/3 --backend nlopt", *dir_)));
  ExpectRefused(Merge({Shard(0), Shard(1), nlopt}, *dir_ / "m", *dir_), "the shards mix backends");
  // --config must be the shards' campaign file.
  ExpectRefused(Merge({Shard(0), Shard(1), Shard(2)}, *dir_ / "m", *dir_,
                      "--config '" + edited.string() + "'"),
                "not the shards' campaign");
}

TEST_F(MergeTest, AFolderWithoutItsManifestIsRefused) {
  const fs::path bare = Copy(2, "bare");
  fs::remove(bare / "shard.json");
  ExpectRefused(Merge({Shard(0), Shard(1), bare}, *dir_ / "m", *dir_), "bare/shard.json");
}

TEST_F(MergeTest, AFailedWriteExits3NamingTheFile) {
  for (const char* file : {"runs.csv", "summary.json", "shard.json"}) {
    // A folder where the file should go: it cannot be written.
    const fs::path out = *dir_ / ("blocked_" + std::string(file));
    fs::create_directories(out / file);
    std::ofstream(out / file / "inside") << "a folder that is not empty";
    const AppRun r = Merge({Shard(0), Shard(1), Shard(2)}, out, *dir_);
    EXPECT_EQ(r.exit_code, 3) << file << ": " << r.err;
    EXPECT_NE(r.err.find((out / file).string()), std::string::npos) << r.err;
    EXPECT_FALSE(fs::is_regular_file(out / "shard.json")) << "an incomplete folder has no manifest";
  }
  // The campaign itself, into a folder that cannot be made (a file is in the way).
  std::ofstream(*dir_ / "a_file") << "x";
  const AppRun r = Campaign(*file_, *dir_ / "a_file" / "out", "--quiet --shard 0/3", *dir_);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("a_file/out"), std::string::npos) << r.err;
}

}  // namespace
