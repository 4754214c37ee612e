// The only file that calls OpenCV's ArUco module (its API changed in OpenCV 4.7: ArucoDetector,
// generateImageMarker). Porting is this file.

#include "cbfnav/estimation/marker_detector.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <mutex>
#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>
#include <utility>

namespace cbfnav::estimation {
namespace {

const std::map<std::string, cv::aruco::PREDEFINED_DICTIONARY_NAME>& DictionaryNames() {
  using namespace cv::aruco;
  static const std::map<std::string, PREDEFINED_DICTIONARY_NAME> kNames{
      {"DICT_4X4_50", DICT_4X4_50},
      {"DICT_4X4_100", DICT_4X4_100},
      {"DICT_4X4_250", DICT_4X4_250},
      {"DICT_4X4_1000", DICT_4X4_1000},
      {"DICT_5X5_50", DICT_5X5_50},
      {"DICT_5X5_100", DICT_5X5_100},
      {"DICT_5X5_250", DICT_5X5_250},
      {"DICT_5X5_1000", DICT_5X5_1000},
      {"DICT_6X6_50", DICT_6X6_50},
      {"DICT_6X6_100", DICT_6X6_100},
      {"DICT_6X6_250", DICT_6X6_250},
      {"DICT_6X6_1000", DICT_6X6_1000},
      {"DICT_7X7_50", DICT_7X7_50},
      {"DICT_7X7_100", DICT_7X7_100},
      {"DICT_7X7_250", DICT_7X7_250},
      {"DICT_7X7_1000", DICT_7X7_1000},
      {"DICT_ARUCO_ORIGINAL", DICT_ARUCO_ORIGINAL},
      {"DICT_APRILTAG_16h5", DICT_APRILTAG_16h5},
      {"DICT_APRILTAG_25h9", DICT_APRILTAG_25h9},
      {"DICT_APRILTAG_36h10", DICT_APRILTAG_36h10},
      {"DICT_APRILTAG_36h11", DICT_APRILTAG_36h11}};
  return kNames;
}

// Dictionaries are immutable once built; one shared instance per name.
cv::Ptr<cv::aruco::Dictionary> Dictionary(const std::string& name) {
  static std::mutex mutex;
  static std::map<std::string, cv::Ptr<cv::aruco::Dictionary>> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  const auto known = DictionaryNames().find(name);
  if (known == DictionaryNames().end()) {
    throw std::invalid_argument("unknown ArUco dictionary '" + name + "'");
  }
  return cache.emplace(name, cv::aruco::getPredefinedDictionary(known->second)).first->second;
}

int RefinementMethod(CornerRefinement refinement) {
  switch (refinement) {
    case CornerRefinement::kNone:
      return cv::aruco::CORNER_REFINE_NONE;
    case CornerRefinement::kSubpix:
      return cv::aruco::CORNER_REFINE_SUBPIX;
    case CornerRefinement::kContour:
      return cv::aruco::CORNER_REFINE_CONTOUR;
    case CornerRefinement::kAprilTag:
      return cv::aruco::CORNER_REFINE_APRILTAG;
    case CornerRefinement::kAdaptiveSubpix:
      return cv::aruco::CORNER_REFINE_NONE;
    case CornerRefinement::kEdgeFit:
      return cv::aruco::CORNER_REFINE_NONE;
  }
  return cv::aruco::CORNER_REFINE_NONE;
}

// Smallest side of the detected quadrilateral, px.
double MinSidePx(const std::vector<cv::Point2f>& quad) {
  double side = 1e30;
  for (int k = 0; k < 4; ++k) side = std::min(side, cv::norm(quad[k] - quad[(k + 1) % 4]));
  return side;
}

// True when the quad grown outward by `margin_px` around its centre stays inside the image.
bool QuietZoneInImage(const std::vector<cv::Point2f>& quad, double margin_px, cv::Size size) {
  const cv::Point2f centre = 0.25f * (quad[0] + quad[1] + quad[2] + quad[3]);
  for (const cv::Point2f& p : quad) {
    const cv::Point2f out = p - centre;
    const double n = cv::norm(out);
    // The corner of a square lies sqrt(2) times further out than its edge midpoints.
    const cv::Point2f grown = p + out * static_cast<float>(margin_px * std::sqrt(2.0) / n);
    if (grown.x < 0.0f || grown.y < 0.0f || grown.x > size.width - 1.0f ||
        grown.y > size.height - 1.0f) {
      return false;
    }
  }
  return true;
}

float Bilinear(const cv::Mat& grey, float x, float y) {
  const int x0 = std::clamp(static_cast<int>(std::floor(x)), 0, grey.cols - 2);
  const int y0 = std::clamp(static_cast<int>(std::floor(y)), 0, grey.rows - 2);
  const float fx = std::clamp(x - x0, 0.0f, 1.0f), fy = std::clamp(y - y0, 0.0f, 1.0f);
  const uchar* r0 = grey.ptr<uchar>(y0);
  const uchar* r1 = grey.ptr<uchar>(y0 + 1);
  const float top = r0[x0] + fx * (r0[x0 + 1] - r0[x0]);
  const float bottom = r1[x0] + fx * (r1[x0 + 1] - r1[x0]);
  return top + fy * (bottom - top);
}

// Sub-pixel corners from the four sides' edges. Each side is sampled away from its ends; at
// each sample the intensity profile along the outward normal (inside: the black border,
// outside: the white quiet zone, both a cell wide) is searched for the crossing of the level
// midway between the side's black and white levels. A line is fitted per side (total least
// squares) and neighbouring lines are intersected. Returns false (corners unchanged) when a
// side has too few edge points.
bool RefineCornersByEdges(const cv::Mat& grey, double cell_px, std::vector<cv::Point2f>* quad) {
  const std::vector<cv::Point2f> q = *quad;
  const cv::Point2f centre = 0.25f * (q[0] + q[1] + q[2] + q[3]);
  const float reach = static_cast<float>(std::clamp(0.8 * cell_px, 1.5, 6.0));
  constexpr float kStep = 0.25f;
  const int n_steps = static_cast<int>(2.0f * reach / kStep) + 1;
  std::array<cv::Vec4f, 4> lines;  // (vx, vy, x0, y0)
  for (int k = 0; k < 4; ++k) {
    const cv::Point2f a = q[k], b = q[(k + 1) % 4];
    const float length = static_cast<float>(cv::norm(b - a));
    if (length < 6.0f) return false;
    const cv::Point2f t = (b - a) / length;
    cv::Point2f n(-t.y, t.x);
    if ((0.5f * (a + b) - centre).dot(n) < 0.0f) n = -n;  // outward
    // Keep clear of the rounded tips: a margin of the blur reach at each end.
    const float margin = std::max(reach + 1.0f, 0.12f * length);
    const int samples = std::clamp(static_cast<int>((length - 2.0f * margin) / 1.0f), 0, 40);
    if (samples < 3) return false;
    std::vector<std::vector<float>> profiles(samples, std::vector<float>(n_steps));
    std::vector<cv::Point2f> bases(samples);
    float black = 255.0f, white = 0.0f;
    std::vector<float> lows, highs;
    for (int i = 0; i < samples; ++i) {
      const float s = margin + (length - 2.0f * margin) * (i + 0.5f) / samples;
      bases[i] = a + s * t;
      float lo = 255.0f, hi = 0.0f;
      for (int j = 0; j < n_steps; ++j) {
        const cv::Point2f p = bases[i] + (-reach + j * kStep) * n;
        profiles[i][j] = Bilinear(grey, p.x, p.y);
        lo = std::min(lo, profiles[i][j]);
        hi = std::max(hi, profiles[i][j]);
      }
      lows.push_back(lo);
      highs.push_back(hi);
    }
    std::nth_element(lows.begin(), lows.begin() + lows.size() / 2, lows.end());
    std::nth_element(highs.begin(), highs.begin() + highs.size() / 2, highs.end());
    black = lows[lows.size() / 2];
    white = highs[highs.size() / 2];
    if (white - black < 20.0f) return false;
    const float mid = 0.5f * (black + white);
    std::vector<cv::Point2f> edge;
    for (int i = 0; i < samples; ++i) {
      // First crossing from the inside (dark) outward: the marker's own edge.
      for (int j = 0; j + 1 < n_steps; ++j) {
        const float p0 = profiles[i][j], p1 = profiles[i][j + 1];
        if (p0 < mid && p1 >= mid) {
          const float d = -reach + (j + (mid - p0) / (p1 - p0)) * kStep;
          edge.push_back(bases[i] + d * n);
          break;
        }
      }
    }
    if (edge.size() < 3) return false;
    cv::fitLine(edge, lines[k], cv::DIST_L2, 0, 0.01, 0.01);
  }
  for (int k = 0; k < 4; ++k) {
    // Corner k joins side k-1 (q[k-1] -> q[k]) and side k (q[k] -> q[k+1]).
    const cv::Vec4f& l1 = lines[(k + 3) % 4];
    const cv::Vec4f& l2 = lines[k];
    const float det = l1[0] * l2[1] - l1[1] * l2[0];
    if (std::abs(det) < 1e-3f) return false;
    const float dx = l2[2] - l1[2], dy = l2[3] - l1[3];
    const float s = (dx * l2[1] - dy * l2[0]) / det;
    const cv::Point2f corner(l1[2] + s * l1[0], l1[3] + s * l1[1]);
    if (cv::norm(corner - q[k]) > 3.0) return false;  // not the same corner: keep ArUco's
    (*quad)[k] = corner;
  }
  return true;
}

}  // namespace

struct MarkerDetector::Impl {
  cv::Ptr<cv::aruco::DetectorParameters> parameters;
};

bool IsKnownDictionary(const std::string& name) { return DictionaryNames().count(name) > 0; }

int DictionarySize(const std::string& name) {
  return IsKnownDictionary(name) ? Dictionary(name)->bytesList.rows : 0;
}

int MarkerCellsWithBorder(const std::string& dictionary) {
  return Dictionary(dictionary)->markerSize + 2;
}

cv::Mat DrawMarkerImage(const std::string& dictionary, int id, int side_px) {
  cv::Mat image;
  Dictionary(dictionary)->drawMarker(id, side_px, image, 1);
  return image;
}

std::string CheckImage(const cv::Mat& image) {
  if (image.empty()) return "empty image";
  if (image.depth() != CV_8U) {
    return "image of OpenCV depth " + std::to_string(image.depth()) + ": expected 8-bit (CV_8U)";
  }
  if (image.channels() != 1 && image.channels() != 3) {
    return "image with " + std::to_string(image.channels()) +
           " channels: expected 1 (grey) or 3 (BGR)";
  }
  if (image.dims != 2) return "image with " + std::to_string(image.dims) + " dimensions";
  return "";
}

MarkerDetector::MarkerDetector(const DetectorOptions& options)
    : options_(options), impl_(std::make_unique<Impl>()) {
  impl_->parameters = cv::aruco::DetectorParameters::create();
  impl_->parameters->cornerRefinementMethod = RefinementMethod(options.corner_refinement);
  impl_->parameters->cornerRefinementWinSize = options.subpix_window_px;
  impl_->parameters->minMarkerPerimeterRate = options.min_marker_perimeter_rate;
  impl_->parameters->useAruco3Detection = options.use_aruco3;
  impl_->parameters->minMarkerLengthRatioOriginalImg =
      static_cast<float>(options.aruco3_min_marker_ratio);
  impl_->parameters->adaptiveThreshWinSizeMin = options.threshold_window_min_px;
  impl_->parameters->adaptiveThreshWinSizeMax = options.threshold_window_max_px;
  impl_->parameters->adaptiveThreshWinSizeStep = options.threshold_window_step_px;
}

MarkerDetector::~MarkerDetector() = default;
MarkerDetector::MarkerDetector(MarkerDetector&&) noexcept = default;
MarkerDetector& MarkerDetector::operator=(MarkerDetector&&) noexcept = default;

std::vector<MarkerDetection> MarkerDetector::Detect(const cv::Mat& image,
                                                    const std::string& dictionary) const {
  if (!CheckImage(image).empty()) return {};
  cv::Mat grey = image;
  if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);

  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  cv::aruco::detectMarkers(grey, Dictionary(dictionary), corners, ids, impl_->parameters);

  const int cells = Dictionary(dictionary)->markerSize + 2;
  std::vector<MarkerDetection> detections;
  detections.reserve(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const double cell_px = MinSidePx(corners[i]) / cells;
    if (!QuietZoneInImage(corners[i], options_.border_margin_cells * cell_px, grey.size())) {
      continue;
    }
    if (options_.corner_refinement == CornerRefinement::kAdaptiveSubpix) {
      const int half_window =
          std::clamp(static_cast<int>(options_.adaptive_window_cells * cell_px), 2, 20);
      const int dead = std::min(options_.adaptive_dead_zone_px, half_window - 2);
      cv::cornerSubPix(
          grey, corners[i], cv::Size(half_window, half_window),
          dead > 0 ? cv::Size(dead, dead) : cv::Size(-1, -1),
          cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.005));
    }
    if (options_.corner_refinement == CornerRefinement::kEdgeFit) {
      RefineCornersByEdges(grey, cell_px, &corners[i]);
    }
    MarkerDetection d;
    d.dictionary = dictionary;
    d.id = ids[i];
    for (int k = 0; k < 4; ++k) d.corners_px[k] = {corners[i][k].x, corners[i][k].y};
    detections.push_back(d);
  }
  return detections;
}

}  // namespace cbfnav::estimation
