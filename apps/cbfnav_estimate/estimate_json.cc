#include "estimate_json.h"

namespace cbfnav::app {
namespace {

using estimation::LayoutPoseEstimate;
using estimation::PoseStatus;

json Vector(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json Quaternion(const Eigen::Quaterniond& q) {
  return {{"w", q.w()}, {"x", q.x()}, {"y", q.y()}, {"z", q.z()}};
}

json Matrix(const Eigen::MatrixXd& m) {
  json rows = json::array();
  for (int r = 0; r < m.rows(); ++r) {
    json row = json::array();
    for (int c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

json LayoutJson(const LayoutPoseEstimate& e, bool with_covariance) {
  json j{{"layout", e.layout},
         {"frame", e.frame},
         {"valid", e.valid()},
         {"status", estimation::ToString(e.status)},
         {"markers_used", json::array()},
         {"corners_used", e.corners_used},
         {"corners_rejected", e.corners_rejected}};
  for (const auto& m : e.markers) j["markers_used"].push_back(m.id);
  if (e.status == PoseStatus::kNoMarkers || e.status == PoseStatus::kTooFewCorners ||
      e.status == PoseStatus::kInvalidImage || e.status == PoseStatus::kPnpFailed ||
      e.status == PoseStatus::kNotSearched) {
    return j;
  }
  const std::string F = e.frame;
  j["rms_pnp_px"] = e.rms_pnp_px;
  j["rms_refined_px"] = e.rms_refined_px;
  j["ambiguity_ratio"] = e.ambiguity_ratio;
  j["iterations"] = e.iterations;
  j["robust_loss"] = e.robust;
  j["p_Copt_" + F + "_m"] = Vector(e.p_Copt_F);
  j["q_Copt_" + F] = Quaternion(e.q_Copt_F);
  j["p_D_" + F + "_m"] = Vector(e.p_D_F);
  j["q_D_" + F] = Quaternion(e.q_D_F);
  if (with_covariance) {
    j["R_D_" + F] = Matrix(e.q_D_F.toRotationMatrix());
    j["covariance_D"] = {{"order", "p_D (m), rotation vector in D (rad)"},
                         {"matrix", Matrix(e.covariance_D)}};
  }
  j["timing_us"] = {{"pnp", e.timing.pnp_us},
                    {"refine", e.timing.refine_us},
                    {"covariance", e.timing.covariance_us}};
  return j;
}

json MarkersJson(const estimation::LocalizationFrame& frame) {
  json markers = json::array();
  for (const auto& d : frame.detections) {
    json corners = json::array();
    for (const auto& c : d.corners_px) corners.push_back({c.x(), c.y()});
    markers.push_back({{"dictionary", d.dictionary}, {"id", d.id}, {"corners_px", corners}});
  }
  return markers;
}

json FrameTimingJson(const estimation::LocalizationFrame& frame) {
  double pnp = 0.0, refine = 0.0, covariance = 0.0;
  for (const LayoutPoseEstimate& e : frame.layouts) {
    pnp += e.timing.pnp_us;
    refine += e.timing.refine_us;
    covariance += e.timing.covariance_us;
  }
  return {{"detect", frame.detect_us}, {"pnp", pnp}, {"refine", refine}, {"covariance", covariance}};
}

}  // namespace cbfnav::app
