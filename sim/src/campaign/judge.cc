#include "cbfnav/sim/campaign/judge.h"

#include <algorithm>
#include <limits>

namespace cbfnav::sim {
namespace {

// The run's record of what happened, before it is judged.
RunOutcome Record(int run_index, const SampledInputs& inputs, const MissionResult& result) {
  RunOutcome r;
  r.index = run_index;
  r.inputs = inputs;
  r.outcome = result.outcome;
  r.landing_error_m = result.landing_error_m;
  r.touchdown_speed_mps = result.touchdown_speed_mps;
  r.mission_time_s = result.mission_time_s;
  r.nav_position_error_m = result.touchdown_nav_position_error_m;
  r.nav_velocity_error_mps = result.touchdown_nav_velocity_error_mps;
  for (const auto& [phase, t] : result.pose_lost_s) r.pose_lost_s += t;
  r.wall_time_s = result.wall_time_s;
  r.max_altitude_m = result.max_altitude_m;
  r.target_reachable = result.target_reachable;
  for (const auto& [phase, h] : result.min_h_v) r.min_h["h_v_" + phase] = h;
  for (const auto& [phase, h] : result.min_h_d) r.min_h["h_d_" + phase] = h;
  for (const char* phase : kTimedPhases) {
    if (const auto it = result.phase_time_s.find(phase); it != result.phase_time_s.end()) {
      r.phase_time_s[phase] = it->second;
      const auto lost = result.pose_lost_s.find(phase);
      r.pose_lost_by_phase_s[phase] = lost != result.pose_lost_s.end() ? lost->second : 0.0;
    }
  }
  const auto keep = [&r](const std::map<std::string, double>& out_s, const char* who,
                         const auto& phases) {
    for (const char* phase : phases) {
      if (const auto it = out_s.find(phase); it != out_s.end()) {
        r.markers_out_s[std::string(who) + "_" + phase] = it->second;
      }
    }
  };
  keep(result.base_markers_out_s, "base", kBarrierVPhases);
  keep(result.target_markers_out_s, "target", kBarrierDPhases);
  return r;
}

// How a run ended, judged by whether its target could be reached (empty: as it should).
std::string EndCause(const MissionResult& result, bool unreachable) {
  // A target the reach model calls out of reach may still be found (the model is conservative:
  // docs/mission.md): landing on it succeeds as well as the return does.
  if (unreachable && result.outcome == "returned_to_base") return "";
  if (result.landed && result.outcome == "landed") return "";
  return result.outcome.empty() ? "not_landed" : result.outcome;
}

}  // namespace

double AltitudeCapOverBase(const MissionScenario& flown) {
  return flown.autopilot.mission.max_altitude_m + std::max(0.0, -flown.sim.world.p_W_T_m.z());
}

RunOutcome JudgeRun(int run_index, const SampledInputs& inputs, const MissionResult& result,
                    const CampaignSpec& spec, double altitude_cap_m) {
  RunOutcome r = Record(run_index, inputs, result);
  // Take-off and approaching begin outside their safe sets (the base is not yet centred; the
  // DCBF's K3 is the focus altitude, above the take-off altitude), where the CBF only drives h
  // back up; ascending and landing begin inside, so there a negative h is a violation.
  const auto min_h = [&r](const char* key) {
    const auto it = r.min_h.find(key);
    return it == r.min_h.end() ? std::numeric_limits<double>::infinity() : it->second;
  };
  const bool unreachable = result.target_reachable.has_value() && !*result.target_reachable;
  if (result.max_altitude_m > altitude_cap_m + spec.altitude_tolerance_m) {
    r.cause = "altitude_cap_exceeded";
  } else if (result.outcome == "timeout") {
    r.cause = "timeout";
  } else if (std::string end = EndCause(result, unreachable); !end.empty()) {
    r.cause = std::move(end);
  } else if (min_h("h_v_ascending") < -spec.barrier_margin) {
    r.cause = "vcbf_violation";
  } else if (min_h("h_d_landing") < -spec.barrier_margin) {
    r.cause = "dcbf_violation";
  } else if (result.outcome != "returned_to_base" &&
             result.landing_error_m > spec.landing_tolerance_m) {
    r.cause = "landing_error";
  }
  r.success = r.cause.empty();
  return r;
}

}  // namespace cbfnav::sim
