#pragma once

// Parses a backend's SolverOptionMap into its typed Options (internal header).

#include <initializer_list>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>

#include "cbfnav/solvers/qp_solver_registry.h"

namespace cbfnav::solvers::internal {

/// Reads typed values out of a SolverOptionMap. Each Read leaves *value (its default) alone when
/// the key is absent and throws std::invalid_argument naming the backend, the key, the text and
/// the expected type when the text does not parse. Finish() rejects the keys nobody read.
class OptionReader {
 public:
  OptionReader(std::string_view backend, const SolverOptionMap& options)
      : backend_(backend), options_(options) {}

  void Read(std::string_view key, double* value);
  void Read(std::string_view key, int* value);
  void Read(std::string_view key, bool* value);
  void Read(std::string_view key, std::string* value);

  /// Throws std::invalid_argument for the first key that no Read asked for; the message lists
  /// the keys this backend knows.
  void Finish() const;

 private:
  const std::string* Find(std::string_view key);
  [[noreturn]] void Reject(std::string_view key, const std::string& text,
                           std::string_view expected) const;

  std::string backend_;
  const SolverOptionMap& options_;
  std::set<std::string, std::less<>> known_;
};

/// Throws std::invalid_argument with `why` unless options.IsValid(&why).
template <typename Options>
void RequireValid(const Options& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
}

/// Options::FromMap's common part: `read(reader, options)` reads every key into a default
/// Options, then unknown keys and out-of-range values are rejected (std::invalid_argument).
template <typename Options, typename ReadFn>
Options ParseOptions(std::string_view backend, const SolverOptionMap& map, ReadFn read) {
  Options parsed;
  OptionReader reader(backend, map);
  read(reader, parsed);
  reader.Finish();
  RequireValid(parsed);
  return parsed;
}

/// Range checks for Options::IsValid. Each returns false, with *why = "<backend> option <key> =
/// <value>: expected <range>", when the value is out of range, so checks chain with &&.
class RangeCheck {
 public:
  RangeCheck(std::string_view backend, std::string* why) : backend_(backend), why_(why) {}

  bool Positive(std::string_view key, double value, std::string_view unit = "") const;
  bool InRange(std::string_view key, double value, double lo, double hi) const;
  bool AtLeast(std::string_view key, int value, int lo) const;
  bool InRange(std::string_view key, int value, int lo, int hi) const;
  bool OneOf(std::string_view key, const std::string& value,
             std::initializer_list<std::string_view> allowed) const;

 private:
  bool Fail(std::string_view key, const std::string& value, const std::string& expected) const;

  std::string backend_;
  std::string* why_;
};

}  // namespace cbfnav::solvers::internal
