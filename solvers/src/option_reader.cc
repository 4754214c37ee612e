#include "option_reader.h"

#include <charconv>
#include <cmath>
#include <stdexcept>

#include "cbfnav/frames/format.h"

namespace cbfnav::solvers::internal {
namespace {

template <typename T>
bool ParseWhole(const std::string& text, T* value) {
  T parsed{};
  const char* end = text.data() + text.size();
  const auto [ptr, error] = std::from_chars(text.data(), end, parsed);
  if (error != std::errc() || ptr != end) return false;
  *value = parsed;
  return true;
}

}  // namespace

const std::string* OptionReader::Find(std::string_view key) {
  known_.emplace(key);
  const auto it = options_.find(std::string(key));
  return it == options_.end() ? nullptr : &it->second;
}

void OptionReader::Reject(std::string_view key, const std::string& text,
                          std::string_view expected) const {
  throw std::invalid_argument(backend_ + " option " + std::string(key) + " = '" + text +
                              "': expected " + std::string(expected));
}

void OptionReader::Read(std::string_view key, double* value) {
  const std::string* text = Find(key);
  if (text == nullptr) return;
  if (!ParseWhole(*text, value) || !std::isfinite(*value)) Reject(key, *text, "a finite number");
}

void OptionReader::Read(std::string_view key, int* value) {
  const std::string* text = Find(key);
  if (text == nullptr) return;
  if (!ParseWhole(*text, value)) Reject(key, *text, "an integer");
}

void OptionReader::Read(std::string_view key, bool* value) {
  const std::string* text = Find(key);
  if (text == nullptr) return;
  if (*text == "true" || *text == "yes" || *text == "1") {
    *value = true;
  } else if (*text == "false" || *text == "no" || *text == "0") {
    *value = false;
  } else {
    Reject(key, *text, "true or false");
  }
}

void OptionReader::Read(std::string_view key, std::string* value) {
  if (const std::string* text = Find(key)) *value = *text;
}

void OptionReader::Finish() const {
  for (const auto& [key, text] : options_) {
    if (known_.count(key) != 0) continue;
    std::string known;
    for (const std::string& k : known_) known += (known.empty() ? "" : ", ") + k;
    throw std::invalid_argument(backend_ + " has no option '" + key + "' (given '" + text +
                                "'); its options are: " + known);
  }
}

bool RangeCheck::Fail(std::string_view key, const std::string& value,
                      const std::string& expected) const {
  *why_ = backend_ + " option " + std::string(key) + " = " + value + ": expected " + expected;
  return false;
}

bool RangeCheck::Positive(std::string_view key, double value, std::string_view unit) const {
  return value > 0.0 || Fail(key, FormatNumber(value), "> 0" + std::string(unit));
}

bool RangeCheck::InRange(std::string_view key, double value, double lo, double hi) const {
  return (value >= lo && value <= hi) ||
         Fail(key, FormatNumber(value),
              "a value in [" + FormatNumber(lo) + ", " + FormatNumber(hi) + "]");
}

bool RangeCheck::AtLeast(std::string_view key, int value, int lo) const {
  return value >= lo || Fail(key, std::to_string(value), "an integer >= " + std::to_string(lo));
}

bool RangeCheck::InRange(std::string_view key, int value, int lo, int hi) const {
  return (value >= lo && value <= hi) ||
         Fail(key, std::to_string(value),
              "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

bool RangeCheck::OneOf(std::string_view key, const std::string& value,
                       std::initializer_list<std::string_view> allowed) const {
  std::string expected;
  for (std::string_view option : allowed) {
    if (value == option) return true;
    expected += (expected.empty() ? "" : " or ") + std::string(option);
  }
  return Fail(key, "'" + value + "'", expected);
}

}  // namespace cbfnav::solvers::internal
