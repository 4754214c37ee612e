#pragma once

#include <opencv2/core/mat.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cbfnav/frames/relative_pose.h"
#include "cbfnav/estimation/camera_model.h"
#include "cbfnav/estimation/layout_pose.h"
#include "cbfnav/estimation/marker_detector.h"
#include "cbfnav/estimation/marker_layout.h"

namespace cbfnav::estimation {

struct LocalizerOptions {
  DetectorOptions detector;
  PoseOptions pose;
};

/// Everything one camera frame gave.
struct LocalizationFrame {
  double stamp_s = 0.0;     ///< exposure time of the image
  std::string image_error;  ///< empty when the image was usable
  /// Every marker found in the layouts' dictionaries, ids outside the layouts included.
  std::vector<MarkerDetection> detections;
  std::vector<LayoutPoseEstimate> layouts;  ///< one per layout, in the localizer's order
  double detect_us = 0.0;
  /// True when the whole image was searched; false when only the regions below were (ROI
  /// tracking, TrackingLocalizer).
  bool full_frame = true;
  std::vector<SearchRegion> regions;  ///< the regions searched when not full_frame

  /// The estimate of the layout locating `frame` ("W", "T"), or nullptr.
  const LayoutPoseEstimate* Find(const std::string& frame) const;
};

/// The controller's input: the base (frame "W") and the target (frame "T") in D.
frames::RelativePoseMeasurement ToRelativePoseMeasurement(const LocalizationFrame& frame);

/// Image in, relative poses out. Holds only what a real drone has: the intrinsics, the mount and
/// the marker layouts. Per camera frame the mission calls Measure(image, stamp).
class MarkerLocalizer {
 public:
  /// Throws std::invalid_argument for an empty layout list or two layouts with one frame.
  MarkerLocalizer(CameraModel camera, std::vector<MarkerLayout> layouts,
                  const LocalizerOptions& options = {});

  /// Detection once per dictionary, then EstimateLayoutPose per layout. Never throws for a bad
  /// image: image_error and every layout's status say why there is no pose.
  LocalizationFrame Localize(const cv::Mat& image, double stamp_s = 0.0) const;
  /// The same, searching each layout only in its region (nullopt: that layout is not searched
  /// and gets PoseStatus::kNotSearched); one detection per layout, with its own dictionary.
  LocalizationFrame LocalizeInRegions(const cv::Mat& image, double stamp_s,
                                      const std::vector<std::optional<SearchRegion>>& regions) const;
  /// Localize and convert: what the controller is fed in place of the ideal sensor.
  frames::RelativePoseMeasurement Measure(const cv::Mat& image, double stamp_s) const {
    return ToRelativePoseMeasurement(Localize(image, stamp_s));
  }

  const CameraModel& camera() const { return camera_; }
  const std::vector<MarkerLayout>& layouts() const { return layouts_; }
  const LocalizerOptions& options() const { return options_; }

 private:
  /// The frame with image_error set and every layout kInvalidImage, or nullopt for a usable
  /// image of the calibrated size.
  std::optional<LocalizationFrame> RejectImage(const cv::Mat& image, double stamp_s) const;

  CameraModel camera_;
  std::vector<MarkerLayout> layouts_;
  LocalizerOptions options_;
  MarkerDetector detector_;
};

/// A BGR copy of `image` with each detection's outline and id, the corners used, and the axes
/// of every valid layout frame (x red, y green, z blue; axis_length_m long), for a person.
cv::Mat Annotate(const cv::Mat& image, const LocalizationFrame& frame, const CameraModel& camera,
                 double axis_length_m = 0.1);

}  // namespace cbfnav::estimation
