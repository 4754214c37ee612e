#pragma once

#include <charconv>
#include <string>
#include <system_error>

namespace cbfnav {

/// A number as it should appear in an error message: the shortest text that reads back as
/// `value` ("0.1", "-inf", "nan"). The one copy for the whole project (core re-exports it).
inline std::string FormatNumber(double value) {
  char buffer[32];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return error == std::errc() ? std::string(buffer, end) : std::string("?");
}

}  // namespace cbfnav
