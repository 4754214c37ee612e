#include "cbfnav/core/navigation/relative_navigator.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "cbfnav/config/param_check.h"

namespace cbfnav::core {
namespace {

int IndexOf(RobotFrame frame) { return frame == RobotFrame::kBase ? 0 : 1; }

bool IsFinite(const ImuSample& s) {
  return std::isfinite(s.stamp_s) && s.specific_force_D.allFinite() && s.omega_D.allFinite() &&
         s.q_N_D.coeffs().allFinite() && s.q_N_D.norm() > 0.5 &&
         (!s.v_N.has_value() || (s.v_N->allFinite() && std::isfinite(s.v_N_sigma_mps))) &&
         (!s.baro_altitude_m.has_value() ||
          (std::isfinite(*s.baro_altitude_m) && std::isfinite(s.baro_sigma_m)));
}

}  // namespace

double WrapAngle(double angle_rad) { return std::remainder(angle_rad, 2.0 * std::numbers::pi); }

double HeadingOf(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

Eigen::Matrix3d YawRotation(double yaw_rad) {
  return Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

std::string RelativeNavigatorParams::Validate() const {
  if (std::string why = filter.Validate(); !why.empty()) return "filter." + why;
  return config::ParamCheck()
      .InRange("innovation_gate_nis", innovation_gate_nis, 0.0, 1e6)
      .InRange("attitude_sigma_rad", attitude_sigma_rad, 0.0, 0.5)
      .InRange("min_position_sigma_m", min_position_sigma_m, 1e-5, 1.0)
      .InRange("min_heading_sigma_rad", min_heading_sigma_rad, 1e-5, 1.0)
      .message();
}

RelativeNavigator::RelativeNavigator(const RelativeNavigatorParams& params)
    : params_(params), filter_(params.filter) {
  if (std::string why = params_.Validate(); !why.empty()) {
    throw std::invalid_argument("navigation: " + why);
  }
}

void RelativeNavigator::Reset() {
  filter_.Reset();
  newest_ = -1;
  size_ = 0;
  latest_imu_ = ImuSample{};
  tracks_ = {};
  rejected_ = 0;
  invalid_ = 0;
  out_of_order_ = 0;
  rejected_imu_ = 0;
}

bool RelativeNavigator::AddImu(const ImuSample& imu, bool at_rest) {
  // A broken sample must not poison the filter or the attitude loop: the last good one stands.
  if (!IsFinite(imu)) {
    ++rejected_imu_;
    return false;
  }
  ImuRecord record;
  record.stamp_s = imu.stamp_s;
  record.q_N_D = imu.q_N_D.normalized();
  if (size_ > 0) {
    const ImuRecord& last = history_[newest_];
    const double dt = imu.stamp_s - last.stamp_s;
    if (dt < 0.0) {
      ++rejected_imu_;
      return false;
    }
    const Eigen::Vector3d v0 = filter_.v_N();
    filter_.Predict(imu.specific_force_D, record.q_N_D.toRotationMatrix(), dt);
    // The dead-reckoned path, which relates a late pose to now (trapezoid, as the filter).
    record.s_N = last.s_N + 0.5 * dt * (v0 + filter_.v_N());
  }
  if (imu.v_N.has_value()) filter_.UpdateVelocity(*imu.v_N, std::max(imu.v_N_sigma_mps, 1e-4));
  if (imu.baro_altitude_m.has_value()) {
    filter_.UpdateBarometer(*imu.baro_altitude_m, std::max(imu.baro_sigma_m, 1e-3));
  }
  // Standing still, the feet's micro-motion stays well below a millimetre per second.
  if (at_rest) filter_.UpdateVelocity(Eigen::Vector3d::Zero(), 1e-3);
  newest_ = (newest_ + 1) % kHistory;
  history_[newest_] = record;
  if (size_ < kHistory) ++size_;
  latest_imu_ = imu;
  latest_imu_.q_N_D = record.q_N_D;
  return true;
}

const RelativeNavigator::ImuRecord& RelativeNavigator::RecordAt(double stamp_s) const {
  // Newest first: latency is short, so the record is near the end.
  for (int k = 0; k < size_; ++k) {
    const ImuRecord& r = history_[(newest_ - k + kHistory) % kHistory];
    if (r.stamp_s <= stamp_s) return r;
  }
  return history_[(newest_ - size_ + 1 + kHistory) % kHistory];  // older than the history
}

Eigen::Matrix3d RelativeNavigator::R_F_N(int f) const {
  return tracks_[f].seen ? YawRotation(filter_.heading_rad(f)) : Eigen::Matrix3d::Identity();
}

RelativeNavigator::Fusion RelativeNavigator::Update(int f, const FramePose& pose,
                                                    double stamp_s) {
  if (!pose.valid) return Fusion::kNothing;
  if (!pose.p_D_F.allFinite() || !pose.q_D_F.coeffs().allFinite() || pose.q_D_F.norm() < 0.5 ||
      !std::isfinite(stamp_s)) {
    return Fusion::kInvalid;
  }
  if (size_ == 0) return Fusion::kNothing;  // no IMU yet to place it with
  // Stamp order: a pose older than the newest fused one would move the estimate back in time.
  // One older than the IMU history cannot be placed.
  FrameTrack& track = tracks_[f];
  const double oldest_imu_s = history_[(newest_ - size_ + 1 + kHistory) % kHistory].stamp_s;
  if ((track.seen && stamp_s <= track.stamp_s) || (size_ == kHistory && stamp_s < oldest_imu_s)) {
    return Fusion::kOutOfOrder;
  }
  // The measurement in N at its exposure time, then moved to now along the dead-reckoned path:
  // y_F = p_N^D - p_N^F = -R_N^D p_D^F.
  const ImuRecord& then = RecordAt(stamp_s);
  const ImuRecord& now = history_[newest_];
  const Eigen::Matrix3d R_N_D = then.q_N_D.toRotationMatrix();
  const Eigen::Vector3d y_N = -R_N_D * pose.p_D_F + (now.s_N - then.s_N);
  const Eigen::Matrix3d R_F_D = pose.q_D_F.normalized().conjugate().toRotationMatrix();
  const double psi = HeadingOf(R_F_D * R_N_D.transpose());  // of R_F^N
  // Its noise: the pose's own, rotated into N, with floors, plus what the flight controller's
  // tilt error makes of the range, plus the velocity's uncertainty over the latency.
  const double range = pose.p_D_F.norm();
  const double latency = std::max(0.0, now.stamp_s - stamp_s);
  const Eigen::Matrix3d covariance_D = pose.covariance.allFinite()
                                           ? Eigen::Matrix3d(pose.covariance.topLeftCorner<3, 3>())
                                           : Eigen::Matrix3d::Zero();
  Eigen::Matrix3d R_y = R_N_D * covariance_D * R_N_D.transpose() +
                        filter_.velocity_covariance() * (latency * latency);
  const double floor_m = params_.min_position_sigma_m;
  const double tilt_m = range * params_.attitude_sigma_rad;
  R_y.diagonal().array() += floor_m * floor_m + tilt_m * tilt_m;
  const double var_psi = std::max(pose.covariance.allFinite() ? pose.covariance(5, 5) : 0.0,
                                  params_.min_heading_sigma_rad * params_.min_heading_sigma_rad);

  if (!track.seen) {
    filter_.StartFrame(f, y_N, psi, R_y, var_psi);
  } else {
    const bool gated = params_.innovation_gate_nis > 0.0 &&
                       filter_.InnovationNis(f, y_N, psi, R_y, var_psi) >
                           params_.innovation_gate_nis;
    if (gated && ++track.consecutive_rejections < kReinitializeAfter) return Fusion::kOutlier;
    // Several disagreeing poses in a row: the track, not the markers, was wrong. Start over.
    if (gated) {
      filter_.StartFrame(f, y_N, psi, R_y, var_psi);
    } else {
      filter_.UpdateFrame(f, y_N, psi, R_y, var_psi);
    }
  }
  track.consecutive_rejections = 0;
  track.seen = true;
  track.measured = true;
  track.stamp_s = stamp_s;
  return Fusion::kFused;
}

bool RelativeNavigator::AssumeFrame(RobotFrame frame, const FramePose& pose_D_F, double stamp_s) {
  const int f = IndexOf(frame);
  if (tracks_[f].seen || size_ == 0 || stamp_s > history_[newest_].stamp_s) return false;
  if (Update(f, pose_D_F, stamp_s) != Fusion::kFused) return false;
  tracks_[f].measured = false;
  return true;
}

bool RelativeNavigator::AddPose(const RelativePoseMeasurement& m) {
  bool accepted = true;
  for (auto [f, pose] : {std::pair{0, &m.base}, std::pair{1, &m.target}}) {
    switch (Update(f, *pose, m.stamp_s)) {
      case Fusion::kFused:
      case Fusion::kNothing:
        continue;
      case Fusion::kOutlier:
        ++rejected_;
        break;
      case Fusion::kInvalid:
        ++invalid_;
        break;
      case Fusion::kOutOfOrder:
        ++out_of_order_;
        break;
    }
    accepted = false;
  }
  return accepted;
}

std::optional<StampedFramePose> RelativeNavigator::Frame(RobotFrame frame) const {
  const int f = IndexOf(frame);
  if (!tracks_[f].seen || size_ == 0) return std::nullopt;
  const Eigen::Matrix3d R_D_N = history_[newest_].q_N_D.toRotationMatrix().transpose();
  StampedFramePose out;
  out.stamp_s = tracks_[f].stamp_s;
  out.pose = PoseNow(f, R_D_N);
  out.from_markers = tracks_[f].measured;
  const Eigen::Matrix3d P_y = PositionCovarianceN(frame);
  out.pose.covariance.setZero();
  out.pose.covariance.topLeftCorner<3, 3>() = R_D_N * P_y * R_D_N.transpose();
  const double var_tilt = params_.attitude_sigma_rad * params_.attitude_sigma_rad;
  out.pose.covariance.bottomRightCorner<3, 3>().diagonal() << var_tilt, var_tilt,
      filter_.heading_variance(f);
  // The closed-form 3 x 3 eigenvalues: a third of the iterative solver's time, and the mission
  // reads this every position step for both frames.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen;
  eigen.computeDirect(P_y, Eigen::EigenvaluesOnly);
  out.position_sigma_m = std::sqrt(std::max(eigen.eigenvalues().maxCoeff(), 0.0));
  return out;
}

std::optional<Eigen::Vector3d> RelativeNavigator::PositionInFrame(RobotFrame frame) const {
  const int f = IndexOf(frame);
  if (!tracks_[f].seen || size_ == 0) return std::nullopt;
  return PoseNow(f, history_[newest_].q_N_D.toRotationMatrix().transpose()).p_F_D();
}

FramePose RelativeNavigator::PoseNow(int f, const Eigen::Matrix3d& R_D_N) const {
  FramePose pose;
  pose.valid = true;
  pose.q_D_F = Eigen::Quaterniond(Eigen::Matrix3d(R_D_N * R_F_N(f).transpose()));
  pose.p_D_F = -R_D_N * filter_.y_N(f);
  return pose;
}

Eigen::Matrix3d RelativeNavigator::PositionCovarianceN(RobotFrame frame) const {
  const int f = IndexOf(frame);
  if (!tracks_[f].seen) return Eigen::Matrix3d::Zero();
  // A tilt dphi about N's level axes moves the measured y_F by dphi x y_F. The filter took it as
  // white noise on each pose, but it holds for many of them, so its share is added back whole.
  const Eigen::Vector3d y = filter_.y_N(f);
  Eigen::Matrix<double, 3, 2> J;  // d(dphi x y) / d(dphi_x, dphi_y): -[y]x, first two columns
  J << 0.0, y.z(), -y.z(), 0.0, y.y(), -y.x();
  const double var_tilt = params_.attitude_sigma_rad * params_.attitude_sigma_rad;
  return filter_.position_covariance(f) + var_tilt * J * J.transpose();
}

InertialState RelativeNavigator::StateIn(RobotFrame frame) const {
  // At the attitude loop's 1 kHz: the heading's rotation as a quaternion (one sincos), and the
  // attitude by a quaternion product, not through a matrix and back.
  const int f = IndexOf(frame);
  Eigen::Quaterniond q_F_N = Eigen::Quaterniond::Identity();
  if (tracks_[f].seen) {
    const double half = 0.5 * filter_.heading_rad(f);
    q_F_N = Eigen::Quaterniond(std::cos(half), 0.0, 0.0, std::sin(half));
  }
  InertialState s;
  s.stamp_s = latest_imu_.stamp_s;
  s.v_i = q_F_N * filter_.v_N();
  s.q_i_D = (q_F_N * latest_imu_.q_N_D).normalized();
  s.omega_D = latest_imu_.omega_D;
  return s;
}

std::optional<double> RelativeNavigator::HeadingOffset(RobotFrame frame) const {
  const int f = IndexOf(frame);
  return tracks_[f].seen ? std::optional<double>(filter_.heading_rad(f)) : std::nullopt;
}

}  // namespace cbfnav::core
