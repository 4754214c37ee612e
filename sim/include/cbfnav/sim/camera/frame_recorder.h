#pragma once

#include <memory>
#include <opencv2/core/mat.hpp>
#include <string>

namespace cbfnav::sim {

/// Writes camera frames for people to look at: a PNG sequence when `path` holds one integer
/// pattern and ends in .png (e.g. "out/frame_%05d.png"), else a video (MJPG; .avi) at `fps`.
class FrameRecorder {
 public:
  FrameRecorder(std::string path, double fps = 30.0);
  ~FrameRecorder();

  /// Appends one frame (grey or BGR, all frames the same size). False when writing failed.
  bool Write(const cv::Mat& frame);
  int frames_written() const { return frames_; }

 private:
  struct Video;
  std::string path_;
  double fps_;
  int frames_ = 0;
  std::unique_ptr<Video> video_;
};

}  // namespace cbfnav::sim
