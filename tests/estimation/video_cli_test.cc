// cbfnav-estimate --video (issue 14): a video file made of rendered frames along a descent over
// the base, read back through OpenCV's VideoCapture by the command, one JSON line per frame,
// checked against the true poses the frames were rendered from.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "cbfnav/sim/camera/marker_scene_renderer.h"
#include "test_scene.h"

namespace cbfnav::estimation {
namespace {

using testing::Config;
constexpr int kFrames = 30;

// Frame k of the descent: from 1.5 m to 0.8 m above the base array, turning and drifting.
Eigen::Isometry3d TrueBodyPose(int k) {
  const double s = k / static_cast<double>(kFrames - 1);
  return testing::BodyPoseWithCameraAt(Eigen::Vector3d(-0.1 + 0.05 * s, 0.03 * s, -1.5 + 0.7 * s),
                                       0.3 * s, testing::Deg(5.0) * s, 0.5);
}

// p_D_W: W's origin seen from the body.
Eigen::Vector3d True_p_D_W(int k) {
  const Eigen::Isometry3d T_W_D = TrueBodyPose(k);
  return -(T_W_D.linear().transpose() * T_W_D.translation());
}

std::string WriteVideo(const std::string& dir) {
  sim::MarkerSceneRenderer renderer(
      testing::DefaultCamera(),
      {{testing::BaseLayout(), Eigen::Isometry3d::Identity()}, {testing::TargetLayout(), testing::T_W_T1()}});
  const std::string path = dir + "/descent.avi";
  cv::VideoWriter writer(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30.0, cv::Size(640, 400),
                         false);
  writer.set(cv::VIDEOWRITER_PROP_QUALITY, 100);
  for (int k = 0; k < kFrames; ++k) writer.write(renderer.Render(TrueBodyPose(k)));
  return path;
}

std::vector<nlohmann::json> RunCommand(const std::string& arguments) {
  const std::string command = std::string(CBFNAV_ESTIMATE_PATH) + " " + arguments + " 2>/dev/null";
  std::vector<nlohmann::json> lines;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return lines;
  char buffer[1 << 16];
  while (fgets(buffer, sizeof buffer, pipe) != nullptr) lines.push_back(nlohmann::json::parse(buffer));
  pclose(pipe);
  return lines;
}

class VideoCli : public ::testing::TestWithParam<bool> {};

TEST_P(VideoCli, OneLinePerFrameWithTheTruePoseOrTheReasonWhyNot) {
  const std::string dir = (std::filesystem::temp_directory_path() /
                           ("cbfnav_video_test_" + std::to_string(::getpid()) + (GetParam() ? "t" : "f")))
                              .string();
  std::filesystem::create_directories(dir);
  const std::string video = WriteVideo(dir);
  const auto lines = RunCommand("--video " + video + " --camera " +
                                Config("configs/camera/d455_640x400.yaml") + " --layout " +
                                Config("configs/layouts/base_array.yaml") + " --layout " +
                                Config("configs/layouts/target_marker.yaml") +
                                (GetParam() ? " --tracking" : ""));
  std::filesystem::remove_all(dir);
  ASSERT_EQ(lines.size(), static_cast<std::size_t>(kFrames));
  int posed = 0, tracked = 0;
  for (int k = 0; k < kFrames; ++k) {
    const nlohmann::json& line = lines[k];
    EXPECT_EQ(line["frame"], k);
    EXPECT_NEAR(line["stamp_s"].get<double>(), k / 30.0, 1e-6);
    ASSERT_EQ(line["layouts"].size(), 2u);
    const nlohmann::json& base = line["layouts"][0];
    const nlohmann::json& target = line["layouts"][1];
    EXPECT_EQ(base["frame"], "W");
    // The target robot (1.1 m away) stays out of this view: no pose, and the reason.
    EXPECT_FALSE(target["valid"].get<bool>());
    EXPECT_FALSE(target["status"].get<std::string>().empty());
    tracked += line["search"] == "tracked";
    if (!base["valid"].get<bool>()) continue;
    ++posed;
    const auto p = base["p_D_W_m"];
    const Eigen::Vector3d p_D_W(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
    // MJPG at full quality: a few millimetres at 0.8-1.5 m.
    EXPECT_LT((p_D_W - True_p_D_W(k)).norm(), 0.01) << "frame " << k;
    EXPECT_GT(line["timing_us"]["detect"].get<double>(), 0.0);
  }
  EXPECT_EQ(posed, kFrames);
  if (GetParam()) {
    EXPECT_GE(tracked, kFrames / 2);  // a full-frame search every 10 frames, tracked between
  } else {
    EXPECT_EQ(tracked, 0);
  }
}

INSTANTIATE_TEST_SUITE_P(FullFrameAndTracking, VideoCli, ::testing::Bool());

}  // namespace
}  // namespace cbfnav::estimation
