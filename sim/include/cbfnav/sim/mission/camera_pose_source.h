#pragma once

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cbfnav/estimation/camera_model.h"
#include "cbfnav/estimation/marker_layout.h"
#include "cbfnav/estimation/marker_localizer.h"
#include "cbfnav/estimation/tracking_localizer.h"
#include "cbfnav/sim/camera/marker_scene_renderer.h"
#include "cbfnav/sim/plant/world.h"
#include "cbfnav/sim/sensors/relative_pose_source.h"
#include "cbfnav/sim/sensors/sample_clock.h"

namespace cbfnav::sim {

struct CameraSensingParams {
  double rate_hz = 30.0;    ///< the paper's D455 runs at 30 FPS
  /// From the exposure to the pose reaching the controller (transfer, detection, PnP, Ceres), s.
  double latency_s = 0.05;
  /// Exposure time for motion blur, s (0: no blur).
  double exposure_s = 0.0;
  /// The camera the estimator believes in (the calibration: intrinsics and mount, p_D^C).
  estimation::CameraModel camera = estimation::CameraModel::D455Default();
  /// The camera as it really is, which the renderer images with (a calibration error is the
  /// difference); empty: exactly `camera`. Must have `camera`'s image size.
  std::optional<estimation::CameraModel> true_camera;
  estimation::MarkerLayout base_layout;    ///< frame "W"
  estimation::MarkerLayout target_layout;  ///< frame "T"
  CameraRenderOptions render;
  estimation::LocalizerOptions localizer;
  /// Region-of-interest tracking between frames (full_frame_every = 1: every frame searched
  /// whole). The rotation between frames is the gyroscope's (see CameraPoseSource::Poll).
  estimation::TrackingOptions tracking;
  /// Render only what the tracked search reads (its regions, grown by what the detector reads
  /// around them) and the whole frame only when the search needs it: the detector sees the same
  /// pixels, so the flight is the same bit for bit, at a fraction of the rendering. Frames passed
  /// to a frame observer are always whole.
  bool render_searched_only = true;

  std::string Validate() const;
};

/// The marker-based relative pose of the real drone, in simulation: the synthetic camera renders
/// what the D455 sees from the true pose, and the estimator (which gets only the image, the
/// intrinsics and the layouts) turns it into the poses of W and T in D. Each measurement is
/// stamped with its exposure time and delivered latency_s later.
class CameraPoseSource final : public RelativePoseSource {
 public:
  /// At most this many frames can be in flight (taken, not yet delivered).
  static constexpr int kCapacity = 16;

  /// Called for every frame with the image and what the estimator made of it (for --save-frames).
  using FrameObserver =
      std::function<void(const cv::Mat& image, const estimation::LocalizationFrame& frame)>;

  /// Throws std::invalid_argument for invalid params. `world` must outlive the source.
  CameraPoseSource(const CameraSensingParams& params, const World& world);
  ~CameraPoseSource() override;

  std::optional<core::RelativePoseMeasurement> Poll(double t_s, const PlantState& truth) override;
  void Reset() override;
  std::string_view name() const override { return "camera"; }
  /// A frame not sought is not looked for while it is out of view (the localizer's SetSought).
  void Seek(SoughtFrames frames) override;

  void set_frame_observer(FrameObserver observer) { observer_ = std::move(observer); }
  const estimation::MarkerLocalizer& localizer() const { return localizer_->localizer(); }

  /// Wall time spent rendering and estimating, s (for the mission's timing report).
  double render_time_s() const { return render_time_s_; }
  double estimate_time_s() const { return estimate_time_s_; }
  int frames() const { return frames_; }
  /// Frames whose search was the whole image (the rest were tracked in regions).
  int full_frames() const { return full_frames_; }
  /// Frames rendered whole (with render_searched_only, the rest only where searched).
  int whole_renders() const { return whole_renders_; }

 private:
  CameraSensingParams params_;
  const World* world_;
  std::unique_ptr<MarkerSceneRenderer> renderer_;
  std::unique_ptr<estimation::TrackingLocalizer> localizer_;
  std::optional<Eigen::Quaterniond> q_W_D_last_frame_;
  SampleClock clock_;
  std::array<core::RelativePoseMeasurement, kCapacity> in_flight_;
  int head_ = 0;
  int count_ = 0;
  std::optional<Eigen::Isometry3d> last_T_W_D_;
  double last_t_s_ = 0.0;
  FrameObserver observer_;
  double render_time_s_ = 0.0;
  double estimate_time_s_ = 0.0;
  int frames_ = 0;
  int full_frames_ = 0;
  int whole_renders_ = 0;
  std::vector<cv::Rect> render_regions_;
};

/// The true body pose T_W^D of a plant state.
Eigen::Isometry3d BodyPose(const PlantState& state);

}  // namespace cbfnav::sim
