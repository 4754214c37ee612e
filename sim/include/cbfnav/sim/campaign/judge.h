#pragma once

#include "cbfnav/sim/campaign/campaign_spec.h"
#include "cbfnav/sim/campaign/run_outcome.h"

namespace cbfnav::sim {

/// The highest true altitude above the base's plane that a flown scenario allows, m: the
/// mission's max_altitude_m, which caps the altitude above the phase's frame (W or T), above the
/// higher of the base's and the target's tops.
double AltitudeCapOverBase(const MissionScenario& flown);

/// Judges a finished run against the spec's failure rules; the first that applies is the cause
/// (docs/montecarlo.md, "When a run fails"):
///  1. altitude_cap_exceeded: result.max_altitude_m above altitude_cap_m + altitude_tolerance_m;
///  2. timeout;
///  3. any end but "landed" (the outcome), or, with target_reachable == false, but "landed" or
///     "returned_to_base" (the reach model is conservative: a target it calls out of reach may
///     still be found);
///  4. vcbf_violation: the true h_v while ascending below -barrier_margin;
///  5. dcbf_violation: the true h_d while landing below -barrier_margin;
///  6. landing_error: a landing farther than landing_tolerance_m from T's origin.
RunOutcome JudgeRun(int run_index, const SampledInputs& inputs, const MissionResult& result,
                    const CampaignSpec& spec, double altitude_cap_m);

}  // namespace cbfnav::sim
