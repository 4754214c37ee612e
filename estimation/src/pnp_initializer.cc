// Initial pose from OpenCV's solvePnPGeneric.

#include "opencv_camera.h"
#include "pose_solvers.h"

// Eigen before OpenCV's Eigen bridge (it needs Eigen's types).
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

namespace cbfnav::estimation::internal {
namespace {

PoseCopt FromRvecTvec(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat R_cv;
  cv::Rodrigues(rvec, R_cv);
  Eigen::Matrix3d R;
  cv::cv2eigen(R_cv, R);
  PoseCopt pose;
  pose.q_Copt_F = Eigen::Quaterniond(R).normalized();
  pose.p_Copt_F = {tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2)};
  return pose;
}

std::vector<cv::Point2d> ImagePoints(const std::vector<Eigen::Vector2d>& uv) {
  std::vector<cv::Point2d> points;
  for (const auto& p : uv) points.emplace_back(p.x(), p.y());
  return points;
}

}  // namespace

std::vector<PoseCopt> SolvePnpCandidates(const std::vector<MarkerDetection>& markers,
                                         const MarkerLayout& layout, const Correspondences& c,
                                         const CameraModel& camera) {
  const cv::Mat K = CameraMatrix(camera.intrinsics());
  const cv::Mat D = DistortionCoefficients(camera.intrinsics());
  std::vector<cv::Mat> rvecs, tvecs;
  std::vector<PoseCopt> candidates;
  try {
    if (markers.size() == 1) {
      // IPPE_SQUARE wants the corners in OpenCV's marker frame M, in detection order; then
      // T_Copt_F = T_Copt_M T_M_F.
      const MarkerPlacement* marker = layout.Find(markers.front().id);
      std::vector<cv::Point3d> object;
      for (int k = 0; k < 4; ++k) {
        const Eigen::Vector3d p_M = R_A_M().transpose() * MarkerCornerInA(k, layout.marker_size_m);
        object.emplace_back(p_M.x(), p_M.y(), p_M.z());
      }
      cv::solvePnPGeneric(object, ImagePoints(c.uv_px), K, D, rvecs, tvecs, false,
                          cv::SOLVEPNP_IPPE_SQUARE);
      Eigen::Isometry3d T_A_M = Eigen::Isometry3d::Identity();
      T_A_M.linear() = R_A_M();
      const Eigen::Isometry3d T_M_F = (layout.T_F_A(*marker) * T_A_M).inverse();
      for (std::size_t i = 0; i < rvecs.size(); ++i) {
        const PoseCopt M = FromRvecTvec(rvecs[i], tvecs[i]);
        Eigen::Isometry3d T_Copt_M = Eigen::Isometry3d::Identity();
        T_Copt_M.linear() = M.q_Copt_F.toRotationMatrix();
        T_Copt_M.translation() = M.p_Copt_F;
        const Eigen::Isometry3d T_Copt_F = T_Copt_M * T_M_F;
        candidates.push_back(
            {Eigen::Quaterniond(T_Copt_F.linear()).normalized(), T_Copt_F.translation()});
      }
      return candidates;
    }
    std::vector<cv::Point3d> object;
    for (const auto& p : c.p_F) object.emplace_back(p.x(), p.y(), p.z());
    const auto method = layout.IsFlat() ? cv::SOLVEPNP_IPPE : cv::SOLVEPNP_SQPNP;
    cv::solvePnPGeneric(object, ImagePoints(c.uv_px), K, D, rvecs, tvecs, false, method);
  } catch (const cv::Exception&) {
    return {};  // degenerate input (e.g. collinear corners): no candidate
  }
  for (std::size_t i = 0; i < rvecs.size(); ++i) {
    candidates.push_back(FromRvecTvec(rvecs[i], tvecs[i]));
  }
  return candidates;
}

}  // namespace cbfnav::estimation::internal
