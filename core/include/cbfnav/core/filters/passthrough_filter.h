#pragma once

#include "cbfnav/core/filters/safety_filter.h"

namespace cbfnav::core {

/// A comparison filter that ignores the barrier: u = u_nom clipped to the velocity box U (the
/// admissible set, which is the vehicle's limit, not part of the safety filter). It still reports
/// h and the margin, so a run shows exactly what the barrier would have prevented.
class PassthroughFilter final : public SafetyFilter {
 public:
  std::string_view name() const override { return "passthrough"; }

 private:
  void DoFilter(const FilterRequest& request, FilterResult* result) override;
};

}  // namespace cbfnav::core
