#pragma once

// Sub-pixel marker corners from the marker's four edges (CornerRefinement::kEdgeFit).

#include <algorithm>
#include <cmath>
#include <opencv2/core/types.hpp>
#include <opencv2/core/mat.hpp>
#include <vector>

namespace cbfnav::estimation::internal {

/// Bilinear interpolation of an 8-bit image at (x, y) (pixel centres at integers), clamped to it.
/// Inline: the decoder and the edge fit call it per sample, and its cost was mostly the call.
inline float BilinearAt(const cv::Mat& grey, float x, float y) {
  const int x0 = std::clamp(static_cast<int>(std::floor(x)), 0, grey.cols - 2);
  const int y0 = std::clamp(static_cast<int>(std::floor(y)), 0, grey.rows - 2);
  const float fx = std::clamp(x - x0, 0.0f, 1.0f), fy = std::clamp(y - y0, 0.0f, 1.0f);
  const uchar* r0 = grey.ptr<uchar>(y0);
  const uchar* r1 = grey.ptr<uchar>(y0 + 1);
  const float top = r0[x0] + fx * (r0[x0 + 1] - r0[x0]);
  const float bottom = r1[x0] + fx * (r1[x0 + 1] - r1[x0]);
  return top + fy * (bottom - top);
}

/// Refines the four corners of `quad` (a marker's outline, cell_px per cell) in the 8-bit image
/// `grey`. Along each side, away from the rounded tips, the sub-pixel crossing of the level
/// midway between the side's black border and white quiet zone; a line per side; the corners are
/// the intersections of neighbouring lines. Returns false (quad unchanged) when a side has too
/// few edge points or a corner would move more than 3 px. No allocation.
bool RefineCornersByEdges(const cv::Mat& grey, double cell_px, std::vector<cv::Point2f>* quad);

}  // namespace cbfnav::estimation::internal
