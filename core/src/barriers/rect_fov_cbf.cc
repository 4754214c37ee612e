#include "cbfnav/core/barriers/rect_fov_cbf.h"

#include <algorithm>
#include <stdexcept>

#include <Eigen/Geometry>

#include "cbfnav/frames/format.h"

namespace cbfnav::core {

std::string RectFovCbfParams::Validate() const {
  if (!p_D_C.allFinite()) return "p_D_C = " + FormatVector(p_D_C) + " must be finite";
  const auto angle = [](const char* name, double value) -> std::string {
    if (value > 0.0 && value < std::numbers::pi / 2.0) return {};
    return std::string(name) + " = " + FormatNumber(value) + " must be in (0, pi/2)";
  };
  for (const std::string& why :
       {angle("half_angle_x_rad", half_angle_x_rad), angle("half_angle_y_rad", half_angle_y_rad)}) {
    if (!why.empty()) return why;
  }
  const double smaller = std::min(half_angle_x_rad, half_angle_y_rad);
  if (!(angle_margin_rad >= 0.0 && angle_margin_rad < smaller)) {
    return "angle_margin_rad = " + FormatNumber(angle_margin_rad) + " must be in [0, " +
           FormatNumber(smaller) + ") (the smaller half-angle)";
  }
  const auto ordered = [](const char* lo_name, double lo, const char* hi_name,
                          double hi) -> std::string {
    if (std::isfinite(lo) && std::isfinite(hi) && lo <= hi) return {};
    return std::string(lo_name) + " = " + FormatNumber(lo) + " must be finite and <= " +
           hi_name + " = " + FormatNumber(hi);
  };
  for (const std::string& why : {ordered("x_min_m", x_min_m, "x_max_m", x_max_m),
                                 ordered("y_min_m", y_min_m, "y_max_m", y_max_m)}) {
    if (!why.empty()) return why;
  }
  return {};
}

RectFovCbf::RectFovCbf(const RectFovCbfParams& params) : params_(params) {
  if (const std::string why = params_.Validate(); !why.empty()) {
    throw std::invalid_argument("RectFovCbf: " + why);
  }
  const double ta = std::tan(params_.half_angle_x_rad - params_.angle_margin_rad);
  const double tb = std::tan(params_.half_angle_y_rad - params_.angle_margin_rad);
  // Inward normals of the planes x = +-z tan(a), y = +-z tan(b) through the camera's centre.
  normals_C_ = {Eigen::Vector3d(-1.0, 0.0, ta).normalized(),
                Eigen::Vector3d(1.0, 0.0, ta).normalized(),
                Eigen::Vector3d(0.0, -1.0, tb).normalized(),
                Eigen::Vector3d(0.0, 1.0, tb).normalized()};
  corners_F_ = {Eigen::Vector3d(params_.x_min_m, params_.y_min_m, 0.0),
                Eigen::Vector3d(params_.x_max_m, params_.y_min_m, 0.0),
                Eigen::Vector3d(params_.x_min_m, params_.y_max_m, 0.0),
                Eigen::Vector3d(params_.x_max_m, params_.y_max_m, 0.0)};
}

void RectFovCbf::EvaluateRows(const Eigen::Vector3d& p_B_F, const BarrierContext& context,
                              BarrierRows* rows) const {
  const Eigen::Matrix3d R_D_B =
      params_.true_attitude ? context.R_D_B : Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d R_B_D = R_D_B.transpose();
  const Eigen::Vector3d omega_D = params_.body_rate ? context.omega_D : Eigen::Vector3d::Zero();
  rows->size = 0;
  for (const Eigen::Vector3d& c_F : corners_F_) {
    // The corner seen from the body's origin and from the camera, in the camera's true axes.
    const Eigen::Vector3d q_B_k = p_B_F + context.R_B_F * c_F;
    const Eigen::Vector3d p_D_k = R_D_B * q_B_k;
    const Eigen::Vector3d p_C_k = p_D_k - params_.p_D_C;
    // What the body's rotation does to the corner: p_D^k' = -omega x p_D^k (eq. rect_fov_dot).
    const Eigen::Vector3d turning_D = -omega_D.cross(p_D_k);
    const double range_m = p_D_k.norm();
    for (const Eigen::Vector3d& n_C : normals_C_) {
      // Turning the body by phi (in B) moves the corner to R_D^B (q - phi x q), so h changes by
      // -(R_B^D n) . (phi x q) = ((R_B^D n) x q) . phi.
      const Eigen::Vector3d n_B = R_B_D * n_C;
      rows->rows[rows->size++] = {n_C.dot(p_C_k), n_B, n_C.dot(turning_D), range_m,
                                  n_B.cross(q_B_k)};
    }
  }
}

BarrierEvaluation RectFovCbf::Evaluate(const Eigen::Vector3d& p_B_F) const {
  BarrierRows rows;
  EvaluateRows(p_B_F, BarrierContext{}, &rows);
  const BarrierRow* smallest = &rows.rows[0];
  for (int i = 1; i < rows.size; ++i) {
    if (rows.rows[i].h < smallest->h) smallest = &rows.rows[i];
  }
  return {smallest->h, smallest->dh_dp};
}

}  // namespace cbfnav::core
