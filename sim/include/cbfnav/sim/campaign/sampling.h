#pragma once

#include "cbfnav/sim/campaign/campaign_spec.h"
#include "cbfnav/sim/campaign/run_outcome.h"

namespace cbfnav::sim {

/// The mission of run `run_index`: the base scenario with inputs drawn from the spec's ranges by
/// a generator seeded from (spec.seed, run_index) alone, so any shard reproduces any run.
MissionScenario SampleScenario(const MissionScenario& base, const CampaignSpec& spec,
                               int run_index, SampledInputs* inputs = nullptr);

}  // namespace cbfnav::sim
