#pragma once

#include <array>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "cbfnav/core/control/vehicle_state.h"
#include "cbfnav/core/frames/relative_pose.h"
#include "cbfnav/core/mission/mission.h"
#include "cbfnav/core/navigation/imu_sample.h"
#include "cbfnav/core/navigation/inertial_filter.h"

namespace cbfnav::core {

/// The two robot frames the drone navigates in.
enum class RobotFrame { kBase, kTarget };

struct RelativeNavigatorParams {
  InertialFilterParams filter;
  /// A marker pose whose normalized innovation squared (chi-square, 4 degrees of freedom) is
  /// above this is rejected as an outlier; five rejections in a row restart the frame's track
  /// from the measurement. 25 passes all but 1 in 20,000 consistent poses. 0: no gate.
  double innovation_gate_nis = 25.0;
  /// The flight controller's tilt error (1 sigma), rad: it turns a marker's range into position
  /// error when the pose is rotated into N. That error lasts 10 s and more, so the filter cannot
  /// average it out: Frame() adds it to the position's uncertainty (docs/navigation.md, "The
  /// tilt's share").
  double attitude_sigma_rad = 0.0055;
  /// Floors on a marker pose's noise, its covariance may be optimistic or missing: m, rad.
  double min_position_sigma_m = 0.005;
  double min_heading_sigma_rad = 0.01;

  std::string Validate() const;
};

/// The drone's onboard relative navigation (docs/navigation.md): an inertial Kalman filter
/// (InertialFilter) driven by the flight controller's specific force and attitude at the IMU's
/// rate, fused with the marker poses of the base W and the target T. It answers
///  - each frame's pose in D now, from the filter (so latency costs no accuracy), stamped with its
///    latest measurement's time (so the mission's freshness rule sees its true age), with the
///    position's uncertainty, which grows while the markers are not seen;
///  - the drone's velocity and attitude in F, for the velocity and attitude loops (eq. error,
///    att_control): the filter is their only source of velocity.
/// A pose is stamped at its exposure time: it is related to now through the dead-reckoned motion
/// since. No allocation, never throws.
class RelativeNavigator {
 public:
  /// Throws std::invalid_argument when params.Validate() fails.
  explicit RelativeNavigator(const RelativeNavigatorParams& params = {});

  void Reset();

  /// One IMU sample; `at_rest` (the drone is known to stand still: on the ground before the
  /// motors start) adds a zero-velocity measurement. Returns false when it was rejected
  /// (non-finite or out of order).
  bool AddImu(const ImuSample& imu, bool at_rest = false);

  /// One pose measurement; its stamp may lie in the past (latency). Returns false when a frame
  /// in it was rejected (outlier, non-finite or out of order).
  bool AddPose(const RelativePoseMeasurement& measurement);

  /// Starts F's track from a pose known without markers, stamped `stamp_s` (at most the newest
  /// IMU sample's), with its covariance: where the drone stands on a robot before its camera can
  /// see the markers. The pose is fused as a marker pose would be, but Frame() reports it
  /// `from_markers = false` until a marker pose is fused. Ignored (false) once F has a track, or
  /// before the first IMU sample, or when the pose is not valid and finite.
  bool AssumeFrame(RobotFrame frame, const FramePose& pose_D_F, double stamp_s);

  /// F's pose in D now; none before F is first seen.
  std::optional<StampedFramePose> Frame(RobotFrame frame) const;
  /// Where D is in F now, Frame(frame)->pose.p_F_D() without its covariance (for recorders at
  /// every position step); none before F is first seen.
  std::optional<Eigen::Vector3d> PositionInFrame(RobotFrame frame) const;

  /// The latest IMU state expressed in F: the filter's velocity, the flight controller's attitude
  /// (identity heading offset before F is first seen), the gyroscope's rate.
  InertialState StateIn(RobotFrame frame) const;

  /// The uncertainty of y_F = p_N^D - p_N^F, in N: the filter's, plus the flight controller's
  /// tilt error times the range about N's level axes. Zero before F is first seen.
  Eigen::Matrix3d PositionCovarianceN(RobotFrame frame) const;

  /// R_F^N's heading, rad; nullopt before F is first seen.
  std::optional<double> HeadingOffset(RobotFrame frame) const;

  /// The drone's height above its first IMU sample, m: the filter's, dead reckoned and corrected
  /// by the barometer (and, through their correlation, by the marker poses); 0 before.
  double HeightAboveBoot_m() const { return filter_.height_m(); }

  const InertialFilter& filter() const { return filter_; }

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
    bool measured = false;  // a marker pose, not only an assumed one, has been fused
    double stamp_s = 0.0;  // of the latest accepted pose
    int consecutive_rejections = 0;
  };

  enum class Fusion { kFused, kNothing, kOutlier, kInvalid, kOutOfOrder };

  Fusion Update(int f, const FramePose& pose, double stamp_s);
  const ImuRecord& RecordAt(double stamp_s) const;
  Eigen::Matrix3d R_F_N(int f) const;
  FramePose PoseNow(int f, const Eigen::Matrix3d& R_D_N) const;  // without its covariance

  static constexpr int kHistory = 512;  // IMU samples kept: 0.5 s at 1 kHz covers any latency
  static constexpr int kReinitializeAfter = 5;  // consecutive rejected poses that restart a track

  RelativeNavigatorParams params_;
  InertialFilter filter_;
  std::array<ImuRecord, kHistory> history_;
  int newest_ = -1;
  int size_ = 0;
  ImuSample latest_imu_;
  std::array<FrameTrack, InertialFilter::kFrames> tracks_;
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
