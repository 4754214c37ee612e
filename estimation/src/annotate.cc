// Drawing what the estimator saw, for people (the command's --save-annotated, sim recordings).

#include "cbfnav/estimation/marker_localizer.h"
#include "opencv_camera.h"

// Eigen (through the header above) before OpenCV's Eigen bridge.
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

namespace cbfnav::estimation {
namespace {

cv::Point2f ToCv(const Eigen::Vector2d& p) {
  return {static_cast<float>(p.x()), static_cast<float>(p.y())};
}

bool Used(const LocalizationFrame& frame, const MarkerDetection& d) {
  for (const LayoutPoseEstimate& e : frame.layouts) {
    for (const MarkerDetection& m : e.markers) {
      if (m.dictionary == d.dictionary && m.id == d.id) return true;
    }
  }
  return false;
}

}  // namespace

cv::Mat Annotate(const cv::Mat& image, const LocalizationFrame& frame, const CameraModel& camera,
                 double axis_length_m) {
  cv::Mat out;
  if (!CheckImage(image).empty()) return out;
  if (image.channels() == 1) {
    cv::cvtColor(image, out, cv::COLOR_GRAY2BGR);
  } else {
    out = image.clone();
  }
  // Green: used by a layout; orange: detected but not in any layout.
  for (const MarkerDetection& d : frame.detections) {
    const cv::Scalar colour = Used(frame, d) ? cv::Scalar(0, 220, 0) : cv::Scalar(0, 140, 255);
    for (int k = 0; k < 4; ++k) {
      cv::line(out, ToCv(d.corners_px[k]), ToCv(d.corners_px[(k + 1) % 4]), colour, 1, cv::LINE_AA);
    }
    cv::circle(out, ToCv(d.corners_px[0]), 3, cv::Scalar(0, 0, 255), 1, cv::LINE_AA);
    cv::putText(
        out, std::to_string(d.id),
        ToCv(0.25 * (d.corners_px[0] + d.corners_px[1] + d.corners_px[2] + d.corners_px[3])),
        cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(255, 60, 60), 1, cv::LINE_AA);
  }
  const cv::Mat K = internal::CameraMatrix(camera.intrinsics());
  const cv::Mat D = internal::DistortionCoefficients(camera.intrinsics());
  for (const LayoutPoseEstimate& e : frame.layouts) {
    if (!e.valid()) continue;
    cv::Mat R, rvec;
    cv::eigen2cv(Eigen::Matrix3d(e.q_Copt_F.toRotationMatrix()), R);
    cv::Rodrigues(R, rvec);
    const cv::Mat tvec = (cv::Mat_<double>(3, 1) << e.p_Copt_F.x(), e.p_Copt_F.y(), e.p_Copt_F.z());
    cv::drawFrameAxes(out, K, D, rvec, tvec, static_cast<float>(axis_length_m), 2);
  }
  return out;
}

}  // namespace cbfnav::estimation
