#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <span>
#include <vector>

#include "cbfnav/estimation/camera_model.h"
#include "cbfnav/estimation/marker_detector.h"
#include "cbfnav/estimation/marker_layout.h"

namespace cbfnav::sim {

/// A robot carrying a flat marker layout: the layout and the true pose of its frame F in W.
struct MarkedRobot {
  estimation::MarkerLayout layout;
  Eigen::Isometry3d T_W_F = Eigen::Isometry3d::Identity();
};

/// What the synthetic scene looks like. Albedos are in [0, 1] of the sensor's full scale.
struct CameraRenderOptions {
  double ground_z_W_m = 0.35;    ///< ground plane, below W's surface (z-down: positive)
  double quiet_zone_m = 0.03;    ///< white margin around a layout's markers
  double plate_margin_m = 0.12;  ///< dark robot top plate around the white pad
  double white_albedo = 0.85;
  double black_albedo = 0.06;
  double plate_albedo = 0.2;
  double ground_texel_m = 0.01;  ///< ground texture resolution (a tiled 5 m patch of concrete)
  double noise_sigma_dn = 2.0;   ///< Gaussian read noise, 8-bit digital numbers
  double optics_blur_px = 0.5;   ///< lens + pixel point-spread, Gaussian sigma, px (0: none)
  std::uint64_t seed = 1;
  bool parallel = false;  ///< split rows over OpenCV's thread pool
};

/// Per-frame effects.
struct RenderEffects {
  double exposure_gain = 1.0;  ///< brightness scale (auto-exposure lag, clouds); 1 = nominal
  /// Body pose at the start of the exposure; the pose passed to Render is mid-exposure. When
  /// set, the image is blurred along the streak of the image centre between the two.
  std::optional<Eigen::Isometry3d> T_W_D_exposure_start;
};

/// The down-facing camera's view of the robots' top surfaces (the markers drawn with OpenCV's
/// own marker images, white quiet zones, dark plates) over a textured ground, by inverse
/// mapping: each pixel's ray (OpenCV's undistortion of the pixel, so the lens model is the
/// calibration's) is intersected with the planes and the textures are sampled with mipmaps.
/// Knows the truth; shares only the image and the intrinsics with the estimator.
class MarkerSceneRenderer {
 public:
  /// Throws std::invalid_argument for a layout whose markers are not flat on its z = 0 plane.
  MarkerSceneRenderer(const estimation::CameraModel& camera, std::vector<MarkedRobot> robots,
                      const CameraRenderOptions& options = {});
  ~MarkerSceneRenderer();
  MarkerSceneRenderer(MarkerSceneRenderer&&) noexcept;
  MarkerSceneRenderer& operator=(MarkerSceneRenderer&&) noexcept;

  /// 8-bit grey image at the camera's resolution seen from the true body pose T_W_D.
  cv::Mat Render(const Eigen::Isometry3d& T_W_D, const RenderEffects& effects = {});

  /// The same frame as Render's, but only the pixels in `regions` (clipped to the image; none:
  /// no pixel) are rendered, the rest are 0. Those pixels are Render's, bit for bit, read noise
  /// included, and the random stream advances as Render's does; the cost is the regions' share.
  /// A frame with a motion streak longer than 7 px is rendered whole.
  cv::Mat RenderRegions(const Eigen::Isometry3d& T_W_D, const RenderEffects& effects,
                        std::span<const cv::Rect> regions);

  /// The last Render's frame, whole: the same pose, effects and read noise, for a caller that
  /// asked for regions and then needed the rest (a tracked marker lost).
  cv::Mat RenderLastFrameWhole();

  /// True corner pixels (cv::projectPoints, distortion included) of every marker wholly in the
  /// image and in front of the camera: what an ideal detector would return.
  std::vector<estimation::MarkerDetection> VisibleMarkers(const Eigen::Isometry3d& T_W_D) const;

  const estimation::CameraModel& camera() const { return camera_; }
  const std::vector<MarkedRobot>& robots() const { return robots_; }

 private:
  struct Scene;
  void StartFrame(const Eigen::Isometry3d& T_W_D, const RenderEffects& effects);
  cv::Mat RenderPixels(std::span<const cv::Rect> regions, bool whole);

  estimation::CameraModel camera_;
  std::vector<MarkedRobot> robots_;
  CameraRenderOptions options_;
  std::unique_ptr<Scene> scene_;
};

}  // namespace cbfnav::sim
