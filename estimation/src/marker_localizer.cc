#include "cbfnav/estimation/marker_localizer.h"

#include <algorithm>
#include <chrono>
#include <set>
#include <stdexcept>

namespace cbfnav::estimation {
namespace {

double MicrosecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace

const LayoutPoseEstimate* LocalizationFrame::Find(const std::string& frame) const {
  for (const LayoutPoseEstimate& e : layouts) {
    if (e.frame == frame) return &e;
  }
  return nullptr;
}

frames::RelativePoseMeasurement ToRelativePoseMeasurement(const LocalizationFrame& frame) {
  frames::RelativePoseMeasurement m;
  m.stamp_s = frame.stamp_s;
  if (const LayoutPoseEstimate* base = frame.Find("W")) m.base = base->ToFramePose();
  if (const LayoutPoseEstimate* target = frame.Find("T")) m.target = target->ToFramePose();
  return m;
}

MarkerLocalizer::MarkerLocalizer(CameraModel camera, std::vector<MarkerLayout> layouts,
                                 const LocalizerOptions& options)
    : camera_(std::move(camera)),
      layouts_(std::move(layouts)),
      options_(options),
      detector_(options.detector) {
  if (layouts_.empty()) throw std::invalid_argument("MarkerLocalizer: no marker layout given");
  std::set<std::string> frames;
  for (const MarkerLayout& layout : layouts_) {
    if (!frames.insert(layout.frame).second) {
      throw std::invalid_argument("MarkerLocalizer: two layouts locate frame '" + layout.frame +
                                  "'");
    }
    if (!IsKnownDictionary(layout.dictionary)) {
      throw std::invalid_argument("MarkerLocalizer: layout '" + layout.name +
                                  "' has unknown dictionary '" + layout.dictionary + "'");
    }
  }
}

std::optional<LocalizationFrame> MarkerLocalizer::RejectImage(const cv::Mat& image,
                                                              double stamp_s) const {
  LocalizationFrame frame;
  frame.stamp_s = stamp_s;
  frame.image_error = CheckImage(image);
  const CameraIntrinsics& k = camera_.intrinsics();
  if (frame.image_error.empty() && (image.cols != k.width_px || image.rows != k.height_px)) {
    frame.image_error = "image is " + std::to_string(image.cols) + "x" +
                        std::to_string(image.rows) + " px but the camera is calibrated for " +
                        std::to_string(k.width_px) + "x" + std::to_string(k.height_px);
  }
  if (frame.image_error.empty()) return std::nullopt;
  for (const MarkerLayout& layout : layouts_) {
    LayoutPoseEstimate e;
    e.layout = layout.name;
    e.frame = layout.frame;
    e.status = PoseStatus::kInvalidImage;
    frame.layouts.push_back(e);
  }
  return frame;
}

LocalizationFrame MarkerLocalizer::Localize(const cv::Mat& image, double stamp_s) const {
  if (auto rejected = RejectImage(image, stamp_s)) return *rejected;
  LocalizationFrame frame;
  frame.stamp_s = stamp_s;
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::string> dictionaries;
  for (const MarkerLayout& layout : layouts_) {
    if (std::find(dictionaries.begin(), dictionaries.end(), layout.dictionary) ==
        dictionaries.end()) {
      dictionaries.push_back(layout.dictionary);
    }
  }
  frame.detections = detector_.Detect(image, dictionaries);
  frame.detect_us = MicrosecondsSince(start);
  for (const MarkerLayout& layout : layouts_) {
    frame.layouts.push_back(EstimateLayoutPose(frame.detections, layout, camera_, options_.pose));
  }
  return frame;
}

LocalizationFrame MarkerLocalizer::LocalizeInRegions(
    const cv::Mat& image, double stamp_s,
    const std::vector<std::optional<SearchRegion>>& regions) const {
  if (regions.size() != layouts_.size()) {
    throw std::invalid_argument("MarkerLocalizer::LocalizeInRegions: " +
                                std::to_string(regions.size()) + " regions for " +
                                std::to_string(layouts_.size()) + " layouts");
  }
  if (auto rejected = RejectImage(image, stamp_s)) return *rejected;
  LocalizationFrame frame;
  frame.stamp_s = stamp_s;
  frame.full_frame = false;
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < layouts_.size(); ++i) {
    if (!regions[i]) continue;
    frame.regions.push_back(*regions[i]);
    for (MarkerDetection& d : detector_.DetectInRegion(image, layouts_[i].dictionary, *regions[i])) {
      frame.detections.push_back(std::move(d));
    }
  }
  frame.detect_us = MicrosecondsSince(start);
  for (std::size_t i = 0; i < layouts_.size(); ++i) {
    if (regions[i]) {
      frame.layouts.push_back(
          EstimateLayoutPose(frame.detections, layouts_[i], camera_, options_.pose));
      continue;
    }
    LayoutPoseEstimate e;
    e.layout = layouts_[i].name;
    e.frame = layouts_[i].frame;
    e.status = PoseStatus::kNotSearched;
    frame.layouts.push_back(e);
  }
  return frame;
}

}  // namespace cbfnav::estimation
