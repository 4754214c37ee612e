#include "cbfnav/core/control/attitude_controller.h"

#include <cmath>
#include <stdexcept>

#include "cbfnav/config/param_check.h"

namespace cbfnav::core {
namespace {

bool IsUsableQuaternion(const Eigen::Quaterniond& q) {
  const double n2 = q.coeffs().squaredNorm();
  return q.coeffs().allFinite() && n2 > 0.25 && n2 < 4.0;
}

}  // namespace

AttitudeParams AttitudeParams::Paper() { return {}; }

std::string AttitudeTuning::Validate() const {
  return config::ParamCheck()
      .Positive("inertia_kgm2", inertia_kgm2)
      .Positive("bandwidth_radps", bandwidth_radps)
      .InRange("damping_ratio", damping_ratio, 0.1, 2.0)
      .message();
}

AttitudeParams AttitudeParams::Tuned(const AttitudeTuning& tuning) {
  if (std::string why = tuning.Validate(); !why.empty()) {
    throw std::invalid_argument("AttitudeTuning: " + why);
  }
  AttitudeParams p;
  const Eigen::Vector3d& J = tuning.inertia_kgm2;
  const Eigen::Vector3d& w = tuning.bandwidth_radps;
  const double zeta = tuning.damping_ratio;
  // Per axis J theta'' = tau: K_p = J w^2 and K_d = 2 zeta w J place the poles at w with damping
  // zeta. Each product is formed in the order (J w) w and ((2 zeta) w) J, so that the X500's
  // tuning gives the same doubles as the gains it replaced.
  for (int i = 0; i < 3; ++i) {
    p.K_p_Nm_per_rad[i] = J[i] * w[i] * w[i];
    p.K_d_Nms_per_rad[i] = 2.0 * zeta * w[i] * J[i];
  }
  // Integral corner a decade below each bandwidth: removes steady torque offsets (CoM offset,
  // motor mismatch) without eating phase margin.
  p.K_i_Nm_per_rad_s = 0.1 * p.K_p_Nm_per_rad.cwiseProduct(w);
  p.integral_band = 0.05;
  return p;
}

std::string AttitudeParams::Validate() const {
  return config::ParamCheck()
      .Positive("K_p_Nm_per_rad", K_p_Nm_per_rad)
      .NonNegative("K_d_Nms_per_rad", K_d_Nms_per_rad)
      .NonNegative("K_i_Nm_per_rad_s", K_i_Nm_per_rad_s)
      .NonNegative("max_integral_torque_Nm", max_integral_torque_Nm)
      .Positive("max_torque_Nm", max_torque_Nm)
      .InRange("integral_band", integral_band, 0.0, 1.0)
      .Positive("max_dt_s", max_dt_s)
      .message();
}

Eigen::Vector3d Vee(const Eigen::Matrix3d& skew) {
  return {skew(2, 1), skew(0, 2), skew(1, 0)};
}

Eigen::Vector3d AttitudeError(const Eigen::Matrix3d& R_i_D, const Eigen::Matrix3d& R_i_des) {
  const Eigen::Matrix3d M = R_i_des.transpose() * R_i_D;  // R^T R_des is its transpose
  return 0.5 * Vee(M - M.transpose());
}

Eigen::Matrix3d DesiredRotation(const Eigen::Vector3d& tau_p_i, double yaw_des_rad) {
  return DesiredRotationForHeading(tau_p_i, std::cos(yaw_des_rad), std::sin(yaw_des_rad));
}

Eigen::Matrix3d DesiredRotationForHeading(const Eigen::Vector3d& tau_p_i, double cos_yaw,
                                          double sin_yaw) {
  const double norm = tau_p_i.norm();
  Eigen::Vector3d z = (norm > 0.0 && tau_p_i.z() < 0.0) ? Eigen::Vector3d(-tau_p_i / norm)
                                                        : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d x_heading(cos_yaw, sin_yaw, 0.0);  // X'
  Eigen::Vector3d y = z.cross(x_heading);
  if (const double y_norm = y.norm(); y_norm > 1e-6) {
    y /= y_norm;
  } else {
    y = Eigen::Vector3d(-x_heading.y(), x_heading.x(), 0.0);
    y = (y - y.dot(z) * z).normalized();
  }
  Eigen::Matrix3d R;
  R.col(0) = y.cross(z);
  R.col(1) = y;
  R.col(2) = z;
  return R;
}

AttitudeInput MakeAttitudeInput(const InertialState& state_i, const Eigen::Vector3d& tau_p_i,
                                double yaw_des_rad, double dt_s) {
  AttitudeInput in;
  in.q_i_D = state_i.q_i_D;
  in.omega_D = state_i.omega_D;
  in.tau_p_i = tau_p_i;
  in.yaw_des_rad = yaw_des_rad;
  in.dt_s = dt_s;
  return in;
}

AttitudeController::AttitudeController(const AttitudeParams& params) : params_(params) {
  if (const std::string why = params.Validate(); !why.empty()) {
    throw std::invalid_argument("AttitudeParams: " + why);
  }
}

void AttitudeController::Reset() {
  integral_.setZero();
  last_R_des_.setIdentity();
  last_thrust_N_ = 0.0;
}

bool AttitudeController::UsableState(const Eigen::Quaterniond& q_i_D,
                                     const Eigen::Vector3d& omega_D, AttitudeCommand* out) const {
  if (IsUsableQuaternion(q_i_D) && omega_D.allFinite()) return true;
  out->input_invalid = true;
  out->thrust_N = last_thrust_N_;
  out->q_i_des = Eigen::Quaterniond(last_R_des_);
  return false;
}

AttitudeCommand AttitudeController::Step(const AttitudeInput& in) noexcept {
  const AttitudeParams& p = params_;
  AttitudeCommand out;
  if (!UsableState(in.q_i_D, in.omega_D, &out)) return out;
  const Eigen::Matrix3d R = in.q_i_D.normalized().toRotationMatrix();
  const bool force_valid = in.tau_p_i.allFinite() && std::isfinite(in.yaw_des_rad);
  const bool dt_valid = std::isfinite(in.dt_s) && in.dt_s >= 0.0 && in.dt_s <= p.max_dt_s;
  const Eigen::Vector3d omega_des =
      in.omega_des_D.allFinite() ? in.omega_des_D : Eigen::Vector3d::Zero();
  out.input_invalid = !force_valid || !dt_valid || !in.omega_des_D.allFinite();

  if (force_valid) {
    if (in.yaw_des_rad != heading_yaw_rad_) {  // the heading rarely changes: skip the sincos
      heading_yaw_rad_ = in.yaw_des_rad;
      heading_cos_ = std::cos(in.yaw_des_rad);
      heading_sin_ = std::sin(in.yaw_des_rad);
    }
    last_R_des_ = DesiredRotationForHeading(in.tau_p_i, heading_cos_, heading_sin_);
    // Only the part of tau_p along the current thrust axis -Z_D can be produced now.
    last_thrust_N_ = std::max(0.0, -in.tau_p_i.dot(R.col(2)));
  }
  Track(R, in.omega_D, omega_des, in.dt_s, dt_valid, &out);
  return out;
}

AttitudeCommand AttitudeController::StepSetpoint(const AttitudeSetpointInput& in) noexcept {
  const AttitudeParams& p = params_;
  AttitudeCommand out;
  if (!UsableState(in.q_i_D, in.omega_D, &out)) return out;
  const Eigen::Matrix3d R = in.q_i_D.normalized().toRotationMatrix();
  const bool setpoint_valid =
      IsUsableQuaternion(in.q_i_des) && std::isfinite(in.thrust_N) && in.thrust_N >= 0.0;
  const bool dt_valid = std::isfinite(in.dt_s) && in.dt_s >= 0.0 && in.dt_s <= p.max_dt_s;
  const Eigen::Vector3d omega_des =
      in.omega_des_D.allFinite() ? in.omega_des_D : Eigen::Vector3d::Zero();
  out.input_invalid = !setpoint_valid || !dt_valid || !in.omega_des_D.allFinite();
  if (setpoint_valid) {
    last_R_des_ = in.q_i_des.normalized().toRotationMatrix();
    last_thrust_N_ = in.thrust_N;
  }
  Track(R, in.omega_D, omega_des, in.dt_s, dt_valid, &out);
  return out;
}

void AttitudeController::Track(const Eigen::Matrix3d& R, const Eigen::Vector3d& omega_D,
                               const Eigen::Vector3d& omega_des, double dt_s, bool dt_valid,
                               AttitudeCommand* out) {
  const AttitudeParams& p = params_;
  const Eigen::Matrix3d& R_des = last_R_des_;
  out->e_R = AttitudeError(R, R_des);
  out->e_omega = omega_D;
  if (!omega_des.isZero()) out->e_omega -= R.transpose() * (R_des * omega_des);
  if (dt_valid && out->e_R.norm() <= p.integral_band) {
    const Eigen::Vector3d limit =
        p.max_integral_torque_Nm.cwiseQuotient(p.K_i_Nm_per_rad_s.cwiseMax(1e-12));
    integral_ = (integral_ + dt_s * out->e_R).cwiseMax(-limit).cwiseMin(limit);
  }
  const Eigen::Vector3d torque = -p.K_p_Nm_per_rad.cwiseProduct(out->e_R) -
                                 p.K_d_Nms_per_rad.cwiseProduct(out->e_omega) -
                                 p.K_i_Nm_per_rad_s.cwiseProduct(integral_);  // eq. (att_control)
  out->torque_D = torque.cwiseMax(-p.max_torque_Nm).cwiseMin(p.max_torque_Nm);
  out->thrust_N = last_thrust_N_;
  out->q_i_des = Eigen::Quaterniond(R_des);
}

}  // namespace cbfnav::core
