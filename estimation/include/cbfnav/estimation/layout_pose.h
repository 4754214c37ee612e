#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "cbfnav/frames/relative_pose.h"
#include "cbfnav/estimation/camera_model.h"
#include "cbfnav/estimation/marker_detector.h"
#include "cbfnav/estimation/marker_layout.h"

namespace cbfnav::estimation {

/// Why a layout has no pose this frame (kValid when it has one).
enum class PoseStatus {
  kValid,
  kInvalidImage,          ///< empty / wrong-type image
  kNoMarkers,             ///< none of the layout's markers was detected
  kTooFewCorners,         ///< fewer corners than PoseOptions::min_corners
  kPnpFailed,             ///< solvePnP gave no solution in front of the camera
  kRefinementFailed,      ///< Ceres did not return a usable solution
  kReprojectionTooLarge,  ///< refined RMS above PoseOptions::max_rms_px
  kCovarianceFailed,      ///< the Jacobian is rank-deficient (degenerate view)
  kNotSearched,           ///< ROI tracking searched only other layouts' regions this frame
};

/// "valid", "no markers", ... (for messages and JSON).
const char* ToString(PoseStatus status);

/// Settings of PnP + Ceres refinement.
struct PoseOptions {
  int min_corners = 4;  ///< one whole marker
  /// Huber scale, px. The refinement is plain least squares unless a corner ends more than
  /// 3 huber_px off; then it is re-solved with the Huber loss (robust = true), the corners still
  /// beyond 3 huber_px are dropped and the rest is fitted by least squares again.
  double huber_px = 1.0;
  /// Corner noise the covariance is scaled by, px (1-sigma). Rendered images give 0.03-0.08 px
  /// with kEdgeFit beyond 0.5 m; 0.1 px leaves room for real optics.
  double corner_sigma_px = 0.1;
  double max_rms_px = 2.0;  ///< refined RMS above this: kReprojectionTooLarge
  int max_iterations = 20;
  bool compute_covariance = true;
};

/// Timing of one layout's pose, microseconds.
struct PoseTiming {
  double pnp_us = 0.0;
  double refine_us = 0.0;  ///< problem build + Ceres solve
  double covariance_us = 0.0;
};

/// A layout's frame F (W or T) seen by the camera, refined; every quantity named by frame.
struct LayoutPoseEstimate {
  std::string layout;  ///< the layout's name
  std::string frame;   ///< F: "W", "T", ...
  PoseStatus status = PoseStatus::kNoMarkers;
  bool valid() const { return status == PoseStatus::kValid; }

  std::vector<MarkerDetection> markers;  ///< the layout's markers that were used
  int corners_used = 0;                  ///< corners in the final fit
  int corners_rejected = 0;              ///< outlier corners dropped (more than 3 huber_px off)
  double rms_pnp_px = 0.0;               ///< RMS corner reprojection distance at the PnP solution
  double rms_refined_px = 0.0;           ///< ... after the Ceres refinement, over the corners used
  /// For planar PnP: RMS of the second-best (mirror) solution / the best one; large = safe.
  double ambiguity_ratio = 0.0;
  int iterations = 0;
  bool robust = false;  ///< an outlier corner made the refinement switch to the Huber loss
  PoseTiming timing;

  /// F in the optical frame (what PnP gives): p_Copt_F, R_Copt_F.
  Eigen::Vector3d p_Copt_F = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_Copt_F = Eigen::Quaterniond::Identity();
  /// F in the body frame D through the camera mount (eq. body_camera: p_D^F = p_D^C + p_C^F).
  Eigen::Vector3d p_D_F = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_D_F = Eigen::Quaterniond::Identity();
  /// Covariance of [p_D_F (m); rotation vector in D (rad)]: R_D_F = exp([dtheta]x) R_D_F_hat.
  Eigen::Matrix<double, 6, 6> covariance_D = Eigen::Matrix<double, 6, 6>::Zero();

  /// The controller's view (FramePose: valid, p_D_F, q_D_F, covariance).
  frames::FramePose ToFramePose() const;
};

/// Pose of `layout`'s frame from detected corners: drops markers not in the layout (or of
/// another dictionary, or whose id was seen twice), solves PnP (IPPE_SQUARE for one marker,
/// IPPE on all corners of a flat layout, SQPNP otherwise; of the planar two-fold solutions the
/// one with the lower reprojection error), refines with Ceres over the 6-DoF pose (quaternion
/// manifold, distortion in the residual; Huber loss when a corner is an outlier) and computes
/// the covariance.
/// Never throws on numerical trouble: the status says why there is no pose.
LayoutPoseEstimate EstimateLayoutPose(const std::vector<MarkerDetection>& detections,
                                      const MarkerLayout& layout, const CameraModel& camera,
                                      const PoseOptions& options = {});

/// RMS over the corners of the distance between the observed corners and the projection of
/// the layout's corners at pose (R_Copt_F, p_Copt_F), px. Infinity if a corner is behind.
double ReprojectionRmsPx(const std::vector<MarkerDetection>& markers, const MarkerLayout& layout,
                         const CameraModel& camera, const Eigen::Quaterniond& q_Copt_F,
                         const Eigen::Vector3d& p_Copt_F);

}  // namespace cbfnav::estimation
