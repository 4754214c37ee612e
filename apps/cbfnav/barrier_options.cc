#include "barrier_options.h"

#include "cbfnav/core/barriers/barrier_registry.h"

namespace cbfnav::app {
namespace {

void SetBarrier(const std::string& name, std::string* barrier, config::ParameterMap* params) {
  if (name.empty() || name == *barrier) return;
  *barrier = name;
  params->clear();
}

}  // namespace

void AddBarrierOptions(CLI::App* command, BarrierOptions* options) {
  command
      ->add_option("--ascending-barrier", options->ascending,
                   "Barrier of take-off and ascending, by name (overrides "
                   "mission.ascending_barrier)")
      ->check(CLI::IsMember(core::KnownBarrierNames()));
  command
      ->add_option("--descending-barrier", options->descending,
                   "Barrier of approaching and landing, by name (overrides "
                   "mission.descending_barrier)")
      ->check(CLI::IsMember(core::KnownBarrierNames()));
}

void SetBarriers(const BarrierOptions& options, core::MissionParams* mission) {
  SetBarrier(options.ascending, &mission->ascending_barrier, &mission->ascending_barrier_params);
  SetBarrier(options.descending, &mission->descending_barrier,
             &mission->descending_barrier_params);
}

}  // namespace cbfnav::app
