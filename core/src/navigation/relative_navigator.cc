#include "cbfnav/core/navigation/relative_navigator.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "cbfnav/core/common/param_check.h"

namespace cbfnav::core {
double WrapAngle(double angle_rad) { return std::remainder(angle_rad, 2.0 * std::numbers::pi); }

double HeadingOf(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

Eigen::Matrix3d YawRotation(double yaw_rad) {
  return Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

std::string RelativeNavigatorParams::Validate() const {
  return ParamCheck()
      .NonNegative("heading_time_constant_s", heading_time_constant_s)
      .NonNegative("max_innovation_m", max_innovation_m)
      .message();
}

RelativeNavigator::RelativeNavigator(const RelativeNavigatorParams& params) : params_(params) {
  if (std::string why = params_.Validate(); !why.empty()) {
    throw std::invalid_argument("navigation: " + why);
  }
}

void RelativeNavigator::Reset() {
  newest_ = -1;
  size_ = 0;
  latest_imu_ = InertialState{};
  base_ = FrameTrack{};
  target_ = FrameTrack{};
  rejected_ = 0;
  invalid_ = 0;
  out_of_order_ = 0;
  rejected_imu_ = 0;
}

bool RelativeNavigator::AddImu(const InertialState& imu_N) {
  // A broken sample must not poison the dead reckoning or the attitude loop: the last good one
  // stands.
  if (!imu_N.v_i.allFinite() || !imu_N.q_i_D.coeffs().allFinite() || !imu_N.omega_D.allFinite() ||
      !std::isfinite(imu_N.stamp_s) || imu_N.q_i_D.norm() < 0.5) {
    ++rejected_imu_;
    return false;
  }
  ImuRecord record;
  record.stamp_s = imu_N.stamp_s;
  record.q_N_D = imu_N.q_i_D.normalized();
  if (size_ > 0) {
    const ImuRecord& last = history_[newest_];
    const double dt = imu_N.stamp_s - last.stamp_s;
    if (dt < 0.0) {
      ++rejected_imu_;
      return false;
    }
    // Trapezoidal integration of the velocity: the dead-reckoned position in N.
    record.s_N = last.s_N + 0.5 * dt * (latest_imu_.v_i + imu_N.v_i);
  }
  newest_ = (newest_ + 1) % kHistory;
  history_[newest_] = record;
  if (size_ < kHistory) ++size_;
  latest_imu_ = imu_N;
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

Eigen::Matrix3d RelativeNavigator::R_F_N(const FrameTrack& track) const {
  return YawRotation(track.heading_rad);
}

RelativeNavigator::Fusion RelativeNavigator::Update(FrameTrack* track, const FramePose& pose,
                                                    double stamp_s) {
  if (!pose.valid) return Fusion::kNothing;
  if (!pose.p_D_F.allFinite() || !pose.q_D_F.coeffs().allFinite() || pose.q_D_F.norm() < 0.5 ||
      !std::isfinite(stamp_s)) {
    return Fusion::kInvalid;
  }
  if (size_ == 0) return Fusion::kNothing;  // no IMU yet to place it with
  // Stamp order: a pose older than the newest fused one adds nothing (the position restarts from
  // the newest measurement, the heading low-pass weighs by stamp time elapsed), and fusing it
  // would move the estimate back in time. One older than the IMU history cannot be placed.
  const double oldest_imu_s = history_[(newest_ - size_ + 1 + kHistory) % kHistory].stamp_s;
  if ((track->seen && stamp_s <= track->stamp_s) || (size_ == kHistory && stamp_s < oldest_imu_s)) {
    return Fusion::kOutOfOrder;
  }
  const ImuRecord& imu = RecordAt(stamp_s);
  const Eigen::Matrix3d R_N_D = imu.q_N_D.toRotationMatrix();
  const Eigen::Matrix3d R_F_D_marker = pose.q_D_F.normalized().conjugate().toRotationMatrix();
  const double measured_heading = HeadingOf(R_F_D_marker * R_N_D.transpose());
  // The drone's position in F uses the marker's translation (accurate) but not its rotation: a
  // small marker's tilt is ambiguous at range (IPPE's two-fold solution), and a few degrees of
  // tilt times the range would move p_F^D by decimetres. Roll and pitch come from the IMU, the
  // heading from the filtered marker headings.
  const auto position_in_F = [&](double heading_rad) -> Eigen::Vector3d {
    return -(YawRotation(heading_rad) * R_N_D) * pose.p_D_F;
  };

  double heading = measured_heading;
  if (track->seen) {
    const double dt = std::max(0.0, stamp_s - track->stamp_s);
    const double tau = params_.heading_time_constant_s;
    const double gain = tau > 0.0 ? dt / (tau + dt) : 1.0;
    heading = WrapAngle(track->heading_rad + gain * WrapAngle(measured_heading - track->heading_rad));
  }
  const Eigen::Vector3d p_F_D = position_in_F(heading);

  if (track->seen && params_.max_innovation_m > 0.0) {
    const Eigen::Vector3d predicted =
        track->p_F_D_at_stamp + R_F_N(*track) * (imu.s_N - track->s_N_at_stamp);
    if ((p_F_D - predicted).norm() > params_.max_innovation_m &&
        ++track->consecutive_rejections < kReinitializeAfter) {
      return Fusion::kOutlier;
    }
  }
  // Several disagreeing poses in a row: the track, not the markers, was wrong. Start over.
  if (track->consecutive_rejections >= kReinitializeAfter) heading = measured_heading;
  track->consecutive_rejections = 0;
  track->heading_rad = heading;
  track->p_F_D_at_stamp = position_in_F(heading);
  track->seen = true;
  track->stamp_s = stamp_s;
  track->s_N_at_stamp = imu.s_N;
  // A broken covariance is an unknown one (zero), not a reason to lose the pose.
  track->covariance = pose.covariance.allFinite() ? pose.covariance
                                                  : Eigen::Matrix<double, 6, 6>::Zero();
  return Fusion::kFused;
}

bool RelativeNavigator::AddPose(const RelativePoseMeasurement& m) {
  bool accepted = true;
  for (auto [track, pose] : {std::pair{&base_, &m.base}, std::pair{&target_, &m.target}}) {
    switch (Update(track, *pose, m.stamp_s)) {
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

const RelativeNavigator::FrameTrack& RelativeNavigator::Track(RobotFrame frame) const {
  return frame == RobotFrame::kBase ? base_ : target_;
}

std::optional<StampedFramePose> RelativeNavigator::Frame(RobotFrame frame) const {
  const FrameTrack& track = Track(frame);
  if (!track.seen || size_ == 0) return std::nullopt;
  const ImuRecord& now = history_[newest_];
  const Eigen::Matrix3d R_F_N = this->R_F_N(track);
  const Eigen::Vector3d p_F_D = track.p_F_D_at_stamp + R_F_N * (now.s_N - track.s_N_at_stamp);
  const Eigen::Matrix3d R_D_F = (R_F_N * now.q_N_D.toRotationMatrix()).transpose();

  StampedFramePose out;
  out.stamp_s = track.stamp_s;
  out.pose.valid = true;
  out.pose.q_D_F = Eigen::Quaterniond(R_D_F);
  out.pose.p_D_F = -R_D_F * p_F_D;
  out.pose.covariance = track.covariance;
  return out;
}

InertialState RelativeNavigator::StateIn(RobotFrame frame) const {
  return ExpressIn(latest_imu_, Eigen::Quaterniond(R_F_N(Track(frame))));
}

std::optional<double> RelativeNavigator::HeadingOffset(RobotFrame frame) const {
  const FrameTrack& track = Track(frame);
  return track.seen ? std::optional<double>(track.heading_rad) : std::nullopt;
}

}  // namespace cbfnav::core
