// The only file that calls OpenCV's ArUco module (its API changed in OpenCV 4.7: ArucoDetector,
// generateImageMarker). Porting is this file.

#include "cbfnav/estimation/marker_detector.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <mutex>
#include <optional>
#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>
#include <utility>

#include "corner_edge_fit.h"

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

// True when the quad grown outward by `margin_px` around its centre stays inside `bounds`.
bool QuietZoneInside(const std::vector<cv::Point2f>& quad, double margin_px, const cv::Rect& bounds) {
  const cv::Point2f centre = 0.25f * (quad[0] + quad[1] + quad[2] + quad[3]);
  for (const cv::Point2f& p : quad) {
    const cv::Point2f out = p - centre;
    const double n = cv::norm(out);
    // The corner of a square lies sqrt(2) times further out than its edge midpoints.
    const cv::Point2f grown = p + out * static_cast<float>(margin_px * std::sqrt(2.0) / n);
    if (grown.x < bounds.x || grown.y < bounds.y || grown.x > bounds.x + bounds.width - 1.0f ||
        grown.y > bounds.y + bounds.height - 1.0f) {
      return false;
    }
  }
  return true;
}

// Twice the signed area of a quad; positive when its corners run clockwise on screen (y down),
// as ArUco's TL, TR, BR, BL do.
double SignedArea2(const std::vector<cv::Point2f>& q) {
  double a = 0.0;
  for (int k = 0; k < 4; ++k) a += q[k].x * q[(k + 1) % 4].y - q[(k + 1) % 4].x * q[k].y;
  return a;
}

constexpr int kMaxCells = 12 * 12;  // 7x7 codes plus the border fit with room

// Otsu's split of the cell means: the level between the two classes of the largest
// between-class variance.
float OtsuLevel(std::array<float, kMaxCells> v, int n) {
  std::sort(v.begin(), v.begin() + n);
  double total = 0.0;
  for (int i = 0; i < n; ++i) total += v[i];
  double below = 0.0, best = -1.0;
  float level = 0.5f * (v[0] + v[n - 1]);
  for (int k = 1; k < n; ++k) {
    below += v[k - 1];
    const double m0 = below / k, m1 = (total - below) / (n - k);
    const double between = static_cast<double>(k) * (n - k) * (m0 - m1) * (m0 - m1);
    if (between > best) {
      best = between;
      level = 0.5f * (v[k - 1] + v[k]);
    }
  }
  return level;
}

// The id of the marker of `dictionary` that the candidate quad shows, with the quad turned into
// the dictionary's corner order (TL, TR, BR, BL as printed); nullopt for no marker. The mean of
// each cell's inner part is sampled through the quad's homography, the cells are split into
// black and white by Otsu's level, the border must be black (OpenCV's default tolerance: 35 % of
// the code's bit count may be white) and the code is identified with OpenCV's error correction
// (its default rate, 0.6).
std::optional<int> DecodeQuad(const cv::Mat& grey, const cv::aruco::Dictionary& dictionary,
                              std::vector<cv::Point2f>* quad) {
  if (SignedArea2(*quad) < 0.0) std::swap((*quad)[1], (*quad)[3]);
  const int bits = dictionary.markerSize, cells = bits + 2;
  const std::vector<cv::Point2f> canonical = {
      {0.0f, 0.0f}, {float(cells), 0.0f}, {float(cells), float(cells)}, {0.0f, float(cells)}};
  const cv::Matx33d H = cv::getPerspectiveTransform(canonical, *quad);
  std::array<float, kMaxCells> mean;
  constexpr float kOffsets[3] = {-0.22f, 0.0f, 0.22f};  // inner part of a cell, in cells
  for (int r = 0; r < cells; ++r) {
    for (int c = 0; c < cells; ++c) {
      float sum = 0.0f;
      for (float dy : kOffsets) {
        for (float dx : kOffsets) {
          const cv::Vec3d p = H * cv::Vec3d(c + 0.5 + dx, r + 0.5 + dy, 1.0);
          sum += internal::BilinearAt(grey, static_cast<float>(p[0] / p[2]),
                                      static_cast<float>(p[1] / p[2]));
        }
      }
      mean[r * cells + c] = sum / 9.0f;
    }
  }
  const int n = cells * cells;
  const auto [lo, hi] = std::minmax_element(mean.begin(), mean.begin() + n);
  if (*hi - *lo < 20.0f) return std::nullopt;  // no contrast: not a marker
  const float level = OtsuLevel(mean, n);
  int white_border = 0;
  for (int r = 0; r < cells; ++r) {
    for (int c = 0; c < cells; ++c) {
      const bool border = r == 0 || c == 0 || r == cells - 1 || c == cells - 1;
      if (border && mean[r * cells + c] > level) ++white_border;
    }
  }
  if (white_border > static_cast<int>(0.35 * bits * bits)) return std::nullopt;
  cv::Mat code(bits, bits, CV_8UC1);
  for (int r = 0; r < bits; ++r) {
    for (int c = 0; c < bits; ++c) code.at<uchar>(r, c) = mean[(r + 1) * cells + c + 1] > level;
  }
  int id = -1, rotation = 0;
  if (!dictionary.identify(code, id, rotation, 0.6)) return std::nullopt;
  std::rotate(quad->begin(), quad->begin() + (4 - rotation) % 4, quad->end());
  return id;
}

// Of candidates of one dictionary with the same id and nearly the same centre (the outer and
// the inner outline of one marker's border), the larger.
void DropInnerDuplicates(std::vector<std::vector<cv::Point2f>>* corners, std::vector<int>* ids) {
  std::vector<bool> drop(ids->size(), false);
  for (std::size_t i = 0; i < ids->size(); ++i) {
    for (std::size_t j = i + 1; j < ids->size(); ++j) {
      if ((*ids)[i] != (*ids)[j]) continue;
      const auto& a = (*corners)[i];
      const auto& b = (*corners)[j];
      const cv::Point2f ca = 0.25f * (a[0] + a[1] + a[2] + a[3]);
      const cv::Point2f cb = 0.25f * (b[0] + b[1] + b[2] + b[3]);
      if (cv::norm(ca - cb) > 0.25 * std::min(MinSidePx(a), MinSidePx(b))) continue;
      drop[std::abs(SignedArea2(a)) < std::abs(SignedArea2(b)) ? i : j] = true;
    }
  }
  std::size_t kept = 0;
  for (std::size_t i = 0; i < ids->size(); ++i) {
    if (drop[i]) continue;
    (*corners)[kept] = (*corners)[i];
    (*ids)[kept++] = (*ids)[i];
  }
  corners->resize(kept);
  ids->resize(kept);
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
  return Detect(image, std::vector<std::string>{dictionary});
}

std::vector<MarkerDetection> MarkerDetector::Detect(
    const cv::Mat& image, const std::vector<std::string>& dictionaries) const {
  if (!CheckImage(image).empty() || dictionaries.empty()) return {};
  cv::Mat grey = image;
  if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  return DetectIn(grey, cv::Rect(0, 0, grey.cols, grey.rows), dictionaries, *impl_->parameters);
}

std::vector<MarkerDetection> MarkerDetector::DetectInRegion(const cv::Mat& image,
                                                            const std::string& dictionary,
                                                            const SearchRegion& search) const {
  if (!CheckImage(image).empty()) return {};
  cv::Mat grey = image;
  if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  const cv::Rect region(search.x_px, search.y_px, search.width_px, search.height_px);
  const cv::Rect clipped = region & cv::Rect(0, 0, grey.cols, grey.rows);
  if (clipped.width < 8 || clipped.height < 8) return {};
  cv::aruco::DetectorParameters parameters = *impl_->parameters;
  // The smallest perimeter looked for, as OpenCV's rate of the searched image's larger side.
  const double longer = std::max(clipped.width, clipped.height);
  parameters.minMarkerPerimeterRate =
      std::clamp(4.0 * search.min_side_px / longer, 0.01, parameters.maxMarkerPerimeterRate);
  if (search.threshold_window_px > 0) {
    const int window = search.threshold_window_px | 1;  // odd
    parameters.adaptiveThreshWinSizeMin = parameters.adaptiveThreshWinSizeMax = window;
  }
  return DetectIn(grey, clipped, {dictionary}, parameters);
}

// ArUco's candidate search runs once, with the first dictionary; the candidates it rejects are
// decoded with each further dictionary (threshold and contours are most of the cost, and they
// do not depend on the dictionary). Corners outside `region` or whose quiet zone leaves it are
// dropped; the rest are refined and returned in full-image pixels.
std::vector<MarkerDetection> MarkerDetector::DetectIn(
    const cv::Mat& grey, const cv::Rect& region, const std::vector<std::string>& dictionaries,
    const cv::aruco::DetectorParameters& parameters) const {
  const cv::Mat view = grey(region);
  const auto shared_parameters = cv::makePtr<cv::aruco::DetectorParameters>(parameters);
  std::vector<std::vector<std::vector<cv::Point2f>>> corners(dictionaries.size());
  std::vector<std::vector<int>> ids(dictionaries.size());
  std::vector<std::vector<cv::Point2f>> rejected;
  // OpenCV's own refinements (SUBPIX, CONTOUR, APRILTAG) run inside detectMarkers: then, and
  // when told not to share, each dictionary gets its own search.
  const bool own_refinement = options_.corner_refinement == CornerRefinement::kNone ||
                              options_.corner_refinement == CornerRefinement::kEdgeFit ||
                              options_.corner_refinement == CornerRefinement::kAdaptiveSubpix;
  const bool share = options_.share_candidates && own_refinement && dictionaries.size() > 1;
  for (std::size_t k = 0; k < (share ? 1 : dictionaries.size()); ++k) {
    cv::aruco::detectMarkers(view, Dictionary(dictionaries[k]), corners[k], ids[k],
                             shared_parameters, rejected);
  }
  for (std::size_t k = 1; share && k < dictionaries.size(); ++k) {
    const cv::Ptr<cv::aruco::Dictionary> dictionary = Dictionary(dictionaries[k]);
    std::vector<std::vector<cv::Point2f>> still_rejected;
    for (std::vector<cv::Point2f>& quad : rejected) {
      if (const std::optional<int> id = DecodeQuad(view, *dictionary, &quad)) {
        corners[k].push_back(quad);
        ids[k].push_back(*id);
      } else {
        still_rejected.push_back(quad);
      }
    }
    DropInnerDuplicates(&corners[k], &ids[k]);
    rejected = std::move(still_rejected);
  }

  std::vector<MarkerDetection> detections;
  const cv::Point2f offset(static_cast<float>(region.x), static_cast<float>(region.y));
  for (std::size_t k = 0; k < dictionaries.size(); ++k) {
    const int cells = Dictionary(dictionaries[k])->markerSize + 2;
    for (std::size_t i = 0; i < ids[k].size(); ++i) {
      std::vector<cv::Point2f>& quad = corners[k][i];
      for (cv::Point2f& p : quad) p += offset;
      const double cell_px = MinSidePx(quad) / cells;
      if (!QuietZoneInside(quad, options_.border_margin_cells * cell_px, region)) continue;
      Refine(grey, cell_px, &quad);
      MarkerDetection d;
      d.dictionary = dictionaries[k];
      d.id = ids[k][i];
      for (int c = 0; c < 4; ++c) d.corners_px[c] = {quad[c].x, quad[c].y};
      detections.push_back(d);
    }
  }
  return detections;
}

void MarkerDetector::Refine(const cv::Mat& grey, double cell_px,
                            std::vector<cv::Point2f>* quad) const {
  if (options_.corner_refinement == CornerRefinement::kAdaptiveSubpix) {
    const int half_window =
        std::clamp(static_cast<int>(options_.adaptive_window_cells * cell_px), 2, 20);
    const int dead = std::min(options_.adaptive_dead_zone_px, half_window - 2);
    cv::cornerSubPix(grey, *quad, cv::Size(half_window, half_window),
                     dead > 0 ? cv::Size(dead, dead) : cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.005));
  }
  if (options_.corner_refinement == CornerRefinement::kEdgeFit) {
    internal::RefineCornersByEdges(grey, cell_px, quad);
  }
}

DetectorOptions DetectorOptions::OpenCvDefaults() {
  DetectorOptions o;
  o.corner_refinement = CornerRefinement::kNone;
  o.threshold_window_min_px = 3;
  o.threshold_window_max_px = 23;
  o.threshold_window_step_px = 10;
  o.border_margin_cells = 0.0;
  o.share_candidates = false;
  return o;
}

}  // namespace cbfnav::estimation
