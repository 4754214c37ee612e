#include "cbfnav/core/mission/tilt_prediction.h"

#include <Eigen/Geometry>

#include "cbfnav/config/param_check.h"

namespace cbfnav::core {

std::string TiltPredictionParams::Validate() const {
  return config::ParamCheck().InRange("margin_rad", margin_rad, 0.0, 0.5).message();
}

TiltResponse PredictTiltResponse(const Eigen::Vector3d& z_D, const Eigen::Vector3d& tau_N,
                                 const Eigen::Vector3d& u_prev_mps,
                                 const Eigen::Vector3d& K_v_Ns_per_m) {
  TiltResponse response;
  const double thrust_N = tau_N.norm();
  if (!(thrust_N > 0.0) || !z_D.allFinite() || !tau_N.allFinite() || !u_prev_mps.allFinite() ||
      !K_v_Ns_per_m.allFinite()) {
    return response;
  }
  Eigen::Matrix3d z_cross;
  z_cross << 0.0, -z_D.z(), z_D.y(), z_D.z(), 0.0, -z_D.x(), -z_D.y(), z_D.x(), 0.0;
  response.valid = true;
  response.psi = z_D.cross(-tau_N / thrust_N);
  response.dphi_du = -(z_cross * K_v_Ns_per_m.asDiagonal()) / thrust_N;
  response.u_prev = u_prev_mps;
  return response;
}

CbfRow TiltPredictedRow(const BarrierRow& row, const TiltResponse& response, double margin_rad) {
  // h + g . (psi + J (u - u_prev)) >= m s  <=>  (J^T g) . u >= m s - h - g . psi + (J^T g) . u_prev
  const Eigen::Vector3d a = response.dphi_du.transpose() * row.dh_dtilt;
  const double bound = margin_rad * row.margin_scale - row.h - row.dh_dtilt.dot(response.psi) +
                       a.dot(response.u_prev);
  return {a, bound};
}

}  // namespace cbfnav::core
