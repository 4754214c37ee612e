// The headers nearly every library source parses, precompiled once for all the libraries
// (cmake/CbfnavHelpers.cmake: cbfnav_use_library_pch). Only Eigen and the standard library, the
// two that every module may include: a project header here would rebuild everything when it
// changes, and OpenCV or Ceres here would put them on modules that must not see them.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>
