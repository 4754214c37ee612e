// `cbfnav fly` keeps its word: the built binary, its exit codes and its error messages for
// outputs it cannot write and options that cannot apply (issue 10).

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

struct FlyRun {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A folder of this test's own (ctest runs tests in parallel).
fs::path TestDir() {
  const fs::path dir = fs::path(::testing::TempDir()) /
                       ("cbfnav_fly_" +
                        std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
                        "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// setting1.yaml with its time limit cut to `max_time_s`, beside links to the camera and layout
// files it names relative to itself.
fs::path ShortSetting1(const fs::path& dir, double max_time_s) {
  const fs::path configs = fs::path(CBFNAV_SOURCE_DIR) / "configs";
  std::string text = ReadFile(configs / "setting1.yaml");
  const std::string limit = "max_time_s: 300";
  text.replace(text.find(limit), limit.size(), "max_time_s: " + std::to_string(max_time_s));
  for (const char* sub : {"camera", "layouts", "plant"}) {
    fs::create_directory_symlink(configs / sub, dir / sub);
  }
  std::ofstream(dir / "short.yaml") << text;
  return dir / "short.yaml";
}

FlyRun Fly(const std::string& arguments) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("fly_io_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string command = std::string("'") + CBFNAV_PATH + "' fly " + arguments + " > '" +
                              (dir / "out.txt").string() + "' 2> '" + (dir / "err.txt").string() +
                              "'";
  const int status = std::system(command.c_str());
  FlyRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = ReadFile(dir / "out.txt");
  run.err = ReadFile(dir / "err.txt");
  fs::remove_all(dir);
  return run;
}

const std::string kSetting1 = std::string(CBFNAV_SOURCE_DIR) + "/configs/setting1.yaml";

TEST(CbfnavFly, SaveFramesWithIdealSensingIsAClearError) {
  const fs::path dir = TestDir();
  const FlyRun run = Fly("--config " + kSetting1 + " --sensing ideal --save-frames --quiet --out " +
                         (dir / "out").string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.err, HasSubstr("--save-frames"));
  EXPECT_THAT(run.err, HasSubstr("ideal"));
  EXPECT_FALSE(fs::exists(dir / "out" / "trajectory.csv"));  // nothing was flown
}

TEST(CbfnavFly, AFailedFigureIsAWarningUnlessStrict) {
  const fs::path dir = TestDir();
  // The figure script cannot make its folder where a file of that name is in the way.
  fs::create_directories(dir / "out");
  std::ofstream(dir / "out" / "figures") << "in the way\n";
  const std::string args = "--config " + kSetting1 + " --sensing ideal --quiet --out " +
                           (dir / "out").string();
  const FlyRun lenient = Fly(args);
  EXPECT_EQ(lenient.exit_code, 0) << lenient.err;  // the landing is still a landing
  EXPECT_THAT(lenient.err, HasSubstr("warning: the figure script failed"));
  EXPECT_TRUE(fs::exists(dir / "out" / "summary.json"));
  const FlyRun strict = Fly(args + " --strict");
  EXPECT_EQ(strict.exit_code, 3);
}

TEST(CbfnavFly, TheFiguresIncludeTheProtectedCornersInTheImage) {
  const fs::path dir = TestDir();
  const FlyRun run = Fly("--config " + kSetting1 + " --sensing ideal --strict --out " +
                         (dir / "out").string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  // The image-plane figure (docs/rect_fov.md, "Figures") beside the paper's, from the
  // trajectory's corner columns.
  const std::string header = ReadFile(dir / "out" / "trajectory.csv").substr(0, 2000);
  EXPECT_THAT(header, HasSubstr(",u0_px,v0_px,u1_px,v1_px,u2_px,v2_px,u3_px,v3_px\n"));
  for (const char* figure : {"vcbf_cone.png", "barrier_values.png", "dcbf_funnel.png",
                             "adaptive_tracking.png", "top_view.png", "image_plane.png"}) {
    const fs::path path = dir / "out" / "figures" / figure;
    EXPECT_THAT(run.out, HasSubstr(path.string())) << figure;
    ASSERT_TRUE(fs::exists(path)) << figure;
    EXPECT_GT(fs::file_size(path), 10000u) << figure;
  }
}

TEST(CbfnavFly, AMissionThatDoesNotLandExitsOne) {
  const fs::path dir = TestDir();
  const FlyRun run = Fly("--config " + ShortSetting1(dir, 3.0).string() +
                         " --sensing ideal --no-plots --out " + (dir / "out").string());
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.out, HasSubstr("outcome: timeout"));
}

TEST(CbfnavFly, TheCommandLineNamesTheBarriers) {
  const fs::path dir = TestDir();
  // The DCBF in both roles: a plane 1.75 m below the base's origin seen from the drone.
  const FlyRun run = Fly("--config " + ShortSetting1(dir, 1.0).string() +
                         " --sensing ideal --no-plots --quiet --ascending-barrier descending"
                         " --out " + (dir / "out").string());
  EXPECT_EQ(run.exit_code, 1) << run.err;  // 1 s: a timeout
  const std::string summary = ReadFile(dir / "out" / "summary.json");
  EXPECT_THAT(summary, HasSubstr("\"ascending\": \"descending\""));
  EXPECT_THAT(summary, HasSubstr("\"descending\": \"descending\""));
  const FlyRun unknown = Fly("--config " + kSetting1 + " --descending-barrier cone --quiet");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_THAT(unknown.err, HasSubstr("--descending-barrier"));
  EXPECT_THAT(unknown.err, HasSubstr("visual_locking"));
}

TEST(CbfnavFly, AVideoThatCannotBeWrittenIsAnErrorNotAWroteLine) {
  const fs::path dir = TestDir();
  fs::create_directories(dir / "out" / "camera.avi");  // a folder where the video should go
  const FlyRun run = Fly("--config " + ShortSetting1(dir, 1.0).string() +
                         " --sensing camera --save-frames --no-plots --out " +
                         (dir / "out").string());
  EXPECT_EQ(run.exit_code, 3);
  EXPECT_THAT(run.err, HasSubstr("camera.avi"));
  EXPECT_THAT(run.out, ::testing::Not(HasSubstr("camera.avi")));
}

TEST(CbfnavFly, SavedFramesAreAVideoOfTheFlight) {
  const fs::path dir = TestDir();
  const FlyRun run = Fly("--config " + ShortSetting1(dir, 1.0).string() +
                         " --sensing camera --save-frames --no-plots --out " +
                         (dir / "out").string());
  EXPECT_EQ(run.exit_code, 1);  // 1 s is no mission, but a video
  EXPECT_THAT(run.out, HasSubstr("camera.avi"));
  EXPECT_GT(fs::file_size(dir / "out" / "camera.avi"), 10000u);
}

}  // namespace
