#include "sitl_camera.h"

#include <chrono>

#include "video_stream.h"

namespace cbfnav::app {

SitlCamera::SitlCamera(const sim::CameraSensingParams& camera, const sim::World& world,
                       const std::string& sink) {
  Eigen::Isometry3d T_W_T = Eigen::Isometry3d::Identity();
  T_W_T.linear() = world.R_W_T();
  T_W_T.translation() = world.p_W_T();
  sim::CameraRenderOptions render = camera.render;
  render.ground_z_W_m = world.params().ground_depth_m;
  const estimation::CameraModel& truth = camera.true_camera.value_or(camera.camera);
  renderer_ = std::make_unique<sim::MarkerSceneRenderer>(
      truth,
      std::vector<sim::MarkedRobot>{{camera.base_layout, Eigen::Isometry3d::Identity()},
                                    {camera.target_layout, T_W_T}},
      render);
  const cv::Size size(truth.intrinsics().width_px, truth.intrinsics().height_px + kTagRows);
  writer_ = OpenVideoSink(sink, camera.rate_hz, size);
  thread_ = std::thread([this] { Run(); });
}

SitlCamera::~SitlCamera() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
  writer_.release();
}

bool SitlCamera::Offer(const Eigen::Isometry3d& T_W_D, std::uint32_t sequence) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (busy_) {
      ++dropped_;
      return false;
    }
    busy_ = true;
    T_W_D_ = T_W_D;
    sequence_ = sequence;
  }
  wake_.notify_one();
  return true;
}

long SitlCamera::frames_written() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return written_;
}

double SitlCamera::render_time_s() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return render_time_s_;
}

void SitlCamera::Run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return busy_ || stop_; });
    if (stop_) return;
    const Eigen::Isometry3d pose = T_W_D_;
    const std::uint32_t sequence = sequence_;
    lock.unlock();
    const auto start = std::chrono::steady_clock::now();
    try {
      writer_.write(AppendTag(renderer_->Render(pose), sequence));
    } catch (const std::exception&) {
      // A frame that cannot be rendered is a frame not sent.
    }
    const double spent =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    lock.lock();
    render_time_s_ += spent;
    ++written_;
    busy_ = false;
  }
}

}  // namespace cbfnav::app
