#pragma once

// The intrinsics as OpenCV's camera matrix and distortion vector (private to estimation/).

#include <opencv2/core/mat.hpp>

#include "cbfnav/estimation/camera_model.h"

namespace cbfnav::estimation::internal {

inline cv::Mat CameraMatrix(const CameraIntrinsics& k) {
  return (cv::Mat_<double>(3, 3) << k.fx_px, 0, k.cx_px, 0, k.fy_px, k.cy_px, 0, 0, 1);
}

inline cv::Mat DistortionCoefficients(const CameraIntrinsics& k) {
  return (cv::Mat_<double>(1, 5) << k.distortion[0], k.distortion[1], k.distortion[2],
          k.distortion[3], k.distortion[4]);
}

}  // namespace cbfnav::estimation::internal
