// Barriers chosen by name in the mission file (issue 11): barriers that exist only in this test
// are registered, named in the mission file, and flown in the paper's setting 1.
#include <atomic>
#include <numbers>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cbfnav/core/barriers/barrier_registry.h"
#include "cbfnav/core/barriers/descending_cbf.h"
#include "cbfnav/core/barriers/visual_locking_cbf.h"
#include "cbfnav/core/mission/mission_barriers.h"
#include "mission_config_error.h"

namespace cbfnav::sim {
namespace {

using ::testing::HasSubstr;

std::atomic<long> g_cone_evaluations{0};
std::atomic<long> g_funnel_switches{0};

// The paper's VCBF under another name, counting its evaluations: flown in the built-in one's
// place it must give the built-in one's flight to the bit.
class CountingCone final : public core::BarrierFunction {
 public:
  explicit CountingCone(const core::VisualLockingCbfParams& params) : cone_(params) {}
  std::string_view name() const override { return "test_counting_cone"; }
  core::BarrierEvaluation Evaluate(const Eigen::Vector3d& p_D_W) const override {
    ++g_cone_evaluations;
    return cone_.Evaluate(p_D_W);
  }
  double kinematics_sign() const override { return cone_.kinematics_sign(); }

 private:
  core::VisualLockingCbf cone_;
};

// The paper's DCBF under another name, counting the switching rule's gains it is handed.
class CountingFunnel final : public core::BarrierFunction {
 public:
  std::string_view name() const override { return "test_counting_funnel"; }
  core::BarrierEvaluation Evaluate(const Eigen::Vector3d& p_T_D) const override {
    return funnel_.Evaluate(p_T_D);
  }
  void SetSwitchingParams(const core::DescendingCbfParams& params) override {
    ++g_funnel_switches;
    funnel_.set_params(params);
  }

 private:
  core::DescendingCbf funnel_;
};

// The test's barriers, registered once for the whole program (no test's own static state).
const bool kRegistered = [] {
  core::RegisterBarrier("test_counting_cone", [](config::ParameterReader& reader) {
    core::VisualLockingCbfParams p;  // the paper's cone, as setting1.yaml gives it
    reader.Vector3("p_D_C", &p.p_D_C);
    reader.Scalar("theta_f_rad", &p.theta_f_rad, 1e-3, 3.0);
    reader.RejectUnknownKeys();
    return std::make_unique<CountingCone>(p);
  });
  core::RegisterBarrier("test_counting_funnel", [](config::ParameterReader& reader) {
    reader.RejectUnknownKeys();
    return std::make_unique<CountingFunnel>();
  });
  return true;
}();

TEST(BarrierByName, TheMissionFileNamesBarriersThatOnlyThisTestKnows) {
  ASSERT_TRUE(kRegistered);
  const MissionScenario builtin = Setting1With("");
  EXPECT_EQ(builtin.autopilot.mission.ascending_barrier, "visual_locking");
  EXPECT_EQ(builtin.autopilot.mission.descending_barrier, "descending");
  const MissionScenario named = Setting1With(
      "  ascending_barrier: test_counting_cone\n"
      "  descending_barrier: test_counting_funnel\n");
  ASSERT_EQ(named.autopilot.mission.ascending_barrier, "test_counting_cone");

  g_cone_evaluations = 0;
  g_funnel_switches = 0;
  const MissionResult reference = MissionSimulation(builtin).Run();
  EXPECT_EQ(g_cone_evaluations, 0);
  const MissionResult flown = MissionSimulation(named).Run();
  // The mission filtered with the test's barriers (and the judge evaluated them) ...
  EXPECT_GT(g_cone_evaluations, 1000);
  EXPECT_GT(g_funnel_switches, 2);  // reset, approaching, landing, and the judge's copy
  // ... and, being the paper's barriers, flew the paper's flight to the bit.
  EXPECT_EQ(flown.outcome, "landed");
  ASSERT_EQ(flown.rows.size(), reference.rows.size());
  for (std::size_t k = 0; k < flown.rows.size(); ++k) {
    ASSERT_EQ(flown.rows[k].p_W_D_true, reference.rows[k].p_W_D_true) << "row " << k;
    ASSERT_EQ(flown.rows[k].u, reference.rows[k].u) << "row " << k;
    ASSERT_EQ(flown.rows[k].h_v, reference.rows[k].h_v) << "row " << k;
    ASSERT_EQ(flown.rows[k].h_d, reference.rows[k].h_d) << "row " << k;
  }
  ASSERT_EQ(flown.switches.size(), reference.switches.size());
  EXPECT_EQ(flown.switches.back().dcbf.K1, reference.switches.back().dcbf.K1);
}

TEST(BarrierByName, TheFilesParametersReachTheBarrier) {
  ASSERT_TRUE(kRegistered);
  // theta_f = pi/2: the cone's edge is the 45-degree line below the camera (at the origin here).
  const MissionScenario s = Setting1With(
      "  ascending_barrier: test_counting_cone\n"
      "  ascending_barrier_params: {theta_f_rad: 1.5707963267948966, p_D_C: [0, 0, 0]}\n");
  const auto cone = core::MakeAscendingBarrier(s.autopilot.mission);
  EXPECT_NEAR(cone->Evaluate({1.0, 0.0, 1.0}).h, 0.0, 1e-12);
  EXPECT_NEAR(cone->Evaluate({0.0, 0.0, 1.0}).h, std::numbers::pi / 4.0, 1e-12);
}

TEST(BarrierByName, BadNamesAndParametersAreConfigErrors) {
  ASSERT_TRUE(kRegistered);
  EXPECT_THAT(MissionConfigError("mission:\n  ascending_barrier: cone\n"),
              HasSubstr("test.yaml: mission.ascending_barrier = 'cone': unknown barrier 'cone'; "
                        "known: visual_locking, descending, rect_fov, test_counting_cone, "
                        "test_counting_funnel"));
  EXPECT_THAT(MissionConfigError("mission:\n  descending_barrier: descending\n"
                                 "  descending_barrier_params: {K4: 1}\n"),
              HasSubstr("mission.descending_barrier = 'descending': barrier 'descending': "
                        "unknown parameter 'K4'"));
  EXPECT_THAT(MissionConfigError("mission:\n  ascending_barrier_params: {theta_f_rad: 0.5}\n"),
              HasSubstr("ascending_barrier_params.theta_f_rad: the visual_locking barrier's cone "
                        "is the mission's p_D_C and theta_f"));
  EXPECT_THAT(MissionConfigError("mission:\n  ascending_barrier_params: {theta_f_rad: [a]}\n"),
              HasSubstr("test.yaml: mission.ascending_barrier_params.theta_f_rad = [a]: "
                        "expected a number or a list of numbers"));
}

}  // namespace
}  // namespace cbfnav::sim
