#include "cbfnav/estimation/layout_pose.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>

#include "pose_solvers.h"

namespace cbfnav::estimation {
namespace {

using internal::Correspondences;
using internal::PoseCopt;

// The layout's markers, each id once: an id seen twice is ambiguous and dropped entirely.
std::vector<MarkerDetection> LayoutMarkers(const std::vector<MarkerDetection>& detections,
                                           const MarkerLayout& layout) {
  std::map<int, int> count;
  for (const MarkerDetection& d : detections) {
    if (d.dictionary == layout.dictionary && layout.Find(d.id) != nullptr) ++count[d.id];
  }
  std::vector<MarkerDetection> used;
  for (const MarkerDetection& d : detections) {
    if (d.dictionary == layout.dictionary && count[d.id] == 1) used.push_back(d);
  }
  std::sort(used.begin(), used.end(),
            [](const MarkerDetection& a, const MarkerDetection& b) { return a.id < b.id; });
  return used;
}

Correspondences CornerCorrespondences(const std::vector<MarkerDetection>& markers,
                                      const MarkerLayout& layout) {
  Correspondences c;
  for (const MarkerDetection& d : markers) {
    const auto corners = layout.CornersInF(*layout.Find(d.id));
    for (int k = 0; k < 4; ++k) {
      c.p_F.push_back(corners[k]);
      c.uv_px.push_back(d.corners_px[k]);
    }
  }
  return c;
}

double RmsPx(const Correspondences& c, const CameraModel& camera, const PoseCopt& pose) {
  double sum = 0.0;
  for (std::size_t i = 0; i < c.p_F.size(); ++i) {
    const auto uv = camera.ProjectUnbounded(pose.q_Copt_F * c.p_F[i] + pose.p_Copt_F);
    if (!uv) return std::numeric_limits<double>::infinity();
    sum += (*uv - c.uv_px[i]).squaredNorm();
  }
  return c.p_F.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(c.p_F.size()));
}

bool AllFinite(const std::vector<MarkerDetection>& markers) {
  for (const MarkerDetection& d : markers) {
    for (const auto& p : d.corners_px) {
      if (!p.allFinite()) return false;
    }
  }
  return true;
}

// p_D^F = p_D^C + R_D^Copt p_Copt^F (eq. body_camera), R_D^F = R_D^Copt R_Copt^F, and the
// covariance rotated the same way (both blocks live in Copt, then in D).
void ToBodyFrame(const CameraMount& mount, LayoutPoseEstimate* e,
                 const std::optional<Eigen::Matrix<double, 6, 6>>& covariance_Copt) {
  const Eigen::Matrix3d& R = mount.R_D_Copt;
  e->p_D_F = mount.p_D_C + R * e->p_Copt_F;
  e->q_D_F = Eigen::Quaterniond(R * e->q_Copt_F.toRotationMatrix()).normalized();
  if (covariance_Copt) {
    Eigen::Matrix<double, 6, 6> rotate = Eigen::Matrix<double, 6, 6>::Zero();
    rotate.block<3, 3>(0, 0) = R;
    rotate.block<3, 3>(3, 3) = R;
    e->covariance_D = rotate * *covariance_Copt * rotate.transpose();
  }
}

double MicrosecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace

const char* ToString(PoseStatus status) {
  switch (status) {
    case PoseStatus::kValid:
      return "valid";
    case PoseStatus::kInvalidImage:
      return "invalid image";
    case PoseStatus::kNoMarkers:
      return "no markers of the layout detected";
    case PoseStatus::kTooFewCorners:
      return "too few corners";
    case PoseStatus::kPnpFailed:
      return "PnP found no pose in front of the camera";
    case PoseStatus::kRefinementFailed:
      return "reprojection refinement failed";
    case PoseStatus::kReprojectionTooLarge:
      return "reprojection error above the threshold";
    case PoseStatus::kCovarianceFailed:
      return "covariance not computable (degenerate view)";
    case PoseStatus::kNotSearched:
      return "not searched this frame (tracking: no prediction, full-frame search pending)";
  }
  return "unknown";
}

frames::FramePose LayoutPoseEstimate::ToFramePose() const {
  frames::FramePose pose;
  pose.valid = valid();
  if (!pose.valid) return pose;
  pose.p_D_F = p_D_F;
  pose.q_D_F = q_D_F;
  pose.covariance = covariance_D;
  return pose;
}

double ReprojectionRmsPx(const std::vector<MarkerDetection>& markers, const MarkerLayout& layout,
                         const CameraModel& camera, const Eigen::Quaterniond& q_Copt_F,
                         const Eigen::Vector3d& p_Copt_F) {
  return RmsPx(CornerCorrespondences(LayoutMarkers(markers, layout), layout), camera,
               {q_Copt_F, p_Copt_F});
}

LayoutPoseEstimate EstimateLayoutPose(const std::vector<MarkerDetection>& detections,
                                      const MarkerLayout& layout, const CameraModel& camera,
                                      const PoseOptions& options) {
  LayoutPoseEstimate e;
  e.layout = layout.name;
  e.frame = layout.frame;
  e.markers = LayoutMarkers(detections, layout);
  if (!AllFinite(e.markers)) e.markers.clear();
  if (e.markers.empty()) {
    e.status = PoseStatus::kNoMarkers;
    return e;
  }
  const Correspondences c = CornerCorrespondences(e.markers, layout);
  e.corners_used = static_cast<int>(c.p_F.size());
  if (e.corners_used < std::max(4, options.min_corners)) {
    e.status = PoseStatus::kTooFewCorners;
    return e;
  }

  const auto pnp_start = std::chrono::steady_clock::now();
  std::vector<std::pair<double, PoseCopt>> ranked;
  for (const PoseCopt& candidate : internal::SolvePnpCandidates(e.markers, layout, c, camera)) {
    const double rms = RmsPx(c, camera, candidate);
    if (std::isfinite(rms)) ranked.emplace_back(rms, candidate);
  }
  std::sort(ranked.begin(), ranked.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  e.timing.pnp_us = MicrosecondsSince(pnp_start);
  if (ranked.empty()) {
    e.status = PoseStatus::kPnpFailed;
    return e;
  }
  e.rms_pnp_px = ranked.front().first;
  if (ranked.size() > 1) {
    e.ambiguity_ratio = ranked[1].first / std::max(ranked.front().first, 1e-12);
  }

  const internal::RefinementResult refined =
      internal::RefinePose(c, camera, ranked.front().second, options);
  e.timing.refine_us = refined.solve_us;
  e.timing.covariance_us = refined.covariance_us;
  e.iterations = refined.iterations;
  e.robust = refined.robust;
  e.p_Copt_F = refined.pose.p_Copt_F;
  e.q_Copt_F = refined.pose.q_Copt_F;
  Correspondences kept;
  for (std::size_t i = 0; i < c.p_F.size(); ++i) {
    if (i < refined.inlier.size() && !refined.inlier[i]) continue;
    kept.p_F.push_back(c.p_F[i]);
    kept.uv_px.push_back(c.uv_px[i]);
  }
  e.corners_rejected = e.corners_used - static_cast<int>(kept.p_F.size());
  e.corners_used = static_cast<int>(kept.p_F.size());
  e.rms_refined_px = RmsPx(kept, camera, refined.pose);
  ToBodyFrame(camera.mount(), &e, refined.covariance_Copt);
  if (!refined.usable || !std::isfinite(e.rms_refined_px)) {
    e.status = PoseStatus::kRefinementFailed;
  } else if (e.corners_used < std::max(4, options.min_corners) ||
             2 * e.corners_rejected > e.corners_used + e.corners_rejected) {
    e.status = PoseStatus::kTooFewCorners;  // outliers left too few, or were the majority
  } else if (e.rms_refined_px > options.max_rms_px) {
    e.status = PoseStatus::kReprojectionTooLarge;
  } else if (options.compute_covariance && !refined.covariance_Copt) {
    e.status = PoseStatus::kCovarianceFailed;
  } else {
    e.status = PoseStatus::kValid;
  }
  return e;
}

}  // namespace cbfnav::estimation
