#include "cbfnav/sim/campaign/judge.h"

#include <limits>

namespace cbfnav::sim {

RunOutcome JudgeRun(int run_index, const SampledInputs& inputs, const MissionResult& result,
                    const CampaignSpec& spec) {
  RunOutcome r;
  r.index = run_index;
  r.inputs = inputs;
  r.outcome = result.outcome;
  r.landing_error_m = result.landing_error_m;
  r.touchdown_speed_mps = result.touchdown_speed_mps;
  r.mission_time_s = result.mission_time_s;
  r.wall_time_s = result.wall_time_s;
  for (const auto& [phase, h] : result.min_h_v) r.min_h["h_v_" + phase] = h;
  for (const auto& [phase, h] : result.min_h_d) r.min_h["h_d_" + phase] = h;
  // Take-off, ascending and approaching may begin outside their safe sets (the DCBF's K3 is the
  // focus altitude, above the take-off altitude), where the CBF only drives h back up; landing
  // begins inside, so only there is a negative h a violation.
  const auto landing = r.min_h.find("h_d_landing");
  const double worst_h =
      landing == r.min_h.end() ? std::numeric_limits<double>::infinity() : landing->second;
  for (const char* phase : kTimedPhases) {
    if (const auto it = result.phase_time_s.find(phase); it != result.phase_time_s.end()) {
      r.phase_time_s[phase] = it->second;
    }
  }
  if (result.outcome == "timeout") {
    r.cause = "timeout";
  } else if (!result.landed) {
    r.cause = result.outcome.empty() ? "not_landed" : result.outcome;
  } else if (worst_h < -spec.barrier_margin) {
    r.cause = "barrier_violation";
  } else if (result.landing_error_m > spec.landing_tolerance_m) {
    r.cause = "landing_error";
  }
  r.success = r.cause.empty();
  return r;
}

}  // namespace cbfnav::sim
