#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <random>

#include "cbfnav/sim/faults/fault_spec.h"
#include "cbfnav/sim/sensors/relative_pose_source.h"

namespace cbfnav::sim {

/// A RelativePoseSource decorator that injects the pose-frame faults of a FaultSpec into another
/// source's measurements (the ideal sensor or the camera pipeline alike), decided by each
/// frame's stamp: dropouts (the frame never arrives), wrong detections (each seen frame displaced
/// by outlier_offset_m and rotated by outlier_rotation_rad), NaN poses (both frames claimed
/// valid, with NaN position and rotation) and late frames (delivered late_frame_delay_s after
/// they would have arrived, so after newer ones). A dropped frame gets no other fault; a NaN
/// frame is not also an outlier; lateness applies on top of either. No allocation per Poll().
class FaultyPoseSource final : public RelativePoseSource {
 public:
  /// At most this many frames wait for delivery; a late frame beyond it is dropped (counted).
  static constexpr int kCapacity = 32;

  /// Throws std::invalid_argument when `inner` is null or spec.Validate() fails.
  FaultyPoseSource(std::unique_ptr<RelativePoseSource> inner, const FaultSpec& spec,
                   std::uint64_t seed);

  std::optional<core::RelativePoseMeasurement> Poll(double t_s, const PlantState& truth) override;
  void Reset() override;
  std::string_view name() const override { return inner_->name(); }
  void Seek(SoughtFrames frames) override { inner_->Seek(frames); }

  /// What was injected so far (the pose fields of FaultCounts).
  const FaultCounts& counts() const { return counts_; }
  RelativePoseSource& inner() { return *inner_; }

 private:
  struct Pending {
    double arrival_s = 0.0;
    core::RelativePoseMeasurement measurement;
  };

  /// Applies the faults to a fresh frame; false when it is dropped. Sets *late.
  bool Inject(core::RelativePoseMeasurement* m, bool* late);
  bool InBurst(double stamp_s);
  void Displace(core::FramePose* pose);

  std::unique_ptr<RelativePoseSource> inner_;
  FaultSpec spec_;
  std::uint64_t seed_;
  std::mt19937_64 frame_rng_;   // a fixed number of draws per frame
  std::mt19937_64 burst_rng_;   // random burst start times
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::array<Pending, kCapacity> pending_;
  int pending_count_ = 0;
  std::size_t next_outlier_ = 0, next_nan_ = 0;
  double random_burst_start_s_ = 0.0;
  FaultCounts counts_;
};

/// A unit vector in a direction drawn uniformly on the sphere from three standard normals.
Eigen::Vector3d UnitDirection(const Eigen::Vector3d& normals);

}  // namespace cbfnav::sim
