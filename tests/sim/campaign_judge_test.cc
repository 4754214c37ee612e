// The campaign's judge on hand-made mission results: the order of its failure rules, the VCBF
// while ascending and the DCBF while landing, the altitude cap, targets that cannot be reached,
// and a run whose simulation throws keeping its reason.
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "cbfnav/sim/campaign/campaign.h"

namespace cbfnav::sim {
namespace {

constexpr double kCap = 2.5;  // the highest altitude above the base the mission allows, m

// A clean landing: 1 cm from T's origin, every barrier held, below the cap.
MissionResult Landed() {
  MissionResult r;
  r.outcome = "landed";
  r.landed = true;
  r.landing_error_m = 0.01;
  r.max_altitude_m = 1.8;
  r.min_h_v["takeoff"] = -0.9;      // take-off starts outside the cone: not judged
  r.min_h_v["ascending"] = -0.01;
  r.min_h_d["approaching"] = -0.8;  // starts below the focus altitude: not judged
  r.min_h_d["landing"] = -0.01;
  return r;
}

std::string Cause(const MissionResult& r, const CampaignSpec& spec = {}) {
  return JudgeRun(0, {}, r, spec, kCap).cause;
}

TEST(JudgeRunTest, ACleanLandingSucceedsWhateverTheUnjudgedPhasesDid) {
  const RunOutcome r = JudgeRun(7, {}, Landed(), {}, kCap);
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.cause, "");
  EXPECT_EQ(r.index, 7);
  EXPECT_EQ(r.min_h.at("h_v_takeoff"), -0.9);
}

TEST(JudgeRunTest, TheVcbfIsJudgedWhileAscending) {
  // GIVEN the default margin 0.05: h_v = -0.05 is on the margin, -0.0501 beyond it.
  MissionResult r = Landed();
  r.min_h_v["ascending"] = -0.05;
  EXPECT_EQ(Cause(r), "");
  r.min_h_v["ascending"] = -0.0501;
  EXPECT_EQ(Cause(r), "vcbf_violation");
  // A wider margin lets it pass.
  CampaignSpec lenient;
  lenient.barrier_margin = 0.1;
  EXPECT_EQ(Cause(r, lenient), "");
}

TEST(JudgeRunTest, TheDcbfIsJudgedWhileLandingAfterTheVcbf) {
  MissionResult r = Landed();
  r.min_h_d["landing"] = -0.06;
  EXPECT_EQ(Cause(r), "dcbf_violation");
  r.min_h_v["ascending"] = -0.06;  // both violated: the earlier phase's rule comes first
  EXPECT_EQ(Cause(r), "vcbf_violation");
}

TEST(JudgeRunTest, AppliesTheFailureRulesInOrder) {
  MissionResult r = Landed();
  r.landing_error_m = 0.03;
  EXPECT_EQ(Cause(r), "landing_error");
  r.min_h_d["landing"] = -0.06;
  EXPECT_EQ(Cause(r), "dcbf_violation");
  r.outcome = "crashed";
  r.landed = false;
  EXPECT_EQ(Cause(r), "crashed");
  r.outcome = "timeout";
  EXPECT_EQ(Cause(r), "timeout");
  r.max_altitude_m = 13.0;  // the flyaway of issue 10: climbed until it timed out
  EXPECT_EQ(Cause(r), "altitude_cap_exceeded");
}

TEST(JudgeRunTest, AnyRunAboveTheCapFailsEvenALanding) {
  // GIVEN the default tolerance 0.05 m above the 2.5 m cap.
  MissionResult r = Landed();
  r.max_altitude_m = 2.55;
  EXPECT_EQ(Cause(r), "");
  r.max_altitude_m = 2.56;
  EXPECT_EQ(Cause(r), "altitude_cap_exceeded");
  r.target_reachable = false;
  r.outcome = "returned_to_base";
  r.landed = false;
  EXPECT_EQ(Cause(r), "altitude_cap_exceeded");
}

TEST(JudgeRunTest, TheCapCountsFromTheHigherRobotsTop) {
  // The mission caps the altitude above the phase's frame: over the target, whose top is 7 cm
  // above the base's, the drone may be 2.5 + 0.07 m above the base's plane.
  MissionScenario s;
  s.autopilot.mission.max_altitude_m = 2.5;
  s.sim.world.p_W_T_m = {1.1, -0.1, -0.07};
  EXPECT_DOUBLE_EQ(AltitudeCapOverBase(s), 2.57);
  s.sim.world.p_W_T_m.z() = 0.2;  // a target 20 cm below the base: the base's plane counts
  EXPECT_DOUBLE_EQ(AltitudeCapOverBase(s), 2.5);
}

TEST(JudgeRunTest, AnUnreachableTargetSucceedsByReturningToTheBaseOrByLandingOnIt) {
  MissionResult r = Landed();
  r.target_reachable = false;
  r.outcome = "returned_to_base";
  r.landed = false;
  r.landing_error_m = 2.3;  // measured from T: meaningless for a landing on the base
  EXPECT_EQ(Cause(r), "");
  r.min_h_v["ascending"] = -0.2;  // the way there still has to respect the VCBF
  EXPECT_EQ(Cause(r), "vcbf_violation");
  r = Landed();
  r.target_reachable = false;  // the target was said unreachable, yet the drone landed on it
  EXPECT_EQ(Cause(r), "");
  r.landing_error_m = 0.03;  // ... but not well enough
  EXPECT_EQ(Cause(r), "landing_error");
  r.outcome = "landed_off_target";
  r.landed = false;
  EXPECT_EQ(Cause(r), "landed_off_target");
  r.outcome = "crashed";
  EXPECT_EQ(Cause(r), "crashed");
  r.outcome = "timeout";
  EXPECT_EQ(Cause(r), "timeout");
}

TEST(JudgeRunTest, AReachableTargetMustBeLandedOn) {
  MissionResult r = Landed();
  r.outcome = "returned_to_base";
  r.landed = true;  // even if a mission counted its landing on the base as landed
  EXPECT_EQ(Cause(r), "returned_to_base");
  r.target_reachable = true;
  EXPECT_EQ(Cause(r), "returned_to_base");
  r.outcome = "landed";
  EXPECT_EQ(Cause(r), "");
  EXPECT_EQ(JudgeRun(0, {}, r, {}, kCap).target_reachable, std::optional<bool>(true));
}

TEST(JudgeRunTest, RecordsTheMarkersTimeOutOfTheImageAndTheAltitude) {
  MissionResult r = Landed();
  r.base_markers_out_s = {{"takeoff", 4.0}, {"ascending", 1.5}, {"approaching", 9.0}};
  r.target_markers_out_s = {{"approaching", 0.5}, {"landing", 0.0}};
  const RunOutcome o = JudgeRun(0, {}, r, {}, kCap);
  EXPECT_EQ(o.markers_out_s.at("base_takeoff"), 4.0);
  EXPECT_EQ(o.markers_out_s.at("base_ascending"), 1.5);
  EXPECT_EQ(o.markers_out_s.at("target_approaching"), 0.5);
  EXPECT_EQ(o.markers_out_s.at("target_landing"), 0.0);
  EXPECT_EQ(o.markers_out_s.count("base_approaching"), 0u) << "the base is judged where it is flown on";
  EXPECT_EQ(o.max_altitude_m, 1.8);
}

TEST(JudgeRunTest, RecordsThePoseLostTimeInEveryPhaseItEntered) {
  MissionResult r = Landed();
  r.phase_time_s = {{"takeoff", 5.0}, {"ascending", 20.0}, {"approaching", 8.0}, {"landing", 9.0}};
  r.pose_lost_s = {{"takeoff", 4.5}, {"landing", 0.25}};
  const RunOutcome o = JudgeRun(0, {}, r, {}, kCap);
  EXPECT_EQ(o.pose_lost_by_phase_s.at("takeoff"), 4.5);
  EXPECT_EQ(o.pose_lost_by_phase_s.at("ascending"), 0.0) << "entered, and never without a pose";
  EXPECT_EQ(o.pose_lost_by_phase_s.at("approaching"), 0.0);
  EXPECT_EQ(o.pose_lost_by_phase_s.at("landing"), 0.25);
  EXPECT_EQ(o.pose_lost_by_phase_s.count("touchdown"), 0u) << "not entered";
  EXPECT_EQ(o.pose_lost_s, 4.75);
}

TEST(FlyRunTest, ARunThatThrowsKeepsItsReason) {
  // GIVEN a time limit the mission refuses (above 36000 s): the simulation throws.
  CampaignSpec spec;
  spec.max_time_s = 1e6;
  const RunOutcome r = FlyRun(MissionScenario{}, spec, 3);
  EXPECT_EQ(r.outcome, "error");
  EXPECT_EQ(r.cause, "error");
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.error.find("max_time_s"), std::string::npos) << r.error;
  EXPECT_EQ(r.index, 3);
}

}  // namespace
}  // namespace cbfnav::sim
