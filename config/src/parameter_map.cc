#include "cbfnav/config/parameter_map.h"

#include <cmath>

#include "cbfnav/config/config_error.h"
#include "cbfnav/frames/format.h"

namespace cbfnav::config {

// The messages name the key in quotes after `context`, which names the config key path the map
// was read from ("mission.descending_barrier = 'descending': barrier 'descending': ...").
ParameterReader::ParameterReader(std::string context, const ParameterMap& params)
    : context_(std::move(context)), params_(params) {}

const std::vector<double>* ParameterReader::Find(std::string_view key,
                                                 std::size_t expected_size) {
  const auto it = params_.find(std::string(key));
  if (it == params_.end()) return nullptr;
  used_.insert(it->first);
  if (it->second.size() != expected_size) {
    throw ConfigError(context_ + ": '" + it->first + "' has " + std::to_string(it->second.size()) +
                      " values, expected " + std::to_string(expected_size));
  }
  for (double v : it->second) {
    if (!std::isfinite(v)) {
      throw ConfigError(context_ + ": '" + it->first + "' = " + FormatNumber(v) +
                        " must be finite");
    }
  }
  return &it->second;
}

void ParameterReader::Scalar(std::string_view key, double* value, double min, double max) {
  const std::vector<double>* found = Find(key, 1);
  if (found == nullptr) return;
  const double v = (*found)[0];
  if (v < min || v > max) {
    throw ConfigError(context_ + ": '" + std::string(key) + "' = " + FormatNumber(v) +
                      " is outside [" + FormatNumber(min) + ", " + FormatNumber(max) + "]");
  }
  *value = v;
}

void ParameterReader::Vector3(std::string_view key, Eigen::Vector3d* value) {
  const std::vector<double>* found = Find(key, 3);
  if (found != nullptr) *value = Eigen::Vector3d((*found)[0], (*found)[1], (*found)[2]);
}

void ParameterReader::RejectUnknownKeys() const {
  for (const auto& [key, unused] : params_) {
    if (!used_.contains(key)) throw ConfigError(context_ + ": unknown parameter '" + key + "'");
  }
}

}  // namespace cbfnav::config
