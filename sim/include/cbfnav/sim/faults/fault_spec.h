#pragma once

#include <string>
#include <vector>

namespace cbfnav::sim {

/// A window of simulated time [start_s, start_s + duration_s), s.
struct TimeWindow {
  double start_s = 0.0;
  double duration_s = 0.0;

  bool Contains(double t_s) const { return t_s >= start_s && t_s < start_s + duration_s; }
};

/// Faults injected into a simulated mission: the `faults:` section of a mission config. Each key's
/// range, the behaviour it gets and what is logged are in docs/faults.md. Everything defaults to
/// "no fault". Random faults are drawn iid per sample (pose frame, IMU sample or QP solve) from
/// streams seeded by the scenario's seed; a sample draws the same numbers whatever is enabled, so
/// turning one fault on never reshuffles another. Scheduled faults ("..._at_s") hit the first
/// sample taken at or after each time; windows hit every sample taken inside them.
struct FaultSpec {
  // Marker dropouts: the pose frame is lost (nothing arrives).
  double frame_drop_probability = 0.0;     ///< per pose frame, in [0, 1]
  std::vector<TimeWindow> dropout_bursts;  ///< every frame taken inside is lost
  /// Random bursts: they start as a Poisson process of this rate, 1/s, in [0, 10] ...
  double dropout_burst_rate_per_s = 0.0;
  double dropout_burst_duration_s = 1.0;  ///< ... and last this long, s, in [0.001, 60]

  // Wrong detections: each seen frame (base, target) displaced by a fixed offset in a random
  // direction and rotated by a fixed angle about a random axis, both in D.
  double outlier_probability = 0.0;    ///< per pose frame, in [0, 1]
  std::vector<double> outliers_at_s;   ///< scheduled outliers, s
  double outlier_offset_m = 0.5;       ///< in [0, 100]
  double outlier_rotation_rad = 0.349;  ///< in [0, pi] (20 deg)

  // Late frames: delivered late_frame_delay_s after their normal arrival, i.e. after newer frames.
  double late_frame_probability = 0.0;  ///< per pose frame, in [0, 1]
  double late_frame_delay_s = 0.1;      ///< in (0, 0.4]

  // Sensors returning NaN: the sample arrives with a NaN field.
  double nan_pose_probability = 0.0;  ///< per pose frame, in [0, 1]
  std::vector<double> nan_pose_at_s;  ///< scheduled NaN poses, s
  double nan_imu_probability = 0.0;   ///< per IMU sample, in [0, 1]
  std::vector<double> nan_imu_at_s;   ///< scheduled NaN IMU samples, s

  // The safety filter's QP backends failing (kSolverError) or timing out (kIterationLimit).
  double backend_failure_probability = 0.0;  ///< primary backend, per solve, in [0, 1]
  double backend_timeout_probability = 0.0;  ///< primary backend, per solve, in [0, 1]
  std::vector<TimeWindow> backend_failures;  ///< primary backend fails on every solve inside
  double fallback_failure_probability = 0.0;  ///< fallback backend, per solve, in [0, 1]

  /// True when any pose-frame fault is configured.
  bool AnyPoseFault() const;
  /// True when any IMU fault is configured.
  bool AnyImuFault() const;
  /// True when any backend fault is configured.
  bool AnyBackendFault() const;
  /// True when any fault at all is configured.
  bool Any() const { return AnyPoseFault() || AnyImuFault() || AnyBackendFault(); }

  /// Empty when valid, otherwise "<key> = <value>: expected <range>" for the first bad key.
  std::string Validate() const;
};

/// Counts of the faults a run injected, by kind.
struct FaultCounts {
  int frames_dropped = 0;
  int outliers = 0;
  int late_frames = 0;
  int nan_poses = 0;
  int nan_imu_samples = 0;
  int backend_failures = 0;
  int backend_timeouts = 0;
  int fallback_failures = 0;
};

}  // namespace cbfnav::sim
