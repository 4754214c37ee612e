#include "cbfnav/sim/faults/faulty_pose_source.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "schedule.h"

namespace cbfnav::sim {

Eigen::Vector3d UnitDirection(const Eigen::Vector3d& normals) {
  const double norm = normals.norm();
  return norm > 1e-12 ? Eigen::Vector3d(normals / norm) : Eigen::Vector3d::UnitX();
}

FaultyPoseSource::FaultyPoseSource(std::unique_ptr<RelativePoseSource> inner,
                                   const FaultSpec& spec, std::uint64_t seed)
    : inner_(std::move(inner)), spec_(spec), seed_(seed) {
  if (inner_ == nullptr) throw std::invalid_argument("FaultyPoseSource: no pose source given");
  if (std::string why = spec_.Validate(); !why.empty()) {
    throw std::invalid_argument("faults." + why);
  }
  std::sort(spec_.outliers_at_s.begin(), spec_.outliers_at_s.end());
  std::sort(spec_.nan_pose_at_s.begin(), spec_.nan_pose_at_s.end());
  Reset();
}

void FaultyPoseSource::Reset() {
  inner_->Reset();
  frame_rng_.seed(seed_);
  burst_rng_.seed(seed_ ^ 0x5DEECE66Dull);
  uniform_.reset();
  normal_.reset();
  pending_count_ = 0;
  next_outlier_ = next_nan_ = 0;
  random_burst_start_s_ = spec_.dropout_burst_rate_per_s > 0.0
                              ? std::exponential_distribution<double>(
                                    spec_.dropout_burst_rate_per_s)(burst_rng_)
                              : std::numeric_limits<double>::infinity();
  counts_ = FaultCounts{};
}

bool FaultyPoseSource::InBurst(double stamp_s) {
  if (InAnyWindow(spec_.dropout_bursts, stamp_s)) return true;
  // Poisson bursts: move past the ones that ended, drawing the gap to the next start.
  while (stamp_s >= random_burst_start_s_ + spec_.dropout_burst_duration_s) {
    random_burst_start_s_ += spec_.dropout_burst_duration_s +
                             std::exponential_distribution<double>(
                                 spec_.dropout_burst_rate_per_s)(burst_rng_);
  }
  return stamp_s >= random_burst_start_s_;
}

void FaultyPoseSource::Displace(core::FramePose* pose) {
  // Always draw, so that the stream does not depend on which frames were seen.
  Eigen::Vector3d offset_normals, axis_normals;
  for (int i = 0; i < 3; ++i) offset_normals[i] = normal_(frame_rng_);
  for (int i = 0; i < 3; ++i) axis_normals[i] = normal_(frame_rng_);
  if (!pose->valid) return;
  pose->p_D_F += spec_.outlier_offset_m * UnitDirection(offset_normals);
  pose->q_D_F = (Eigen::Quaterniond(Eigen::AngleAxisd(spec_.outlier_rotation_rad,
                                                      UnitDirection(axis_normals))) *
                 pose->q_D_F)
                    .normalized();
}

bool FaultyPoseSource::Inject(core::RelativePoseMeasurement* m, bool* late) {
  // A fixed number of draws per frame, whatever is enabled.
  const double u_drop = uniform_(frame_rng_);
  const double u_outlier = uniform_(frame_rng_);
  const double u_late = uniform_(frame_rng_);
  const double u_nan = uniform_(frame_rng_);
  core::RelativePoseMeasurement displaced = *m;
  Displace(&displaced.base);
  Displace(&displaced.target);

  const double stamp = m->stamp_s;
  *late = false;
  if (InBurst(stamp) || u_drop < spec_.frame_drop_probability) {
    ++counts_.frames_dropped;
    return false;
  }
  const bool nan_now = TakeScheduled(spec_.nan_pose_at_s, &next_nan_, stamp);
  const bool outlier_now = TakeScheduled(spec_.outliers_at_s, &next_outlier_, stamp);
  if (nan_now || u_nan < spec_.nan_pose_probability) {
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    for (core::FramePose* pose : {&m->base, &m->target}) {
      pose->valid = true;
      pose->p_D_F.setConstant(kNaN);
      pose->q_D_F.coeffs().setConstant(kNaN);
    }
    ++counts_.nan_poses;
  } else if ((outlier_now || u_outlier < spec_.outlier_probability) &&
             (m->base.valid || m->target.valid)) {
    *m = displaced;
    ++counts_.outliers;
  }
  if (u_late < spec_.late_frame_probability) {
    *late = true;
    ++counts_.late_frames;
  }
  return true;
}

std::optional<core::RelativePoseMeasurement> FaultyPoseSource::Poll(double t_s,
                                                                    const PlantState& truth) {
  if (auto m = inner_->Poll(t_s, truth)) {
    bool late = false;
    if (Inject(&*m, &late)) {
      if (pending_count_ < kCapacity) {
        pending_[pending_count_++] = {late ? t_s + spec_.late_frame_delay_s : t_s, *m};
      } else {
        ++counts_.frames_dropped;  // unreachable with a valid delay: the queue holds 1 s at 30 Hz
      }
    }
  }
  // Deliver the frame that has waited longest among those due; the others follow next polls.
  int due = -1;
  for (int k = 0; k < pending_count_; ++k) {
    if (pending_[k].arrival_s <= t_s &&
        (due < 0 || pending_[k].arrival_s < pending_[due].arrival_s)) {
      due = k;
    }
  }
  if (due < 0) return std::nullopt;
  core::RelativePoseMeasurement out = pending_[due].measurement;
  pending_[due] = pending_[--pending_count_];
  return out;
}

}  // namespace cbfnav::sim
