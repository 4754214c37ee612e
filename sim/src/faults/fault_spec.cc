#include "cbfnav/sim/faults/fault_spec.h"

#include <cmath>
#include <numbers>

#include "cbfnav/config/param_check.h"

namespace cbfnav::sim {
namespace {

// A late frame may arrive at most this late: the navigator keeps 0.5 s of IMU history to
// propagate a pose from its stamp, and the camera's own latency comes on top.
constexpr double kMaxLateDelay_s = 0.4;

void CheckTimes(config::ParamCheck* check, const std::string& key,
                const std::vector<double>& times) {
  for (std::size_t i = 0; i < times.size(); ++i) {
    check->InRange(key + "[" + std::to_string(i) + "]", times[i], 0.0, 36000.0);
  }
}

void CheckWindows(config::ParamCheck* check, const std::string& key,
                  const std::vector<TimeWindow>& windows) {
  for (std::size_t i = 0; i < windows.size(); ++i) {
    const std::string item = key + "[" + std::to_string(i) + "].";
    check->InRange(item + "start_s", windows[i].start_s, 0.0, 36000.0)
        .InRange(item + "duration_s", windows[i].duration_s, 0.0, 3600.0);
  }
}

}  // namespace

bool FaultSpec::AnyPoseFault() const {
  return frame_drop_probability > 0.0 || !dropout_bursts.empty() ||
         dropout_burst_rate_per_s > 0.0 || outlier_probability > 0.0 ||
         !outliers_at_s.empty() || late_frame_probability > 0.0 || nan_pose_probability > 0.0 ||
         !nan_pose_at_s.empty();
}

bool FaultSpec::AnyImuFault() const { return nan_imu_probability > 0.0 || !nan_imu_at_s.empty(); }

bool FaultSpec::AnyBackendFault() const {
  return backend_failure_probability > 0.0 || backend_timeout_probability > 0.0 ||
         !backend_failures.empty() || fallback_failure_probability > 0.0;
}

std::string FaultSpec::Validate() const {
  config::ParamCheck check;
  check.InRange("frame_drop_probability", frame_drop_probability, 0.0, 1.0)
      .InRange("dropout_burst_rate_per_s", dropout_burst_rate_per_s, 0.0, 10.0)
      .InRange("dropout_burst_duration_s", dropout_burst_duration_s, 1e-3, 60.0)
      .InRange("outlier_probability", outlier_probability, 0.0, 1.0)
      .InRange("outlier_offset_m", outlier_offset_m, 0.0, 100.0)
      .InRange("outlier_rotation_rad", outlier_rotation_rad, 0.0, std::numbers::pi)
      .InRange("late_frame_probability", late_frame_probability, 0.0, 1.0)
      .InRange("late_frame_delay_s", late_frame_delay_s, 1e-3, kMaxLateDelay_s)
      .InRange("nan_pose_probability", nan_pose_probability, 0.0, 1.0)
      .InRange("nan_imu_probability", nan_imu_probability, 0.0, 1.0)
      .InRange("backend_failure_probability", backend_failure_probability, 0.0, 1.0)
      .InRange("backend_timeout_probability", backend_timeout_probability, 0.0, 1.0)
      .InRange("fallback_failure_probability", fallback_failure_probability, 0.0, 1.0)
      .Require(backend_failure_probability + backend_timeout_probability <= 1.0,
               "backend_failure_probability + backend_timeout_probability <= 1");
  CheckWindows(&check, "dropout_bursts", dropout_bursts);
  CheckWindows(&check, "backend_failures", backend_failures);
  CheckTimes(&check, "outliers_at_s", outliers_at_s);
  CheckTimes(&check, "nan_pose_at_s", nan_pose_at_s);
  CheckTimes(&check, "nan_imu_at_s", nan_imu_at_s);
  return check.message();
}

}  // namespace cbfnav::sim
