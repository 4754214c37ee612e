#include "cbfnav/config/param_check.h"

#include <cmath>

#include "cbfnav/frames/format.h"

namespace cbfnav::config {

ParamCheck& ParamCheck::Fail(std::string_view name, const std::string& value,
                             std::string_view expected) {
  if (message_.empty()) {
    message_ = std::string(name) + " = " + value + ": expected " + std::string(expected);
  }
  return *this;
}

ParamCheck& ParamCheck::InRange(std::string_view name, double value, double lo, double hi) {
  if (std::isfinite(value) && value >= lo && value <= hi) return *this;
  return Fail(name, FormatNumber(value),
              "a number in [" + FormatNumber(lo) + ", " + FormatNumber(hi) + "]");
}

ParamCheck& ParamCheck::Positive(std::string_view name, double value) {
  if (std::isfinite(value) && value > 0.0) return *this;
  return Fail(name, FormatNumber(value), "a finite number > 0");
}

ParamCheck& ParamCheck::NonNegative(std::string_view name, double value) {
  if (std::isfinite(value) && value >= 0.0) return *this;
  return Fail(name, FormatNumber(value), "a finite number >= 0");
}

ParamCheck& ParamCheck::Positive(std::string_view name, const Eigen::Ref<const Eigen::VectorXd>& value) {
  if (value.allFinite() && (value.array() > 0.0).all()) return *this;
  return Fail(name, FormatVector(value), "finite components > 0");
}

ParamCheck& ParamCheck::NonNegative(std::string_view name, const Eigen::Ref<const Eigen::VectorXd>& value) {
  if (value.allFinite() && (value.array() >= 0.0).all()) return *this;
  return Fail(name, FormatVector(value), "finite components >= 0");
}

ParamCheck& ParamCheck::Finite(std::string_view name, const Eigen::Ref<const Eigen::VectorXd>& value) {
  if (value.allFinite()) return *this;
  return Fail(name, FormatVector(value), "finite components");
}

ParamCheck& ParamCheck::Require(bool ok, std::string_view what) {
  if (!ok && message_.empty()) message_ = "expected " + std::string(what);
  return *this;
}

}  // namespace cbfnav::config
