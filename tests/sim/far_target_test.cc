// Targets beyond the paper's 1.1 m, in every direction (issue 10): a target within reach is
// landed on within 0.02 m; one beyond ends in the return to the base (or, near the edge, a
// landing); no flight climbs above the ceiling. Seed 7, which the mission's tuning never used.
#include <cmath>
#include <cstdio>
#include <ostream>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "cbfnav/core/mission/reachability.h"
#include "cbfnav/sim/mission/mission_config.h"
#include "cbfnav/sim/mission/mission_reach.h"

namespace cbfnav::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct FarTarget {
  double distance_m;
  double bearing_deg;  // from W's x axis, toward +y
};

void PrintTo(const FarTarget& far, std::ostream* out) {
  *out << far.distance_m << " m at " << far.bearing_deg << " deg";
}

std::string NameOf(const ::testing::TestParamInfo<FarTarget>& info) {
  char name[64];
  std::snprintf(name, sizeof(name), "d%02d_bearing%03d",
                static_cast<int>(std::lround(info.param.distance_m * 10)),
                static_cast<int>(std::lround(info.param.bearing_deg)));
  return name;
}

// Setting 1 with the target `distance_m` away at `bearing_deg`, turned like setting 1's (T's x
// axis 90 degrees clockwise of the bearing), and the a-priori direction toward it.
MissionScenario FarSetting(const FarTarget& far) {
  MissionScenario s =
      LoadMissionScenario(std::string(CBFNAV_SOURCE_DIR) + "/configs/setting1.yaml");
  const double bearing = far.bearing_deg * kDeg;
  s.sensing = Sensing::kIdeal;
  s.seed = 7;
  s.sim.world.p_W_T_m.head<2>() = far.distance_m * Eigen::Vector2d(std::cos(bearing),
                                                                  std::sin(bearing));
  s.sim.world.target_yaw_rad = bearing - 0.5 * std::numbers::pi;
  s.autopilot.mission.u_D_apriori = {std::cos(bearing), std::sin(bearing), 0.0};
  s.max_time_s = 150.0;
  return s;
}

class FarTargetFlight : public ::testing::TestWithParam<FarTarget> {};

TEST_P(FarTargetFlight, LandsWhenWithinReachAndEndsSafelyOtherwise) {
  const MissionScenario s = FarSetting(GetParam());
  const bool within_reach = TargetWithinReach(s);
  const MissionResult r = MissionSimulation(s).Run();
  SCOPED_TRACE(r.outcome + (within_reach ? ", within reach" : ", beyond reach"));
  if (within_reach) {
    EXPECT_EQ(r.outcome, "landed");
  } else {
    EXPECT_TRUE(r.outcome == "returned_to_base" || r.outcome == "landed") << r.outcome;
  }
  EXPECT_LE(r.landing_error_m, 0.02);  // on the target, or on the base's origin after a return
  // Never above the ceiling: the highest true altitude above the base's top surface.
  double highest_m = 0.0;
  for (const TrajectoryRow& row : r.rows) highest_m = std::max(highest_m, -row.p_W_D_true.z());
  EXPECT_LE(highest_m, s.autopilot.mission.max_altitude_m + 0.03);
  EXPECT_EQ(r.rotor_command_replacements, 0);
}

// Every direction once; near (1.5 m) to far beyond reach (3.5 m; 2.35 m is the reach at the
// switch bound under the 2.5 m ceiling, 2.74 m at the edge of the view: cbfnav reach).
INSTANTIATE_TEST_SUITE_P(
    EveryDirection, FarTargetFlight,
    ::testing::Values(FarTarget{1.5, 0}, FarTarget{2.2, 45}, FarTarget{2.6, 90},
                      FarTarget{3.0, 135}, FarTarget{3.5, 180}, FarTarget{1.8, 225},
                      FarTarget{2.3, 270}, FarTarget{2.9, 315}),
    NameOf);

TEST(Reachability, TheVcbfReachIsTheConesRadiusShiftedByTheCamera) {
  core::VisualLockingCbfParams vcbf;  // theta_f 50 deg, p_D^C = [-0.1, 0, 0.1]
  const double tan25 = std::tan(25.0 * kDeg);
  // Forward, the camera lags 0.1 m behind D: D may go 0.1 m past the cone's radius.
  EXPECT_NEAR(core::VcbfHorizontalReach(vcbf, {1.0, 0.0}, 1.1), 0.1 + 1.0 * tan25, 1e-12);
  // Backward, the camera leads: 0.1 m short of it.
  EXPECT_NEAR(core::VcbfHorizontalReach(vcbf, {-1.0, 0.0}, 1.1), 1.0 * tan25 - 0.1, 1e-12);
  // Sideways, |r u + c| = rho with c perpendicular: r = sqrt(rho^2 - 0.1^2).
  EXPECT_NEAR(core::VcbfHorizontalReach(vcbf, {0.0, 1.0}, 1.1),
              std::sqrt(tan25 * tan25 - 0.01), 1e-12);
  // At the camera's own height there is no cone.
  EXPECT_EQ(core::VcbfHorizontalReach(vcbf, {1.0, 0.0}, 0.1), 0.0);
}

TEST(Reachability, TheFarthestTargetIsSeenFromTheConesEdgeAtTheCeiling) {
  core::ReachParams p;  // ceiling 2.5 m, seen within 32 deg and 3 m, target 0.07 m up
  // From the edge at 2.5 m (0.1 + 2.4 tan 25 = 1.219 m out), 2.43 m above the target: within
  // 25 deg it is 2.43 tan 25 = 1.133 m farther; within 32 deg, 2.43 tan 32 = 1.518 m
  // (inside the 3 m range: sqrt(3^2 - 2.43^2) = 1.759 m).
  const double edge = 0.1 + 2.4 * std::tan(25.0 * kDeg);
  EXPECT_NEAR(core::ReachableTargetDistance(p, {1.0, 0.0}, 25.0 * kDeg),
              edge + 2.43 * std::tan(25.0 * kDeg), 2e-3);
  EXPECT_NEAR(core::ReachableTargetDistance(p, {1.0, 0.0}, 32.0 * kDeg),
              edge + 2.43 * std::tan(32.0 * kDeg), 2e-3);
  // A 4 m ceiling is range-bound: the farthest point at 3 m range is lower than the ceiling.
  p.max_altitude_m = 4.0;
  EXPECT_LT(core::ReachableTargetDistance(p, {1.0, 0.0}, 32.0 * kDeg), 3.0);
  // A target off the a-priori line is harder to reach than one on it.
  p.max_altitude_m = 2.5;
  EXPECT_TRUE(core::TargetSeenOnAscent(p, {2.3, 0.0}, {1.0, 0.0}, 25.0 * kDeg));
  EXPECT_FALSE(core::TargetSeenOnAscent(p, {2.3, 0.8}, {1.0, 0.0}, 25.0 * kDeg));
}

}  // namespace
}  // namespace cbfnav::sim
