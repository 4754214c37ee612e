#include "cbfnav/core/control/adaptive_velocity_controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cbfnav/config/param_check.h"
#include "cbfnav/core/control/vehicle_state.h"

namespace cbfnav::core {

AdaptiveVelocityParams AdaptiveVelocityParams::Paper() { return {}; }

AdaptiveVelocityParams AdaptiveVelocityParams::Tuned() {
  AdaptiveVelocityParams p;
  p.eta_m_per_s = 0.01;
  p.gamma_d = 30.0;
  p.eta_d_per_s = 0.01;
  p.gain_reference_mass_kg = 2.0;
  return p;
}

std::string AdaptiveVelocityParams::Validate() const {
  return config::ParamCheck()
      .Positive("K_v_Ns_per_m", K_v_Ns_per_m)
      .NonNegative("eta_kappa_per_s", eta_kappa_per_s)
      .NonNegative("eta_m_per_s", eta_m_per_s)
      .NonNegative("gamma_kappa", gamma_kappa)
      .NonNegative("gamma_m", gamma_m)
      .Positive("kappa0_N", kappa0_N)
      .Positive("m0_kg", m0_kg)
      .Positive("kappa_max_N", kappa_max_N)
      .Positive("m_min_kg", m_min_kg)
      .Positive("m_max_kg", m_max_kg)
      .Require(m_min_kg <= m0_kg && m0_kg <= m_max_kg, "m_min_kg <= m0_kg <= m_max_kg")
      .Require(kappa0_N <= kappa_max_N, "kappa0_N <= kappa_max_N")
      .Positive("boundary_layer_mps", boundary_layer_mps)
      .NonNegative("gamma_d", gamma_d)
      .NonNegative("eta_d_per_s", eta_d_per_s)
      .NonNegative("d_max_N", d_max_N)
      .Positive("max_thrust_N", max_thrust_N)
      .Positive("min_thrust_N", min_thrust_N)
      .Require(min_thrust_N < max_thrust_N, "min_thrust_N < max_thrust_N")
      .InRange("max_tilt_rad", max_tilt_rad, 0.0, 1.4)
      .Positive("max_dt_s", max_dt_s)
      .InRange("gain_reference_mass_kg", gain_reference_mass_kg, 0.0, 100.0)
      .InRange("gain_scale_min", gain_scale_min, 0.1, 1.0)
      .InRange("gain_scale_max", gain_scale_max, 1.0, 10.0)
      .message();
}

double AdaptiveVelocityController::HorizontalGainScale() const {
  const double reference = params_.gain_reference_mass_kg;
  if (reference <= 0.0) return 1.0;
  return std::clamp(m_hat_ / reference, params_.gain_scale_min, params_.gain_scale_max);
}

Eigen::Vector3d SmoothedUnit(const Eigen::Vector3d& e, double delta) {
  return e / std::sqrt(e.squaredNorm() + delta * delta);
}

namespace {

Eigen::Vector3d LimitWithTanTilt(const Eigen::Vector3d& tau_i, double min_thrust_N,
                                 double max_thrust_N, double tan_max_tilt,
                                 ThrustSaturation* saturation) {
  const double up_wanted = -tau_i.z();  // z-down: the upward part of the force is -z
  const double up = std::clamp(up_wanted, min_thrust_N, max_thrust_N);
  Eigen::Vector2d horizontal = tau_i.head<2>();
  const double max_horizontal =
      std::min(up * tan_max_tilt, std::sqrt(max_thrust_N * max_thrust_N - up * up));
  saturation->raised = up > up_wanted;
  saturation->cut = up < up_wanted;
  if (const double norm = horizontal.norm(); norm > max_horizontal) {
    horizontal *= max_horizontal / norm;
    saturation->cut = true;
  }
  return {horizontal.x(), horizontal.y(), -up};
}

}  // namespace

Eigen::Vector3d LimitThrustVector(const Eigen::Vector3d& tau_i, double min_thrust_N,
                                  double max_thrust_N, double max_tilt_rad,
                                  ThrustSaturation* saturation) {
  return LimitWithTanTilt(tau_i, min_thrust_N, max_thrust_N, std::tan(max_tilt_rad), saturation);
}

AdaptiveVelocityController::AdaptiveVelocityController(const AdaptiveVelocityParams& params)
    : params_(params), tan_max_tilt_(std::tan(params.max_tilt_rad)) {
  if (const std::string why = params.Validate(); !why.empty()) {
    throw std::invalid_argument("AdaptiveVelocityParams: " + why);
  }
  Reset();
}

void AdaptiveVelocityController::Reset() {
  kappa_hat_ = params_.kappa0_N;
  m_hat_ = params_.m0_kg;
  d_hat_.setZero();
}

void AdaptiveVelocityController::ChangeFrame(const Eigen::Matrix3d& R_new_old) noexcept {
  if (!R_new_old.allFinite()) return;  // keep the estimate rather than lose it to a bad frame
  d_hat_ = (R_new_old * Eigen::Vector3d(d_hat_.x(), d_hat_.y(), 0.0)).head<2>();
}

VelocityCommand AdaptiveVelocityController::Step(const Eigen::Vector3d& v_i,
                                                 const Eigen::Vector3d& v_des_i,
                                                 double dt_s) noexcept {
  const AdaptiveVelocityParams& p = params_;
  const Eigen::Vector3d G = GravityVector();
  VelocityCommand out;
  ThrustSaturation saturation;
  const bool valid = v_i.allFinite() && v_des_i.allFinite() && std::isfinite(dt_s) &&
                     dt_s >= 0.0 && dt_s <= p.max_dt_s;
  if (!valid) {
    out.input_invalid = true;
    out.tau_p_i =
        LimitWithTanTilt(m_hat_ * G, p.min_thrust_N, p.max_thrust_N, tan_max_tilt_, &saturation);
  } else {
    const Eigen::Vector3d e = v_i - v_des_i;  // eq. (error)
    const double scale = HorizontalGainScale();
    Eigen::Vector3d K_v = p.K_v_Ns_per_m;
    K_v.head<2>() *= scale;
    Eigen::Vector3d tau = -K_v.cwiseProduct(e) -
                          kappa_hat_ * SmoothedUnit(e, p.boundary_layer_mps) +
                          m_hat_ * G;  // eq. (pos_control)
    tau.head<2>() += d_hat_;
    out.e_i = e;
    out.tau_p_i =
        LimitWithTanTilt(tau, p.min_thrust_N, p.max_thrust_N, tan_max_tilt_, &saturation);

    double kappa_dot = p.gamma_kappa * e.norm() - p.eta_kappa_per_s * kappa_hat_;  // eq. (kappa)
    double m_dot = -p.gamma_m * e.dot(G) - p.eta_m_per_s * m_hat_;                 // eq. (hatM)
    Eigen::Vector2d d_dot = -p.gamma_d * scale * e.head<2>() - p.eta_d_per_s * d_hat_;
    // Anti-windup: adapting further into a limit the rotors cannot pass only winds up.
    if (saturation.cut) {
      kappa_dot = std::min(kappa_dot, 0.0);
      m_dot = std::min(m_dot, 0.0);
      if (d_dot.dot(d_hat_) > 0.0) d_dot.setZero();
    }
    if (saturation.raised) m_dot = std::max(m_dot, 0.0);
    kappa_hat_ = std::clamp(kappa_hat_ + dt_s * kappa_dot, 0.0, p.kappa_max_N);
    m_hat_ = std::clamp(m_hat_ + dt_s * m_dot, p.m_min_kg, p.m_max_kg);
    d_hat_ += dt_s * d_dot;
    if (const double norm = d_hat_.norm(); norm > p.d_max_N) d_hat_ *= p.d_max_N / norm;
  }
  out.saturated = saturation.any();
  out.kappa_hat_N = kappa_hat_;
  out.m_hat_kg = m_hat_;
  out.d_hat_N = d_hat_;
  return out;
}

}  // namespace cbfnav::core
