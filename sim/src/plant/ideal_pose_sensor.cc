#include "cbfnav/sim/sensors/ideal_pose_sensor.h"

#include <cmath>
#include <stdexcept>

#include "cbfnav/config/param_check.h"

namespace cbfnav::sim {

std::string IdealPoseSensorParams::Validate() const {
  return config::ParamCheck()
      .InRange("rate_hz", rate_hz, 0.1, 10000.0)
      .NonNegative("latency_s", latency_s)
      .Require(latency_s * rate_hz < IdealPoseSensor::kCapacity - 1,
               "latency_s * rate_hz < 15 (measurements in flight)")
      .NonNegative("position_noise_m", position_noise_m)
      .NonNegative("rotation_noise_rad", rotation_noise_rad)
      .InRange("visibility_half_angle_rad", visibility_half_angle_rad, 0.0, std::numbers::pi)
      .InRange("visibility_half_width_rad", visibility_half_width_rad, -1.0, 1.57)
      .Require(visibility_half_width_rad < 0.0 || visibility_half_angle_rad < 1.57,
               "visibility_half_angle_rad < pi/2 with a rectangle (visibility_half_width_rad)")
      .Positive("max_range_m", max_range_m)
      .message();
}

core::RelativePoseMeasurement TrueRelativePose(const PlantState& truth, const World& world,
                                               double stamp_s) {
  const Eigen::Quaterniond q_D_W = truth.q_W_D.conjugate();
  core::RelativePoseMeasurement m;
  m.stamp_s = stamp_s;
  m.base.valid = true;
  m.base.p_D_F = -(q_D_W * truth.p_W_D);
  m.base.q_D_F = q_D_W;
  m.target.valid = true;
  m.target.p_D_F = q_D_W * (world.p_W_T() - truth.p_W_D);
  m.target.q_D_F = (q_D_W * world.q_W_T()).normalized();
  return m;
}

IdealPoseSensor::IdealPoseSensor(const IdealPoseSensorParams& params, const World& world)
    : params_(params), world_(&world), clock_(params.rate_hz) {
  if (const std::string why = params.Validate(); !why.empty()) {
    throw std::invalid_argument("IdealPoseSensorParams: " + why);
  }
  covariance_.setZero();
  covariance_.diagonal() << Eigen::Vector3d::Constant(params.position_noise_m *
                                                      params.position_noise_m),
      Eigen::Vector3d::Constant(params.rotation_noise_rad * params.rotation_noise_rad);
  Reset();
}

void IdealPoseSensor::Reset() {
  clock_.Reset();
  head_ = 0;
  count_ = 0;
  noise_.Reset(params_.seed);
}

bool IdealPoseSensor::Visible(const Eigen::Vector3d& p_D_F) const {
  const double range = p_D_F.norm();
  if (range > params_.max_range_m) return false;
  if (range == 0.0) return true;  // the origin itself counts as seen
  if (params_.visibility_half_width_rad >= 0.0) {
    return p_D_F.z() > 0.0 &&
           std::abs(p_D_F.x()) <= p_D_F.z() * std::tan(params_.visibility_half_angle_rad) &&
           std::abs(p_D_F.y()) <= p_D_F.z() * std::tan(params_.visibility_half_width_rad);
  }
  // Angle from Z_D: cos = z / range.
  return p_D_F.z() >= range * std::cos(params_.visibility_half_angle_rad);
}

void IdealPoseSensor::AddNoise(core::FramePose* pose) {
  pose->covariance = covariance_;
  pose->p_D_F += noise_.Draw(params_.position_noise_m);
  const Eigen::Vector3d rotation = noise_.Draw(params_.rotation_noise_rad);
  pose->q_D_F = (RotationFromVector(rotation) * pose->q_D_F).normalized();
}

std::optional<core::RelativePoseMeasurement> IdealPoseSensor::Poll(double t_s,
                                                                   const PlantState& truth) {
  if (clock_.Due(t_s)) {
    core::RelativePoseMeasurement m = TrueRelativePose(truth, *world_, t_s);
    for (core::FramePose* pose : {&m.base, &m.target}) {
      pose->valid = Visible(pose->p_D_F);
      AddNoise(pose);
    }
    if (count_ == kCapacity) {  // unreachable with a valid latency: drop the oldest
      head_ = (head_ + 1) % kCapacity;
      --count_;
    }
    in_flight_[(head_ + count_) % kCapacity] = m;
    ++count_;
  }
  if (count_ == 0) return std::nullopt;
  const core::RelativePoseMeasurement& oldest = in_flight_[head_];
  if (oldest.stamp_s + params_.latency_s > t_s + 5e-7) return std::nullopt;
  head_ = (head_ + 1) % kCapacity;
  --count_;
  return oldest;
}

}  // namespace cbfnav::sim
