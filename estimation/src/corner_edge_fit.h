#pragma once

// Sub-pixel marker corners from the marker's four edges (CornerRefinement::kEdgeFit).

#include <opencv2/core/types.hpp>
#include <opencv2/core/mat.hpp>
#include <vector>

namespace cbfnav::estimation::internal {

/// Bilinear interpolation of an 8-bit image at (x, y) (pixel centres at integers), clamped to it.
float BilinearAt(const cv::Mat& grey, float x, float y);

/// Refines the four corners of `quad` (a marker's outline, cell_px per cell) in the 8-bit image
/// `grey`. Along each side, away from the rounded tips, the sub-pixel crossing of the level
/// midway between the side's black border and white quiet zone; a line per side; the corners are
/// the intersections of neighbouring lines. Returns false (quad unchanged) when a side has too
/// few edge points or a corner would move more than 3 px. No allocation.
bool RefineCornersByEdges(const cv::Mat& grey, double cell_px, std::vector<cv::Point2f>* quad);

}  // namespace cbfnav::estimation::internal
