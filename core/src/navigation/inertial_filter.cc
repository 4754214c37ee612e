#include "cbfnav/core/navigation/inertial_filter.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "cbfnav/config/param_check.h"
#include "cbfnav/core/control/vehicle_state.h"
#include "cbfnav/core/navigation/relative_navigator.h"

namespace cbfnav::core {
namespace {

// P = (P + P^T) / 2 pair by pair: the same numbers as the expression, without its temporary
// and its transposed 16 x 16 pass (2.6 % of an ideal mission).
void Symmetrize(InertialFilter::Covariance* P) {
  for (int j = 1; j < InertialFilter::kStates; ++j) {
    for (int i = 0; i < j; ++i) {
      const double mean = 0.5 * ((*P)(i, j) + (*P)(j, i));
      (*P)(i, j) = mean;
      (*P)(j, i) = mean;
    }
  }
}

}  // namespace

std::string InertialFilterParams::Validate() const {
  return config::ParamCheck()
      .InRange("accel_noise_density", accel_noise_density, 1e-6, 10.0)
      .InRange("accel_bias_random_walk", accel_bias_random_walk, 0.0, 10.0)
      .InRange("heading_random_walk", heading_random_walk, 0.0, 1.0)
      .InRange("baro_bias_random_walk", baro_bias_random_walk, 0.0, 10.0)
      .InRange("accel_bias_turn_walk", accel_bias_turn_walk, 0.0, 10.0)
      .InRange("turn_spread_time_s", turn_spread_time_s, 0.0, 100.0)
      .InRange("covariance_period_s", covariance_period_s, 0.0, 0.1)
      .InRange("initial_velocity_sigma_mps", initial_velocity_sigma_mps, 1e-6, 100.0)
      .InRange("initial_accel_bias_sigma", initial_accel_bias_sigma, 1e-6, 100.0)
      .message();
}

InertialFilter::InertialFilter(const InertialFilterParams& params) : params_(params) {
  if (std::string why = params_.Validate(); !why.empty()) {
    throw std::invalid_argument("inertial filter: " + why);
  }
  Reset();
}

void InertialFilter::Reset() {
  x_.setZero();
  P_.setZero();
  pending_ = PendingPropagation{};
  last_heading_.setZero();  // no previous sample: the first step turns by nothing
  turn_rate_radps_ = 0.0;
  P_.block<3, 3>(kVelocity, kVelocity).diagonal().setConstant(
      params_.initial_velocity_sigma_mps * params_.initial_velocity_sigma_mps);
  P_.block<3, 3>(kBias, kBias).diagonal().setConstant(params_.initial_accel_bias_sigma *
                                                      params_.initial_accel_bias_sigma);
}

void InertialFilter::Predict(const Eigen::Vector3d& f_D, const Eigen::Matrix3d& R_N_D,
                             double dt_s) {
  // The mean: v' = R_N^D (f_D - b) + g_N (z-down: gravity along +z), y_F' = v (trapezoid).
  const Eigen::Vector3d v0 = x_.segment<3>(kVelocity);
  const Eigen::Vector3d a_N =
      R_N_D * (f_D - x_.segment<3>(kBias)) + Eigen::Vector3d(0.0, 0.0, kGravity_mps2);
  const Eigen::Vector3d v1 = v0 + a_N * dt_s;
  x_.segment<3>(kVelocity) = v1;
  for (int f = 0; f < kFrames; ++f) x_.segment<3>(FrameIndex(f)) += 0.5 * dt_s * (v0 + v1);
  x_(kHeight) -= 0.5 * dt_s * (v0.z() + v1.z());

  // The covariance's transition and noise accumulate (eq. in PendingPropagation), and are
  // applied every covariance_period_s: a 16 x 16 propagation per IMU step was the navigator's
  // largest cost at 1 kHz.
  PendingPropagation& q = pending_;
  q.C += dt_s * q.A;
  q.A += R_N_D * dt_s;
  q.T += dt_s;
  q.q_velocity += params_.accel_noise_density * params_.accel_noise_density * dt_s;
  q.Q_bias.diagonal().array() +=
      params_.accel_bias_random_walk * params_.accel_bias_random_walk * dt_s;
  q.q_heading += params_.heading_random_walk * params_.heading_random_walk * dt_s;
  q.q_baro += params_.baro_bias_random_walk * params_.baro_bias_random_walk * dt_s;
  AddTurnNoise(R_N_D, dt_s);
  if (q.T >= params_.covariance_period_s) PropagateCovariance();
}

void InertialFilter::PropagateCovariance() const {
  PendingPropagation& q = pending_;
  if (q.T == 0.0) return;  // nothing pending
  // P' = Phi (P + Q/2) Phi^T + Q/2: the steps' noise, spread over the period, propagated as if
  // it came at its middle (at its end, the velocity's variance from the turns' bias noise came
  // out short by period / (2 t), 0.2 % after 3 s). Phi = I + E with E sparse: rows first
  // (Phi P), then columns ((Phi P) Phi^T); a few hundred flops instead of two dense products.
  AddProcessNoise(0.5);
  // lazyProduct: a 3 x 3 by 3 x 16 product is below GEMM's size, and Eigen's heuristic sends it
  // there (3 + 16 + 3 > 20), at ten times the cost.
  const Eigen::Matrix<double, 3, kStates> P_v = P_.middleRows<3>(kVelocity);
  const Eigen::Matrix<double, 3, kStates> P_b = P_.middleRows<3>(kBias);
  P_.middleRows<3>(kVelocity) -= q.A.lazyProduct(P_b);
  const Eigen::Matrix<double, 3, kStates> dy = q.T * P_v - q.C.lazyProduct(P_b);
  for (int f = 0; f < kFrames; ++f) P_.middleRows<3>(FrameIndex(f)) += dy;
  P_.row(kHeight) += -q.T * P_v.row(2) + q.C.row(2).lazyProduct(P_b);
  const Eigen::Matrix<double, kStates, 3> A_v = P_.middleCols<3>(kVelocity);
  const Eigen::Matrix<double, kStates, 3> A_b = P_.middleCols<3>(kBias);
  P_.middleCols<3>(kVelocity) -= A_b.lazyProduct(q.A.transpose());
  const Eigen::Matrix<double, kStates, 3> dy_t = q.T * A_v - A_b.lazyProduct(q.C.transpose());
  for (int f = 0; f < kFrames; ++f) P_.middleCols<3>(FrameIndex(f)) += dy_t;
  P_.col(kHeight) += -q.T * A_v.col(2) + A_b.lazyProduct(q.C.row(2).transpose());

  AddProcessNoise(0.5);
  q = PendingPropagation{};
}

void InertialFilter::AddProcessNoise(double share) const {
  const PendingPropagation& q = pending_;
  P_.block<3, 3>(kVelocity, kVelocity).diagonal().array() += share * q.q_velocity;
  P_.block<3, 3>(kBias, kBias) += share * q.Q_bias;
  for (int f = 0; f < kFrames; ++f) {
    P_(FrameIndex(f) + 3, FrameIndex(f) + 3) += share * q.q_heading;
  }
  P_(kBaroOffset, kBaroOffset) += share * q.q_baro;
}

void InertialFilter::AddTurnNoise(const Eigen::Matrix3d& R_N_D, double dt_s) {
  // The angle turned about N's vertical since the last sample, from the body x axis's level
  // projection: |sin| of the angle between the two, which is the angle for the milliradians of
  // one IMU step (and needs no atan2 at 1 kHz).
  const Eigen::Vector2d heading_now(R_N_D(0, 0), R_N_D(1, 0));
  const double norms2 = heading_now.squaredNorm() * last_heading_.squaredNorm();
  const double cross = last_heading_.x() * heading_now.y() - last_heading_.y() * heading_now.x();
  const double turned = norms2 > 1e-12 ? std::abs(cross) / std::sqrt(norms2) : 0.0;
  last_heading_ = heading_now;
  if (params_.accel_bias_turn_walk <= 0.0 || dt_s <= 0.0) return;
  double spread_rad = turned;
  if (params_.turn_spread_time_s > 0.0) {
    const double a = std::min(1.0, dt_s / params_.turn_spread_time_s);
    turn_rate_radps_ += a * (turned / dt_s - turn_rate_radps_);
    spread_rad = turn_rate_radps_ * dt_s;
  }
  // The level axes of N, seen in D (I minus N's vertical in D, down_D down_D^T): the tilt's
  // acceleration error is horizontal.
  const Eigen::Vector3d down_D = R_N_D.row(2).transpose();
  const Eigen::Matrix3d level_D = Eigen::Matrix3d::Identity() - down_D * down_D.transpose();
  pending_.Q_bias +=
      (params_.accel_bias_turn_walk * params_.accel_bias_turn_walk * spread_rad) * level_D;
}

void InertialFilter::UpdateBarometer(double altitude_m, double sigma_m) {
  PropagateCovariance();
  // H picks h + b_h.
  const Eigen::Matrix<double, kStates, 1> PHt = P_.col(kHeight) + P_.col(kBaroOffset);
  const double S = PHt(kHeight) + PHt(kBaroOffset) + sigma_m * sigma_m;
  const Eigen::Matrix<double, kStates, 1> K = PHt / S;
  x_ += K * (altitude_m - x_(kHeight) - x_(kBaroOffset));
  P_ -= K * PHt.transpose();
  Symmetrize(&P_);
}

void InertialFilter::UpdateVelocity(const Eigen::Vector3d& v_N, double sigma_mps) {
  PropagateCovariance();
  const Eigen::Matrix3d S = P_.block<3, 3>(kVelocity, kVelocity) +
                            Eigen::Matrix3d::Identity() * (sigma_mps * sigma_mps);
  const Eigen::Matrix<double, kStates, 3> K =
      P_.middleCols<3>(kVelocity) * S.llt().solve(Eigen::Matrix3d::Identity());
  x_ += K * (v_N - x_.segment<3>(kVelocity));
  P_ -= K * P_.middleRows<3>(kVelocity);
  Symmetrize(&P_);
}

void InertialFilter::StartFrame(int f, const Eigen::Vector3d& y_N, double psi_rad,
                                const Eigen::Matrix3d& R_y, double var_psi) {
  PropagateCovariance();
  const int i = FrameIndex(f);
  x_.segment<3>(i) = y_N;
  x_(i + 3) = WrapAngle(psi_rad);
  P_.middleRows<4>(i).setZero();
  P_.middleCols<4>(i).setZero();
  P_.block<3, 3>(i, i) = R_y;
  P_(i + 3, i + 3) = var_psi;
}

namespace {

// The measurement's innovation and its covariance S = H P H^T + R for frame rows i..i+3.
struct Innovation {
  Eigen::Vector4d r;
  Eigen::Matrix4d S;
};

Innovation InnovationOf(const InertialFilter::State& x, const InertialFilter::Covariance& P,
                        int i, const Eigen::Vector3d& y_N, double psi_rad,
                        const Eigen::Matrix3d& R_y, double var_psi) {
  Innovation in;
  in.r.head<3>() = y_N - x.segment<3>(i);
  in.r(3) = WrapAngle(psi_rad - x(i + 3));
  in.S = P.block<4, 4>(i, i);
  in.S.topLeftCorner<3, 3>() += R_y;
  in.S(3, 3) += var_psi;
  return in;
}

}  // namespace

double InertialFilter::InnovationNis(int f, const Eigen::Vector3d& y_N, double psi_rad,
                                     const Eigen::Matrix3d& R_y, double var_psi) const {
  const Innovation in =
      InnovationOf(x_, covariance(), FrameIndex(f), y_N, psi_rad, R_y, var_psi);
  return in.r.dot(in.S.llt().solve(in.r));
}

void InertialFilter::UpdateFrame(int f, const Eigen::Vector3d& y_N, double psi_rad,
                                 const Eigen::Matrix3d& R_y, double var_psi) {
  PropagateCovariance();
  const int i = FrameIndex(f);
  const Innovation in = InnovationOf(x_, P_, i, y_N, psi_rad, R_y, var_psi);
  const Eigen::Matrix<double, kStates, 4> K =
      P_.middleCols<4>(i) * in.S.llt().solve(Eigen::Matrix4d::Identity());
  x_ += K * in.r;
  x_(i + 3) = WrapAngle(x_(i + 3));
  P_ -= K * in.S * K.transpose();
  Symmetrize(&P_);
}

}  // namespace cbfnav::core
