#include "fault_config.h"

#include <algorithm>
#include <iterator>
#include <stdexcept>

#include "../plant/yaml_fields.h"

namespace cbfnav::sim {
namespace {

// The keys holding lists, read here; the scalar keys go through YamlFields.
constexpr const char* kTimeListKeys[] = {"outliers_at_s", "nan_pose_at_s", "nan_imu_at_s"};
constexpr const char* kWindowListKeys[] = {"dropout_bursts", "backend_failures"};
constexpr const char* kScalarKeys[] = {
    "frame_drop_probability", "dropout_burst_rate_per_s", "dropout_burst_duration_s",
    "outlier_probability", "outlier_offset_m", "outlier_rotation_deg", "late_frame_probability",
    "late_frame_delay_s", "nan_pose_probability", "nan_imu_probability",
    "backend_failure_probability", "backend_timeout_probability", "fallback_failure_probability"};

std::string Show(const YAML::Node& value) {
  YAML::Emitter out;
  out << YAML::Flow << value;
  return out.c_str();
}

[[noreturn]] void Fail(const std::string& source, const std::string& key, const YAML::Node& value,
                       const std::string& expected) {
  throw std::invalid_argument(source + ": faults" + (key.empty() ? "" : "." + key) + " = " +
                              Show(value) + ": expected " + expected);
}

// An unknown key names every known one (YamlFields would name only the scalars).
void RejectUnknownKeys(const YAML::Node& node, const std::string& source) {
  std::vector<std::string> known(std::begin(kScalarKeys), std::end(kScalarKeys));
  known.insert(known.end(), std::begin(kTimeListKeys), std::end(kTimeListKeys));
  known.insert(known.end(), std::begin(kWindowListKeys), std::end(kWindowListKeys));
  for (const auto& entry : node) {
    const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : Show(entry.first);
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    std::string all;
    for (const std::string& k : known) all += (all.empty() ? "" : ", ") + k;
    throw std::invalid_argument(source + ": faults." + key + ": unknown key (known: " + all + ")");
  }
}

std::vector<double> ReadTimes(const YAML::Node& n, const std::string& source,
                              const std::string& key) {
  constexpr const char* kExpected = "a list of times in s, e.g. [12.5, 30]";
  if (!n.IsSequence()) Fail(source, key, n, kExpected);
  std::vector<double> times;
  for (const YAML::Node& item : n) {
    try {
      if (!item.IsScalar()) throw YAML::Exception(YAML::Mark(), "not a scalar");
      times.push_back(item.as<double>());
    } catch (const YAML::Exception&) {
      Fail(source, key, n, kExpected);
    }
  }
  return times;
}

std::vector<TimeWindow> ReadWindows(const YAML::Node& n, const std::string& source,
                                    const std::string& key) {
  if (!n.IsSequence()) Fail(source, key, n, "a list of {start_s, duration_s} maps");
  std::vector<TimeWindow> windows;
  for (std::size_t i = 0; i < n.size(); ++i) {
    YamlFields item(n[i], "faults." + key + "[" + std::to_string(i) + "]", source);
    TimeWindow w;
    item.Number("start_s", &w.start_s);
    item.Number("duration_s", &w.duration_s);
    item.RejectUnknownKeys();
    windows.push_back(w);
  }
  return windows;
}

}  // namespace

void ReadFaults(const YAML::Node& node, const std::string& source, FaultSpec* spec) {
  if (!node.IsDefined() || node.IsNull()) return;
  if (!node.IsMap()) Fail(source, "", node, "a map of keys");
  RejectUnknownKeys(node, source);
  // The lists are taken out first, so that YamlFields reads (and checks for unknown keys) the
  // scalars; it names every key it read when it meets an unknown one.
  YAML::Node scalars = YAML::Clone(node);
  const auto take = [&](const char* key) -> YAML::Node {
    if (!scalars.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node& lookup = scalars;
    const YAML::Node found = lookup[key];
    if (!found.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
    YAML::Node value = YAML::Clone(found);
    scalars.remove(key);
    return value;
  };
  std::vector<std::vector<double>*> time_lists = {&spec->outliers_at_s, &spec->nan_pose_at_s,
                                                  &spec->nan_imu_at_s};
  std::vector<std::vector<TimeWindow>*> window_lists = {&spec->dropout_bursts,
                                                        &spec->backend_failures};
  for (std::size_t i = 0; i < time_lists.size(); ++i) {
    if (YAML::Node n = take(kTimeListKeys[i]); n.IsDefined()) {
      *time_lists[i] = ReadTimes(n, source, kTimeListKeys[i]);
    }
  }
  for (std::size_t i = 0; i < window_lists.size(); ++i) {
    if (YAML::Node n = take(kWindowListKeys[i]); n.IsDefined()) {
      *window_lists[i] = ReadWindows(n, source, kWindowListKeys[i]);
    }
  }

  YamlFields f(scalars, "faults", source);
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
  f.RejectUnknownKeys();
  f.Check(spec->Validate());
}

}  // namespace cbfnav::sim
