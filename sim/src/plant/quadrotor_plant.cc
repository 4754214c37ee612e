#include "cbfnav/sim/plant/quadrotor_plant.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cbfnav/core/control/quad_x_mixer.h"
#include "cbfnav/core/control/vehicle_state.h"

namespace cbfnav::sim {
namespace {

// State layout: p (3), v (3), q = [w, x, y, z] (4), omega (3), rotor speeds (4).
constexpr int kP = 0;
constexpr int kV = 3;
constexpr int kQ = 6;
constexpr int kW = 10;
constexpr int kRotor = 13;

// Below this a state component is physically zero in SI units, and its products (up to cubes,
// e.g. c_quad |v| v) stay far from the denormal range (< 2.2e-308).
constexpr double kFlushBelow = 1e-60;

// R of q = [w, x, y, z] / |q|: an RK4 stage's q is not unit, and s = 2 / |q|^2 spares the
// normalization's square root and four divisions.
Eigen::Matrix3d RotationOfUnnormalized(const Eigen::Vector4d& q) {
  const double s = 2.0 / q.squaredNorm();
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  Eigen::Matrix3d R;
  R << 1.0 - s * (y * y + z * z), s * (x * y - w * z), s * (x * z + w * y),  //
      s * (x * y + w * z), 1.0 - s * (x * x + z * z), s * (y * z - w * x),    //
      s * (x * z - w * y), s * (y * z + w * x), 1.0 - s * (x * x + y * y);
  return R;
}

}  // namespace

QuadrotorPlant::QuadrotorPlant(const QuadrotorParams& params, const World& world)
    : params_(params), world_(&world), contact_(params.gear, world) {
  if (const std::string why = params.Validate(); !why.empty()) {
    throw std::invalid_argument("QuadrotorParams: " + why);
  }
  const RotorParams& r = params.rotor;
  allocation_ = core::QuadXAllocation(
      params.arm_m, r.torque_coefficient_Nm_per_radps2 / r.thrust_coefficient_N_per_radps2);
  inertia_ = params.inertia_kgm2;
  inverse_inertia_ = params.inertia_kgm2.cwiseInverse();
  inverse_mass_ = 1.0 / params.mass_kg;
  inverse_lag_up_ = 1.0 / r.time_constant_up_s;
  inverse_lag_down_ = 1.0 / r.time_constant_down_s;
  dt_s_ = params.dt_s();
  Reset(PlantState{});
}

void QuadrotorPlant::Reset(const PlantState& state, double t_s) {
  state_ = state;
  state_.q_W_D.normalize();
  t_s_ = t_s;
  contact_.Reset(state_.p_W_D, state_.q_W_D.toRotationMatrix());
  invalid_commands_ = 0;
  // At rest, as it is reset (a state given in flight reads as a 1 g hover for its first step).
  specific_force_D_ = state_.q_W_D.conjugate() * core::GravityVector();
}

void QuadrotorPlant::SetExternalWrench(const Eigen::Vector3d& force_W,
                                       const Eigen::Vector3d& torque_D) {
  external_force_W_ = force_W;
  external_torque_D_ = torque_D;
}

PlantState QuadrotorPlant::RestingState(double x_W, double y_W, double surface_z_W,
                                        double yaw_rad) const {
  PlantState s;
  s.p_W_D = {x_W, y_W, surface_z_W - FootDepth_m(params_)};
  s.q_W_D = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ());
  return s;
}

double QuadrotorPlant::FootDepth_m(const QuadrotorParams& params) {
  double depth = 0.0;
  for (const Eigen::Vector3d& foot : params.gear.feet_D) depth = std::max(depth, foot.z());
  return depth;
}

double QuadrotorPlant::HoverRotorSpeed_radps() const {
  return std::sqrt(params_.mass_kg * core::kGravity_mps2 /
                   (4.0 * params_.rotor.thrust_coefficient_N_per_radps2));
}

QuadrotorPlant::StateVector QuadrotorPlant::Derivative(const StateVector& x,
                                                       const Eigen::Vector4d& cmd,
                                                       const Eigen::Vector3d& wind_W) const {
  const RotorParams& rotor = params_.rotor;
  const DragParams& drag = params_.drag;
  const Eigen::Vector3d v = x.segment<3>(kV);
  const Eigen::Vector3d w = x.segment<3>(kW);
  const Eigen::Vector4d speed = x.segment<4>(kRotor);
  const Eigen::Matrix3d R = RotationOfUnnormalized(x.segment<4>(kQ));

  // Rotors: [T; tau] = A f, f = k_f w^2 (eq. force_map: F = [0, 0, -T] in D).
  const Eigen::Vector4d wrench =
      allocation_ * (rotor.thrust_coefficient_N_per_radps2 * speed.cwiseAbs2());
  const Eigen::Vector3d v_air_D = R.transpose() * (v - wind_W);
  Eigen::Vector3d force_D =
      -(drag.linear_Ns_per_m + drag.quadratic_Ns2_per_m2.cwiseProduct(v_air_D.cwiseAbs()))
           .cwiseProduct(v_air_D);
  force_D.z() -= wrench[0];
  const ContactWrench contact = contact_.Wrench(x.segment<3>(kP), R, v, w);
  const Eigen::Vector3d torque_D = wrench.tail<3>() + contact.torque_D + external_torque_D_ -
                                   drag.rotational_Nms_per_rad.cwiseProduct(w) -
                                   w.cross(inertia_.cwiseProduct(w));

  StateVector dx;
  dx.segment<3>(kP) = v;
  // eq. (p_tau): p'' = tau_p / m - G, with -G = +9.81 z (z-down).
  dx.segment<3>(kV) = (R * force_D + contact.force_W + external_force_W_) * inverse_mass_ -
                      core::GravityVector();
  dx[kQ] = -0.5 * (x[kQ + 1] * w.x() + x[kQ + 2] * w.y() + x[kQ + 3] * w.z());
  dx[kQ + 1] = 0.5 * (x[kQ] * w.x() + x[kQ + 2] * w.z() - x[kQ + 3] * w.y());
  dx[kQ + 2] = 0.5 * (x[kQ] * w.y() + x[kQ + 3] * w.x() - x[kQ + 1] * w.z());
  dx[kQ + 3] = 0.5 * (x[kQ] * w.z() + x[kQ + 1] * w.y() - x[kQ + 2] * w.x());
  dx.segment<3>(kW) = inverse_inertia_.cwiseProduct(torque_D);  // eq. (q_tau)
  for (int i = 0; i < 4; ++i) {
    dx[kRotor + i] = (cmd[i] - speed[i]) * (cmd[i] > speed[i] ? inverse_lag_up_ : inverse_lag_down_);
  }
  return dx;
}

void QuadrotorPlant::Step(const Eigen::Vector4d& rotor_speed_cmd_radps,
                          const Eigen::Vector3d& wind_W) {
  Eigen::Vector4d cmd;
  for (int i = 0; i < 4; ++i) {
    double c = rotor_speed_cmd_radps[i];
    if (!std::isfinite(c)) {
      c = 0.0;
      ++invalid_commands_;
    }
    cmd[i] = std::clamp(c, params_.rotor.min_speed_radps, params_.rotor.max_speed_radps);
  }
  Eigen::Vector3d wind = wind_W.allFinite() ? wind_W : Eigen::Vector3d::Zero();
  if (params_.flush_denormals) {  // inputs held over the step would feed every stage
    cmd = (cmd.array().abs() < kFlushBelow).select(0.0, cmd);
    wind = (wind.array().abs() < kFlushBelow).select(0.0, wind);
  }

  StateVector x;
  x << state_.p_W_D, state_.v_W, state_.q_W_D.w(), state_.q_W_D.vec(), state_.omega_D,
      state_.rotor_speed_radps;
  const double h = dt_s_;
  const StateVector k1 = Derivative(x, cmd, wind);
  const StateVector k2 = Derivative(x + 0.5 * h * k1, cmd, wind);
  const StateVector k3 = Derivative(x + 0.5 * h * k2, cmd, wind);
  const StateVector k4 = Derivative(x + h * k3, cmd, wind);
  x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  if (params_.flush_denormals) x = (x.array().abs() < kFlushBelow).select(0.0, x);

  const Eigen::Vector3d v_before = state_.v_W;
  const Eigen::Quaterniond q_before = state_.q_W_D;
  state_.p_W_D = x.segment<3>(kP);
  state_.v_W = x.segment<3>(kV);
  state_.q_W_D = Eigen::Quaterniond(x[kQ], x[kQ + 1], x[kQ + 2], x[kQ + 3]).normalized();
  // What an accelerometer averaging over the step reads: the mean acceleration less gravity
  // (z-down: g = +9.81 z), in the body axes of mid-step.
  const Eigen::Vector3d specific_force_W =
      (state_.v_W - v_before) / h + core::GravityVector();
  // Halfway between two unit quaternions (same hemisphere: a 1 ms step turns by milliradians),
  // the slerp is their normalized sum, without its acos and sines.
  const Eigen::Quaterniond q_mid(
      (q_before.coeffs() + state_.q_W_D.coeffs() *
                               (q_before.coeffs().dot(state_.q_W_D.coeffs()) < 0.0 ? -1.0 : 1.0))
          .normalized());
  specific_force_D_ = q_mid.conjugate() * specific_force_W;
  state_.omega_D = x.segment<3>(kW);
  state_.rotor_speed_radps = x.segment<4>(kRotor).cwiseMax(0.0);
  t_s_ += h;
  contact_.Update(t_s_, state_.p_W_D, state_.q_W_D.toRotationMatrix(), v_before);
}

}  // namespace cbfnav::sim
