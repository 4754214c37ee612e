#include "cbfnav/sim/campaign/run_outcome.h"

#include <algorithm>
#include <cmath>

namespace cbfnav::sim {
namespace {

bool Same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

bool SameMap(const std::map<std::string, double>& a, const std::map<std::string, double>& b) {
  return a.size() == b.size() &&
         std::equal(a.begin(), a.end(), b.begin(), [](const auto& x, const auto& y) {
           return x.first == y.first && Same(x.second, y.second);
         });
}

}  // namespace

bool RunOutcome::operator==(const RunOutcome& o) const {
  return index == o.index && inputs == o.inputs && outcome == o.outcome && success == o.success &&
         cause == o.cause && Same(landing_error_m, o.landing_error_m) &&
         Same(touchdown_speed_mps, o.touchdown_speed_mps) &&
         Same(mission_time_s, o.mission_time_s) && Same(nav_position_error_m, o.nav_position_error_m) &&
         Same(nav_velocity_error_mps, o.nav_velocity_error_mps) && Same(pose_lost_s, o.pose_lost_s) &&
         SameMap(min_h, o.min_h) &&
         SameMap(phase_time_s, o.phase_time_s) && error == o.error &&
         SameMap(markers_out_s, o.markers_out_s) &&
         SameMap(pose_lost_by_phase_s, o.pose_lost_by_phase_s) &&
         Same(max_altitude_m, o.max_altitude_m) &&
         target_reachable == o.target_reachable;
}

}  // namespace cbfnav::sim
