// The offboard app judged against the simulator's truth (offboard_truth.h): the true barrier
// values come from the barriers the mission names, not from the paper's VCBF and DCBF written
// out (issue 11).

#include <memory>

#include <gtest/gtest.h>

#include "cbfnav/core/barriers/barrier_registry.h"
#include "offboard_truth.h"

namespace cbfnav::app {
namespace {

// A barrier only this test has: a floor 2 m below the landing site's origin, h = 2 + z_T.
class Floor final : public core::BarrierFunction {
 public:
  std::string_view name() const override { return "test_floor"; }
  core::BarrierEvaluation Evaluate(const Eigen::Vector3d& p_T_D) const override {
    return {2.0 + p_T_D.z(), Eigen::Vector3d::UnitZ()};
  }
};

const bool kRegistered = [] {
  core::RegisterBarrier("test_floor", [](config::ParameterReader& reader) {
    reader.RejectUnknownKeys();
    return std::make_unique<Floor>();
  });
  return true;
}();

// The onboard log's one landing row at t = 10 s, merged with the truth at that time under a
// mission that descends with the test's barrier.
void MergeLandingRow(const TruthRow& truth, sim::MissionResult* result) {
  sim::TrajectoryRow row;
  row.t_s = 10.0;
  row.phase = core::MissionPhase::kLanding;
  result->rows.push_back(row);
  core::MissionParams mission;
  mission.descending_barrier = "test_floor";
  MergeTruth({truth}, mission, result);
}

TEST(OffboardTruth, TrueDescentValuesComeFromTheMissionsNamedBarrier) {
  ASSERT_TRUE(kRegistered);
  // GIVEN a landing row of the onboard log and the simulator's truth at that time
  sim::MissionResult result;
  TruthRow truth;
  truth.t_s = 10.0;
  truth.p_T_D = {0.3, 0.0, -0.5};  // 0.5 m above the target
  // WHEN the mission descends with the test's barrier
  MergeLandingRow(truth, &result);
  // THEN h_d_true is that barrier's value at the true position (the paper's DCBF would give
  // 0.5 - K3 = -1.25 here)
  EXPECT_EQ(result.rows[0].h_d_true, 1.5);
  EXPECT_EQ(result.min_h_d.at("landing"), 1.5);
}

TEST(OffboardTruth, OnAReturnToTheBaseTheDescentIsJudgedInTheBasesFrame) {
  ASSERT_TRUE(kRegistered);
  // GIVEN a landing row after the mission turned back to the base, 0.5 m above the base and
  // 1.5 m above the target's origin (the robots' tops differ)
  sim::MissionResult result;
  core::PhaseSwitch back;
  back.t_s = 8.0;
  back.to = core::MissionPhase::kLanding;
  back.site = core::LandingSite::kBase;
  result.switches.push_back(back);
  TruthRow truth;
  truth.t_s = 10.0;
  truth.p_W_D = {0.1, 0.0, -0.5};
  truth.p_T_D = {-1.0, 0.2, -1.5};
  MergeLandingRow(truth, &result);
  // THEN h_d is the barrier at the drone in W: 2 - 0.5 (in T it would be 2 - 1.5)
  EXPECT_EQ(result.rows[0].h_d_true, 1.5);
}

}  // namespace
}  // namespace cbfnav::app
