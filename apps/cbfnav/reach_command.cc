#include "reach_command.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <numbers>

#include "cbfnav/sim/mission/mission_config.h"
#include "cbfnav/sim/mission/mission_reach.h"
#include "data_dir.h"

namespace cbfnav::app {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

}  // namespace

void AddReachCommand(CLI::App* app, ReachCommand* o) {
  CLI::App* reach = app->add_subcommand(
      "reach", "How far away the ascent can find a target, against the ceiling");
  reach->add_option("--config", o->config, "Mission file (e.g. configs/setting1.yaml)")
      ->required()
      ->transform([](const std::string& path) { return ResolveConfig(path); })
      ->check(CLI::ExistingFile);
  reach->add_option("--sensing", o->sensing, "camera or ideal (default: the config's)")
      ->check(CLI::IsMember({"camera", "ideal"}));
  reach->add_option("--min-ceiling", o->min_ceiling_m, "Lowest ceiling of the table, m")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 100.0));
  reach->add_option("--max-ceiling", o->max_ceiling_m, "Highest ceiling of the table, m")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 100.0));
  reach->add_option("--step", o->step_m, "Ceiling step, m")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 10.0));
  reach->add_flag("--csv", o->csv, "Print only the table, as CSV (for plot_reachability.py)");
}

int RunReach(const ReachCommand& o) {
  sim::MissionScenario s;
  try {
    s = sim::LoadMissionScenario(o.config);
    if (!o.sensing.empty()) {
      s.sensing = o.sensing == "camera" ? sim::Sensing::kCamera : sim::Sensing::kIdeal;
    }
  } catch (const std::exception& e) {
    std::cerr << "cbfnav reach: " << e.what() << "\n";
    return 2;
  }
  if (o.min_ceiling_m > o.max_ceiling_m) {
    std::cerr << "cbfnav reach: --min-ceiling " << o.min_ceiling_m << " is above --max-ceiling "
              << o.max_ceiling_m << "\n";
    return 2;
  }
  const core::ReachParams params = sim::ReachParamsOf(s);
  const Eigen::Vector2d u_W = sim::AscentDirection_W(s);
  const double switch_rad = s.autopilot.mission.switch_max_off_axis_rad;
  if (!o.csv) {
    std::printf("%s, %s sensing: the target is seen within %.1f deg of the camera's axis, up to "
                "%.2f m; the switch waits for %.1f deg; visual lock %.0f deg; take-off %.2f m\n",
                o.config.c_str(), std::string(sim::ToString(s.sensing)).c_str(),
                params.detection_half_angle_rad * kDeg, params.detection_range_m,
                switch_rad * kDeg, params.vcbf.theta_f_rad * kDeg, params.takeoff_altitude_m);
  }
  std::printf(o.csv ? "ceiling_m,reach_at_switch_bound_m,reach_at_view_edge_m\n"
                    : "ceiling_m  reach_at_switch_bound_m  reach_at_view_edge_m\n");
  for (double ceiling = o.min_ceiling_m; ceiling <= o.max_ceiling_m + 1e-9; ceiling += o.step_m) {
    core::ReachParams at = params;
    at.max_altitude_m = ceiling;
    const double switching = core::ReachableTargetDistance(at, u_W, switch_rad);
    const double edge = core::ReachableTargetDistance(at, u_W, params.detection_half_angle_rad);
    std::printf(o.csv ? "%.3f,%.3f,%.3f\n" : "%9.2f  %23.3f  %20.3f\n", ceiling, switching, edge);
  }
  const Eigen::Vector2d p_W_T = s.sim.world.p_W_T_m.head<2>();
  const bool within = sim::TargetWithinReach(s);
  if (!o.csv) {
    const double bearing = std::atan2(u_W.x() * p_W_T.y() - u_W.y() * p_W_T.x(), u_W.dot(p_W_T));
    std::printf("this mission: ceiling %.2f m, target %.2f m away, %.1f deg off the a-priori "
                "direction: %s\n",
                params.max_altitude_m, p_W_T.norm(), bearing * kDeg,
                within ? "within reach" : "not within reach (expect the return to the base)");
  }
  return within ? 0 : 1;
}

}  // namespace cbfnav::app
