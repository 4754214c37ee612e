#pragma once

#include <string>
#include <string_view>

#include <Eigen/Core>

namespace cbfnav::config {

/// Validates a parameter struct field by field and keeps the first violation as
/// "<name> = <value>: expected <range>", so every Validate() names the field, its value and the
/// range it must lie in. Usage: `return ParamCheck().Positive("mass_kg", mass_kg).message();`
class ParamCheck {
 public:
  /// finite and lo <= value <= hi
  ParamCheck& InRange(std::string_view name, double value, double lo, double hi);
  /// finite and > 0
  ParamCheck& Positive(std::string_view name, double value);
  /// finite and >= 0
  ParamCheck& NonNegative(std::string_view name, double value);
  /// every component finite and > 0 (>= 0)
  ParamCheck& Positive(std::string_view name, const Eigen::Ref<const Eigen::VectorXd>& value);
  ParamCheck& NonNegative(std::string_view name, const Eigen::Ref<const Eigen::VectorXd>& value);
  /// every component finite
  ParamCheck& Finite(std::string_view name, const Eigen::Ref<const Eigen::VectorXd>& value);
  /// a relation between fields that InRange cannot express, e.g. "m_min_kg <= m_max_kg"
  ParamCheck& Require(bool ok, std::string_view what);

  /// Empty when every check passed.
  const std::string& message() const { return message_; }
  bool ok() const { return message_.empty(); }

 private:
  ParamCheck& Fail(std::string_view name, const std::string& value, std::string_view expected);

  std::string message_;
};

}  // namespace cbfnav::config
