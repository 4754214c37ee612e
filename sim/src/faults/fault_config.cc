#include "fault_config.h"

namespace cbfnav::sim {

void ReadFaults(config::YamlFields f, FaultSpec* spec) {
  // The scalars first, then the lists: an unknown key's message names the known keys in this
  // order.
  f.Number("frame_drop_probability", &spec->frame_drop_probability);
  f.Number("dropout_burst_rate_per_s", &spec->dropout_burst_rate_per_s);
  f.Number("dropout_burst_duration_s", &spec->dropout_burst_duration_s);
  f.Number("outlier_probability", &spec->outlier_probability);
  f.Number("outlier_offset_m", &spec->outlier_offset_m);
  f.Degrees("outlier_rotation_deg", &spec->outlier_rotation_rad, 0.0, 180.0);
  f.Number("late_frame_probability", &spec->late_frame_probability);
  f.Number("late_frame_delay_s", &spec->late_frame_delay_s);
  f.Number("nan_pose_probability", &spec->nan_pose_probability);
  f.Number("nan_imu_probability", &spec->nan_imu_probability);
  f.Number("backend_failure_probability", &spec->backend_failure_probability);
  f.Number("backend_timeout_probability", &spec->backend_timeout_probability);
  f.Number("fallback_failure_probability", &spec->fallback_failure_probability);
  constexpr const char* kTimes = "a list of times in s, e.g. [12.5, 30]";
  f.NumberList("outliers_at_s", &spec->outliers_at_s, kTimes);
  f.NumberList("nan_pose_at_s", &spec->nan_pose_at_s, kTimes);
  f.NumberList("nan_imu_at_s", &spec->nan_imu_at_s, kTimes);
  for (auto [key, windows] : {std::pair{"dropout_bursts", &spec->dropout_bursts},
                              std::pair{"backend_failures", &spec->backend_failures}}) {
    const std::size_t count = f.ListSize(key, "a list of {start_s, duration_s} maps");
    if (!f.Has(key)) continue;
    windows->clear();
    for (std::size_t i = 0; i < count; ++i) {
      config::YamlFields item = f.Item(key, i);
      TimeWindow w;
      item.Number("start_s", &w.start_s);
      item.Number("duration_s", &w.duration_s);
      item.RejectUnknownKeys();
      windows->push_back(w);
    }
  }
  f.RejectUnknownKeys();
  f.Check(spec->Validate());
}

}  // namespace cbfnav::sim
