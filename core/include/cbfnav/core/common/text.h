#pragma once

#include <string>

#include <Eigen/Core>

namespace cbfnav::core {

/// A number as it should appear in an error message: shortest form that round-trips.
std::string FormatNumber(double value);

/// A vector as "[x, y, z]" for error messages.
std::string FormatVector(const Eigen::Ref<const Eigen::VectorXd>& v);

}  // namespace cbfnav::core
