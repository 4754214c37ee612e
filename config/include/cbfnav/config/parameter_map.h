#pragma once

#include <map>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace cbfnav::config {

/// Named numeric parameters for factories that create things by name (barriers, filters), so that
/// a config file can set them without the factory knowing the config format. A scalar is a
/// one-element vector.
using ParameterMap = std::map<std::string, std::vector<double>>;

/// Reads a ParameterMap into typed fields, remembering which keys were used so that unknown keys
/// can be rejected. Every error names the key, the value and what was expected, prefixed by
/// `context` (e.g. "barrier 'visual_locking'"). Errors throw ConfigError (a
/// std::invalid_argument) in the config reader's form (cbfnav/config/yaml_fields.h).
class ParameterReader {
 public:
  ParameterReader(std::string context, const ParameterMap& params);

  /// Sets *value from key when present; otherwise leaves the default. Range is [min, max].
  void Scalar(std::string_view key, double* value, double min, double max);
  void Vector3(std::string_view key, Eigen::Vector3d* value);

  /// Throws if a key was never read: a misspelt key must not be silently ignored.
  void RejectUnknownKeys() const;

 private:
  const std::vector<double>* Find(std::string_view key, std::size_t expected_size);

  std::string context_;
  const ParameterMap& params_;
  std::set<std::string, std::less<>> used_;
};

}  // namespace cbfnav::config
