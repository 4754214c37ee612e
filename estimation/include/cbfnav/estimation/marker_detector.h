#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>
#include <string>
#include <vector>

namespace cv::aruco {
struct DetectorParameters;
}

namespace cbfnav::estimation {

/// Corner refinement. kNone, kSubpix, kContour, kAprilTag are OpenCV's CORNER_REFINE_*
/// (kNone and kContour leave corners about 0.5 px inside the edge: they sit on the black
/// contour's pixel centres; OpenCV 4.6's kSubpix uses one window for every marker size and
/// jumps to inner cell corners once a cell is smaller than the window). kAdaptiveSubpix detects
/// without refinement and then runs cv::cornerSubPix per marker with a half window of 0.6 of that
/// marker's cell, so the window never reaches the next cell edge; it still leaves corners ~0.2 px
/// inside (the blurred corner tip pulls cornerSubPix inward). kEdgeFit locates each side's edge to
/// a fraction of a pixel (the mid-level crossing of the intensity profile across it, away from the
/// rounded corner tips), fits a line per side and intersects neighbouring sides: unbiased for any
/// symmetric blur. The default.
enum class CornerRefinement { kNone, kSubpix, kContour, kAprilTag, kAdaptiveSubpix, kEdgeFit };

/// Detector settings; defaults are the ones the accuracy tests were run with.
struct DetectorOptions {
  CornerRefinement corner_refinement = CornerRefinement::kEdgeFit;
  /// OpenCV's ArUco3 detection (4.6+). It is only faster with aruco3_min_marker_ratio > 0,
  /// which makes it skip markers smaller than that fraction of the image (docs/estimation.md).
  bool use_aruco3 = false;
  double aruco3_min_marker_ratio = 0.0;
  /// Adaptive-threshold window sizes tried, px (OpenCV's adaptiveThreshWinSize*). Each window
  /// is a whole threshold + contour search, most of the detection's cost. OpenCV's default
  /// 3..23 step 10 searches three times; 9 and 19 px find the markers OpenCV's three find on
  /// the real photos of tests/data (19 px does) and keep the far markers' accuracy on the
  /// rendered set (9 px does; 19 alone doubled the p90 error past 2.25 m), at two thirds of the
  /// cost (docs/estimation.md).
  int threshold_window_min_px = 9;
  int threshold_window_max_px = 19;
  int threshold_window_step_px = 10;
  double min_marker_perimeter_rate = 0.03;  ///< smallest marker perimeter / image's larger side
  int subpix_window_px = 5;                 ///< OpenCV's cornerRefinementWinSize (kSubpix only)
  /// kAdaptiveSubpix: half window as a fraction of the marker's cell, and the half size of the
  /// dead zone around the corner that cornerSubPix leaves out (the blurred, rounded tip of a
  /// corner pulls the solution toward the marker's inside).
  double adaptive_window_cells = 0.6;
  int adaptive_dead_zone_px = 0;
  /// Drop a marker whose outline, grown by this many of its cells (its white quiet zone), leaves
  /// the image: ArUco still decodes such a clipped marker but fits its corners to the clipped
  /// contour, pixels off.
  double border_margin_cells = 1.0;
  /// With several dictionaries, search for candidate squares once and decode each with every
  /// dictionary (OpenCV's detectMarkers searches again for each; that search is most of the
  /// cost). Only with kNone, kEdgeFit or kAdaptiveSubpix: OpenCV's own refinements run inside
  /// its search.
  bool share_candidates = true;

  /// OpenCV 4.6's defaults (thresholds 3..23 step 10, no refinement, one search per
  /// dictionary, no quiet-zone rule): stock detectMarkers, for comparisons.
  static DetectorOptions OpenCvDefaults();
};

/// A part of the image to search, and what is searched for in it (region-of-interest tracking).
struct SearchRegion {
  int x_px = 0, y_px = 0, width_px = 0, height_px = 0;  ///< clipped to the image
  double min_side_px = 5.0;  ///< the smallest marker side looked for, px
  /// One adaptive-threshold window for the region, px (odd; 0: the detector's windows).
  int threshold_window_px = 0;
};

/// One detected marker: its id, its dictionary and its corners in OpenCV's order (top-left,
/// top-right, bottom-right, bottom-left as printed), pixels (centre of top-left pixel = 0,0).
struct MarkerDetection {
  std::string dictionary;
  int id = 0;
  std::array<Eigen::Vector2d, 4> corners_px;
};

/// True for an OpenCV predefined dictionary name (DICT_4X4_50 ... DICT_APRILTAG_36h11).
bool IsKnownDictionary(const std::string& name);
/// Number of ids in a predefined dictionary (0 for an unknown name).
int DictionarySize(const std::string& name);
/// Image of marker `id` with a one-bit black border, side_px square, 8-bit (OpenCV's own
/// drawing; the renderer uses it so that the simulated markers are the real ones).
cv::Mat DrawMarkerImage(const std::string& dictionary, int id, int side_px);
/// Number of cells across a marker of this dictionary, black border included (e.g. 8 for 6x6).
int MarkerCellsWithBorder(const std::string& dictionary);

/// The one place that calls OpenCV's ArUco detection (4.7 renamed this API).
class MarkerDetector {
 public:
  explicit MarkerDetector(const DetectorOptions& options = {});
  ~MarkerDetector();
  MarkerDetector(const MarkerDetector&) = delete;
  MarkerDetector& operator=(const MarkerDetector&) = delete;
  MarkerDetector(MarkerDetector&&) noexcept;
  MarkerDetector& operator=(MarkerDetector&&) noexcept;

  /// Markers of `dictionary` in an 8-bit grey image (a CV_8UC3 BGR image is converted).
  /// The image must be non-empty 8-bit with 1 or 3 channels (see CheckImage).
  std::vector<MarkerDetection> Detect(const cv::Mat& image, const std::string& dictionary) const;
  /// Markers of several dictionaries; with share_candidates one candidate search for all.
  std::vector<MarkerDetection> Detect(const cv::Mat& image,
                                      const std::vector<std::string>& dictionaries) const;
  /// Markers of `dictionary` inside `region` whose quiet zone lies inside it too (a marker cut
  /// by the region's edge is left out, as one cut by the image's edge), in image pixels.
  std::vector<MarkerDetection> DetectInRegion(const cv::Mat& image, const std::string& dictionary,
                                              const SearchRegion& region) const;

  const DetectorOptions& options() const { return options_; }

 private:
  std::vector<MarkerDetection> DetectIn(const cv::Mat& grey, const cv::Rect& region,
                                        const std::vector<std::string>& dictionaries,
                                        const cv::aruco::DetectorParameters& parameters) const;
  void Refine(const cv::Mat& grey, double cell_px, std::vector<cv::Point2f>* quad) const;

  struct Impl;
  DetectorOptions options_;
  std::unique_ptr<Impl> impl_;
};

/// Empty string for a usable image, else why not ("empty image", "16-bit image, expected ...").
std::string CheckImage(const cv::Mat& image);

}  // namespace cbfnav::estimation
