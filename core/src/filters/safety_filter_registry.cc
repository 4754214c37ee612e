#include "cbfnav/core/filters/safety_filter_registry.h"

#include <stdexcept>

#include "cbfnav/core/filters/cbf_qp_filter.h"
#include "cbfnav/core/filters/passthrough_filter.h"

namespace cbfnav::core {
namespace {

std::unique_ptr<SafetyFilter> MakeCbfQp(const SafetyFilterOptions& options) {
  auto solver = solvers::MakeQpSolver(options.backend, options.backend_options);
  std::unique_ptr<solvers::QpSolver> fallback;
  if (!options.fallback_backend.empty()) fallback = solvers::MakeQpSolver(options.fallback_backend);
  return std::make_unique<CbfQpFilter>(std::move(solver), std::move(fallback));
}

std::unique_ptr<SafetyFilter> MakePassthrough(const SafetyFilterOptions&) {
  return std::make_unique<PassthroughFilter>();
}

struct FilterEntry {
  std::string_view name;
  std::unique_ptr<SafetyFilter> (*make)(const SafetyFilterOptions&);
};

// The one table of safety filters: a new filter is one file and one line here.
constexpr FilterEntry kFilters[] = {
    {"cbf_qp", &MakeCbfQp},
    {"passthrough", &MakePassthrough},
};

}  // namespace

std::vector<std::string> KnownSafetyFilterNames() {
  std::vector<std::string> names;
  for (const FilterEntry& entry : kFilters) names.emplace_back(entry.name);
  return names;
}

std::unique_ptr<SafetyFilter> MakeSafetyFilter(std::string_view name,
                                               const SafetyFilterOptions& options) {
  for (const FilterEntry& entry : kFilters) {
    if (entry.name == name) return entry.make(options);
  }
  std::string known;
  for (const std::string& n : KnownSafetyFilterNames()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown safety filter '" + std::string(name) + "'; known: " + known);
}

}  // namespace cbfnav::core
