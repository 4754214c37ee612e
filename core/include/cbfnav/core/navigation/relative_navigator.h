#pragma once

#include <array>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "cbfnav/core/control/vehicle_state.h"
#include "cbfnav/core/frames/relative_pose.h"
#include "cbfnav/core/mission/mission.h"

namespace cbfnav::core {

/// The two robot frames the drone navigates in.
enum class RobotFrame { kBase, kTarget };

struct RelativeNavigatorParams {
  /// Time constant of the low-pass on each frame's heading offset from the IMU's frame, s: the
  /// markers' yaw is noisy at 30 Hz, the IMU's is smooth but its frame is not the robots'.
  double heading_time_constant_s = 0.3;
  /// A pose whose position jumps more than this from the prediction is rejected, m (0: off);
  /// five rejections in a row restart the frame's track from the measurement. At 0.1 m/s the
  /// drone moves 3 mm a frame: 0.25 m leaves room for a second of dead reckoning and a degree of
  /// heading error at 2 m, and rejects a marker pose 20 degrees off (about 0.6 m at 1.75 m).
  double max_innovation_m = 0.25;

  std::string Validate() const;
};

/// The drone's onboard relative navigation: it aligns the IMU's navigation frame N (level,
/// z-down, arbitrary heading) with each robot frame F from the marker poses, and answers
///  - each frame's latest pose, propagated from its measurement time to now with the IMU's
///    velocity (so latency costs no accuracy), still stamped with the measurement time (so the
///    mission's freshness rule sees its true age);
///  - the IMU's state expressed in F, for the velocity and attitude loops (eq. error, att_control).
/// Only the heading of R_F^N is estimated: both frames are level (roll and pitch come from the
/// IMU). No allocation, never throws.
class RelativeNavigator {
 public:
  /// Throws std::invalid_argument when params.Validate() fails.
  explicit RelativeNavigator(const RelativeNavigatorParams& params = {});

  void Reset();

  /// One IMU sample (state in N). Returns false when it was rejected (non-finite or out of
  /// order).
  bool AddImu(const InertialState& imu_N);

  /// One pose measurement; its stamp may lie in the past (latency). Returns false when a frame
  /// in it was rejected (outlier, non-finite or out of order).
  bool AddPose(const RelativePoseMeasurement& measurement);

  /// F's latest accepted pose in D, propagated to the latest IMU sample; none before the first.
  std::optional<StampedFramePose> Frame(RobotFrame frame) const;

  /// The latest IMU state expressed in F (identity heading offset before F is first seen).
  InertialState StateIn(RobotFrame frame) const;

  /// How far the drone has climbed since the first IMU sample, by dead reckoning, m (0 before).
  double DeadReckonedClimb_m() const { return size_ > 0 ? -history_[newest_].s_N.z() : 0.0; }

  /// R_F^N's heading, rad; nullopt before F is first seen.
  std::optional<double> HeadingOffset(RobotFrame frame) const;

  /// Pose frames rejected as outliers by the innovation gate.
  int rejected_count() const { return rejected_; }
  /// Pose frames claimed valid but with a non-finite field or stamp.
  int invalid_count() const { return invalid_; }
  /// Pose frames not newer than the frame's newest fused pose (late, out of order, repeated),
  /// or older than the IMU history.
  int out_of_order_count() const { return out_of_order_; }
  /// IMU samples with a non-finite field or stamp, or older than the previous sample.
  int rejected_imu_count() const { return rejected_imu_; }

 private:
  struct ImuRecord {
    double stamp_s = 0.0;
    Eigen::Quaterniond q_N_D = Eigen::Quaterniond::Identity();
    Eigen::Vector3d s_N = Eigen::Vector3d::Zero();  // dead-reckoned position, m
  };
  struct FrameTrack {
    bool seen = false;
    double heading_rad = 0.0;       // of R_F^N
    double stamp_s = 0.0;           // of the latest accepted pose
    Eigen::Vector3d p_F_D_at_stamp = Eigen::Vector3d::Zero();
    Eigen::Vector3d s_N_at_stamp = Eigen::Vector3d::Zero();
    Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
    int consecutive_rejections = 0;
  };

  enum class Fusion { kFused, kNothing, kOutlier, kInvalid, kOutOfOrder };

  Fusion Update(FrameTrack* track, const FramePose& pose, double stamp_s);
  const ImuRecord& RecordAt(double stamp_s) const;
  Eigen::Matrix3d R_F_N(const FrameTrack& track) const;
  const FrameTrack& Track(RobotFrame frame) const;

  static constexpr int kHistory = 512;  // IMU samples kept: 0.5 s at 1 kHz covers any latency
  static constexpr int kReinitializeAfter = 5;  // consecutive rejected poses that restart a track

  RelativeNavigatorParams params_;
  std::array<ImuRecord, kHistory> history_;
  int newest_ = -1;
  int size_ = 0;
  InertialState latest_imu_;
  FrameTrack base_;
  FrameTrack target_;
  int rejected_ = 0;
  int invalid_ = 0;
  int out_of_order_ = 0;
  int rejected_imu_ = 0;
};

/// Yaw of a rotation whose z axis is (close to) vertical, rad in (-pi, pi].
double HeadingOf(const Eigen::Matrix3d& R);

/// An angle wrapped to [-pi, pi], rad.
double WrapAngle(double angle_rad);

/// A rotation by `yaw_rad` about z.
Eigen::Matrix3d YawRotation(double yaw_rad);

}  // namespace cbfnav::core
