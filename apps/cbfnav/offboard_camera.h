#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <opencv2/videoio.hpp>

#include "cbfnav/core/frames/relative_pose.h"
#include "cbfnav/estimation/marker_localizer.h"

namespace cbfnav::app {

/// One camera frame, localized.
struct LocalizedFrame {
  double received_wall_s = 0.0;  ///< when the frame came out of the decoder (steady clock)
  std::optional<std::uint32_t> tag;  ///< the simulator's sequence number, when the frame has one
  core::RelativePoseMeasurement measurement;  ///< stamp_s still to be set (exposure time)
  double localize_s = 0.0;  ///< detection, PnP and refinement time
};

/// The companion computer's camera: a thread reads frames from an OpenCV VideoCapture, crops the
/// calibration's image (below it a frame may carry the simulator's tag), and runs the marker
/// localizer, so the position loop never waits for a frame. A frame whose size is neither the
/// calibration's nor that plus the tag rows is counted as bad and skipped.
class OffboardCamera {
 public:
  /// Throws std::runtime_error when the source cannot be opened.
  OffboardCamera(const std::string& source, const estimation::CameraModel& camera,
                 std::vector<estimation::MarkerLayout> layouts,
                 const estimation::LocalizerOptions& options);
  ~OffboardCamera();

  /// The frames localized since the last call, oldest first.
  std::deque<LocalizedFrame> Take();

  long frames() const { return state_->frames; }
  long bad_frames() const { return state_->bad_frames; }
  /// The source ended (a file) or failed.
  bool ended() const { return state_->ended; }

 private:
  // Shared with the reader thread: a live stream that stopped leaves VideoCapture::read blocked
  // for good, and then the thread is left behind (detached) with its state, not waited for.
  struct State {
    cv::VideoCapture capture;
    estimation::CameraModel camera;
    std::unique_ptr<estimation::MarkerLocalizer> localizer;
    std::mutex mutex;
    std::deque<LocalizedFrame> ready;
    std::atomic<bool> stop{false};
    std::atomic<bool> ended{false};
    std::atomic<bool> finished{false};
    std::atomic<long> frames{0};
    std::atomic<long> bad_frames{0};
  };
  static void Run(State* state);

  std::shared_ptr<State> state_;
  std::thread thread_;
};

}  // namespace cbfnav::app
