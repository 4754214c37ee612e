#pragma once

#include <string>

#include <Eigen/Core>

#include "cbfnav/core/barriers/barrier_function.h"
#include "cbfnav/core/filters/safety_filter.h"

namespace cbfnav::core {

/// The tilt a velocity command will cause (docs/rect_fov.md, "The tilt a command causes").
///
/// The tracker turns a command u into a force tau with d tau / d u = K_v (eq. pos_control), and
/// the attitude loop turns the body's z axis toward -tau / |tau| (z-down: thrust is along -z_D).
/// So, to first order, the body settles turned from where it is now by
///   phi(u) = psi + dphi_du (u - u_prev),   dphi_du = -[z_D]x K_v / |tau|,
/// with psi the turn from the body's z axis now to the last force's setpoint (what the attitude
/// loop has still to do) and u_prev the last command. A row of the camera's view, h_i, is then
/// h_i + dh_i/dphi . phi(u) at the attitude u leads to: linear in u, so a filter row.
///
/// The tracker's adaptive terms (kappa, d_hat, m_hat) and the attitude loop's overshoot are
/// left out: the margin covers them.
struct TiltPredictionParams {
  /// The target marker's predicted image rows while approaching the target with a fresh pose of
  /// it (off: the paper's filter).
  bool enabled = false;
  /// The marker's corners stay this far inside each image edge at the predicted attitude, rad,
  /// beyond the rows' own 2 degree angle margin.
  double margin_rad = 2.0 * 3.14159265358979323846 / 180.0;

  /// Empty when valid, otherwise which field is wrong, its value and the expected range.
  std::string Validate() const;
};

/// How the attitude answers a command, in the velocity frame B's axes.
struct TiltResponse {
  bool valid = false;  ///< false when the inputs give no prediction (no force yet, non-finite)
  Eigen::Vector3d psi = Eigen::Vector3d::Zero();     ///< turn still to come, rad
  Eigen::Matrix3d dphi_du = Eigen::Matrix3d::Zero(); ///< turn per change of command, rad s/m
  Eigen::Vector3d u_prev = Eigen::Vector3d::Zero();  ///< the last command, m/s
};

/// z_D: the body's z axis now; tau_N: the tracker's last force; u_prev_mps: its last command;
/// all in B's axes. K_v_Ns_per_m: the tracker's diagonal gain, in its level frame (B's axes when
/// B is level and the horizontal gains are equal, as they are).
TiltResponse PredictTiltResponse(const Eigen::Vector3d& z_D, const Eigen::Vector3d& tau_N,
                                 const Eigen::Vector3d& u_prev_mps,
                                 const Eigen::Vector3d& K_v_Ns_per_m);

/// Row i at the attitude u leads to, kept margin_rad inside (in h_i's units through its
/// margin_scale): h_i + dh_dtilt . phi(u) >= margin_rad margin_scale, as row . u >= bound.
CbfRow TiltPredictedRow(const BarrierRow& row, const TiltResponse& response, double margin_rad);

}  // namespace cbfnav::core
