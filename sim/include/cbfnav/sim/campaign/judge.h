#pragma once

#include "cbfnav/sim/campaign/campaign_spec.h"
#include "cbfnav/sim/campaign/run_outcome.h"

namespace cbfnav::sim {

/// Judges a finished run against the spec's failure rules (first failing rule is the cause:
/// timeout, not landed, barrier violation, landing error).
RunOutcome JudgeRun(int run_index, const SampledInputs& inputs, const MissionResult& result,
                    const CampaignSpec& spec);

}  // namespace cbfnav::sim
