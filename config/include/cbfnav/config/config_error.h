#pragma once

#include <stdexcept>

namespace cbfnav::config {

/// A config, mission, calibration or layout file that cannot be used. The message names the
/// file, the key path, the value found and what was expected, e.g.
/// "camera.yaml: camera_matrix.data[0] (fx) = -3: expected in [1, 1e5] px". A
/// std::invalid_argument, which every loader has promised since it first threw.
class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace cbfnav::config
