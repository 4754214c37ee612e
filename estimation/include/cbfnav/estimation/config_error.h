#pragma once

#include <stdexcept>
#include <string>

namespace cbfnav::estimation {

/// A camera or layout file that cannot be used. The message names the file, the key, the value
/// found and what was expected, e.g. "camera.yaml: camera_matrix.data[0] (fx) = -3: expected > 0".
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace cbfnav::estimation
