#include "offboard_camera.h"

#include <chrono>
#include <thread>

#include <opencv2/imgproc.hpp>

#include "video_stream.h"

namespace cbfnav::app {
namespace {

double WallNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

OffboardCamera::OffboardCamera(const std::string& source, const estimation::CameraModel& camera,
                               std::vector<estimation::MarkerLayout> layouts,
                               const estimation::LocalizerOptions& options)
    : state_(std::make_shared<State>()) {
  state_->capture = OpenVideoSource(source);
  state_->camera = camera;
  state_->localizer =
      std::make_unique<estimation::MarkerLocalizer>(camera, std::move(layouts), options);
  thread_ = std::thread([state = state_] { Run(state.get()); });
}

OffboardCamera::~OffboardCamera() {
  state_->stop = true;
  for (int i = 0; i < 50 && !state_->finished; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (state_->finished) {
    thread_.join();
  } else {
    thread_.detach();  // blocked in read() on a silent stream; it holds its own state
  }
}

std::deque<LocalizedFrame> OffboardCamera::Take() {
  std::lock_guard<std::mutex> lock(state_->mutex);
  std::deque<LocalizedFrame> out;
  out.swap(state_->ready);
  return out;
}

void OffboardCamera::Run(State* s) {
  const int width = s->camera.intrinsics().width_px;
  const int height = s->camera.intrinsics().height_px;
  cv::Mat frame, grey;
  while (!s->stop) {
    if (!s->capture.read(frame) || frame.empty()) {
      if (!s->stop) s->ended = true;  // a file ended or a device failed: no more frames
      break;
    }
    LocalizedFrame out;
    out.received_wall_s = WallNow();
    if (frame.channels() == 3) {
      cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
    } else {
      grey = frame;
    }
    if (grey.cols != width || (grey.rows != height && grey.rows != height + kTagRows)) {
      ++s->bad_frames;
      continue;
    }
    if (grey.rows == height + kTagRows) out.tag = ReadTag(grey);
    const auto start = std::chrono::steady_clock::now();
    out.measurement = estimation::ToRelativePoseMeasurement(
        s->localizer->Localize(grey.rowRange(0, height).clone(), 0.0));
    out.localize_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ++s->frames;
    std::lock_guard<std::mutex> lock(s->mutex);
    s->ready.push_back(std::move(out));
    if (s->ready.size() > 64) s->ready.pop_front();  // the position loop stalled: keep the newest
  }
  s->finished = true;
}

}  // namespace cbfnav::app
