#pragma once

#include "cbfnav/config/config_error.h"

namespace cbfnav::estimation {

/// A camera or layout file that cannot be used: the config reader's error (a
/// std::invalid_argument), e.g. "camera.yaml: camera_matrix.data[0] (fx) = -3: expected in
/// [1, 1e5] px".
using ConfigError = config::ConfigError;

}  // namespace cbfnav::estimation
