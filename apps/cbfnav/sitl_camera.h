#pragma once

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>

#include <Eigen/Geometry>
#include <opencv2/videoio.hpp>

#include "cbfnav/sim/camera/marker_scene_renderer.h"
#include "cbfnav/sim/mission/camera_pose_source.h"
#include "cbfnav/sim/plant/world.h"

namespace cbfnav::app {

/// The simulated camera of `cbfnav sitl`: renders the markers from the true pose of an exposure
/// on its own thread (so the vehicle's clock does not stall), appends the frame tag and writes the
/// frame to the stream. An exposure offered while the previous frame is still being rendered is
/// dropped (and counted), as a camera that cannot keep up drops frames.
class SitlCamera {
 public:
  /// Throws std::runtime_error when the sink cannot be opened.
  SitlCamera(const sim::CameraSensingParams& camera, const sim::World& world,
             const std::string& sink);
  ~SitlCamera();

  /// An exposure at the true body pose; false when it was dropped.
  bool Offer(const Eigen::Isometry3d& T_W_D, std::uint32_t sequence);

  long frames_written() const;
  long frames_dropped() const { return dropped_; }
  double render_time_s() const;

 private:
  void Run();

  std::unique_ptr<sim::MarkerSceneRenderer> renderer_;
  cv::VideoWriter writer_;
  std::thread thread_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool busy_ = false;
  bool stop_ = false;
  Eigen::Isometry3d T_W_D_ = Eigen::Isometry3d::Identity();
  std::uint32_t sequence_ = 0;
  long written_ = 0;
  long dropped_ = 0;
  double render_time_s_ = 0.0;
};

}  // namespace cbfnav::app
