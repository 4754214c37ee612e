#pragma once

#include <string>

#include <Eigen/Core>

#include "cbfnav/solvers/format_number.h"

namespace cbfnav::core {

/// A number as it should appear in an error message: shortest form that round-trips. Defined
/// once, beside the QP backends that need it too (cbfnav/solvers/format_number.h).
using cbfnav::FormatNumber;

/// A vector as "[x, y, z]" for error messages.
std::string FormatVector(const Eigen::Ref<const Eigen::VectorXd>& v);

}  // namespace cbfnav::core
