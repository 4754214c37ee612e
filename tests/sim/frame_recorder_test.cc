// FrameRecorder's video branch (what `cbfnav fly --save-frames` writes): the frames come back from
// the file, as many and as large as written; a path that cannot be written says so.
#include <filesystem>
#include <string>
#include <unistd.h>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "cbfnav/sim/camera/frame_recorder.h"

namespace cbfnav::sim {
namespace {

namespace fs = std::filesystem;

fs::path TempPath(const std::string& name) {
  return fs::path(::testing::TempDir()) / (std::to_string(getpid()) + "_" + name);
}

TEST(FrameRecorder, AnAviHoldsEveryFrameWritten) {
  const fs::path path = TempPath("recorder.avi");
  {
    FrameRecorder recorder(path.string(), 30.0);
    for (int k = 0; k < 12; ++k) {
      cv::Mat grey(400, 640, CV_8UC1, cv::Scalar(20 * k));  // grey in, BGR in the file
      cv::circle(grey, {320, 200}, 10 + 5 * k, cv::Scalar(255), -1);
      ASSERT_TRUE(recorder.Write(grey)) << k;
    }
    EXPECT_EQ(recorder.frames_written(), 12);
  }  // closed here
  cv::VideoCapture video(path.string());
  ASSERT_TRUE(video.isOpened());
  int frames = 0;
  double last_centre = 0.0;
  for (cv::Mat frame; video.read(frame);) {
    EXPECT_EQ(frame.cols, 640);
    EXPECT_EQ(frame.rows, 400);
    EXPECT_EQ(frame.channels(), 3);
    last_centre = frame.at<cv::Vec3b>(200, 320)[0];
    ++frames;
  }
  EXPECT_EQ(frames, 12);
  EXPECT_GT(last_centre, 200.0);  // the disc drawn white is white in the file (MJPG is lossy)
  fs::remove(path);
}

TEST(FrameRecorder, AnUnwritablePathFailsEveryWrite) {
  const fs::path dir = TempPath("a_folder.avi");
  fs::create_directories(dir);  // a folder where the file should be
  FrameRecorder recorder(dir.string(), 30.0);
  EXPECT_FALSE(recorder.Write(cv::Mat(400, 640, CV_8UC3, cv::Scalar(0, 0, 0))));
  EXPECT_EQ(recorder.frames_written(), 0);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cbfnav::sim
