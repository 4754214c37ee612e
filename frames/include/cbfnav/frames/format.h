#pragma once

#include <charconv>
#include <string>
#include <system_error>

#include <Eigen/Core>

namespace cbfnav {

/// A number as it should appear in an error message: the shortest text that reads back as
/// `value` ("0.1", "-inf", "nan"). The one copy for the whole project: the QP backends, the
/// config reader and every Validate() print numbers the same way.
inline std::string FormatNumber(double value) {
  char buffer[32];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return error == std::errc() ? std::string(buffer, end) : std::string("?");
}

/// A vector as "[x, y, z]" for error messages.
inline std::string FormatVector(const Eigen::Ref<const Eigen::VectorXd>& v) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (i > 0) out += ", ";
    out += FormatNumber(v[i]);
  }
  return out + "]";
}

}  // namespace cbfnav
