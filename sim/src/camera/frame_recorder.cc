#include "cbfnav/sim/camera/frame_recorder.h"

#include <cctype>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <vector>

namespace cbfnav::sim {
namespace {

// "name_%05d.png": exactly one conversion, an integer one, so snprintf is safe.
bool IsPngPattern(const std::string& path) {
  const std::size_t percent = path.find('%');
  if (percent == std::string::npos || path.find('%', percent + 1) != std::string::npos) {
    return false;
  }
  std::size_t i = percent + 1;
  while (i < path.size() && std::isdigit(static_cast<unsigned char>(path[i]))) ++i;
  return i < path.size() && path[i] == 'd' && path.size() > 4 &&
         path.compare(path.size() - 4, 4, ".png") == 0;
}

}  // namespace

struct FrameRecorder::Video {
  cv::VideoWriter writer;
};

FrameRecorder::FrameRecorder(std::string path, double fps) : path_(std::move(path)), fps_(fps) {}
FrameRecorder::~FrameRecorder() = default;

bool FrameRecorder::Write(const cv::Mat& frame) {
  if (frame.empty()) return false;
  if (IsPngPattern(path_)) {
    std::vector<char> name(path_.size() + 32);
    std::snprintf(name.data(), name.size(), path_.c_str(), frames_);
    if (!cv::imwrite(name.data(), frame)) return false;
    ++frames_;
    return true;
  }
  cv::Mat bgr = frame;
  if (frame.channels() == 1) cv::cvtColor(frame, bgr, cv::COLOR_GRAY2BGR);
  if (!video_) {
    video_ = std::make_unique<Video>();
    video_->writer.open(path_, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps_, bgr.size(), true);
  }
  if (!video_->writer.isOpened()) return false;
  video_->writer.write(bgr);
  ++frames_;
  return true;
}

}  // namespace cbfnav::sim
