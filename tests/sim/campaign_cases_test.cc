// Runs of the nominal campaign that failed, flown again as the campaign flies them (rect_fov
// with the robust margin, ideal sensing), each with the default that mends it and without it:
// the property holds with the default and is not a given of the run without it.
//  - The landing region (docs/deviations.md, "The landing region"): the landing hands over to
//    the touchdown 8 cm above K3, where the DCBF's funnel is still 2.9 cm wide, not 2 cm above
//    it, where it is 1.4 cm wide and a gust's drift is a violation. Seed 3, 5.3-5.8 m/s of mean
//    wind with turbulence (the two runs of the seed's 1000 where the default holds h_d >= -0.02
//    and 2 cm violates it below -0.05, with the sensor noise of 2026-12-25).
//  - The velocity gains scaled with the mass estimate (docs/deviations.md): light drones with
//    heavy inertia oscillated in the rect_fov ascent and took the base's array out of the image.
//    Seed 4, mass 0.83-0.84 and inertia 1.09-1.18 times the controller's: three of the five runs
//    of the seed's 1000 where the gains scaled hold h_v >= -0.02 and fixed gains dip below -0.03
//    (the deepest, -0.15 rad, and two others; the sensor noise of 2026-12-25).
//  - The approach guard (docs/rect_fov.md, "The level image test"): the switch judged on the
//    level camera's image, 17 degrees inside its edges, with the tilt-predicted rows. Seed 3:
//    two of the 118 runs of the seed's 1000 that lose the pose while approaching without it and
//    neither lose it nor see a target corner leave the image with it (the two with the target
//    out longest among those that lose the pose 0.07 s); and the far family's seed 2 run 312,
//    whose approach, switched 1 m from the target at 2.35 m, hunted between the box's corners
//    for 146 s until the timeout while the relaxed predicted rows were flown.
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "cbfnav/sim/campaign/campaign.h"

namespace cbfnav::sim {
namespace {

const std::string kConfigs = std::string(CBFNAV_SOURCE_DIR) + "/configs/";

CampaignConfig RobustRectFov(int seed) {
  CampaignConfig c = LoadCampaignConfig(kConfigs + "campaign_nominal.yaml");
  c.spec.seed = seed;
  core::MissionParams& mission = c.base.autopilot.mission;
  mission.robust_margin.enabled = true;
  mission.ascending_barrier = "rect_fov";
  return c;
}

constexpr int kWindyLandings[] = {68, 595};  // seed 3

TEST(LandingRegion, TheFunnelHoldsInWindDownToTheTouchdown) {
  const CampaignConfig c = RobustRectFov(3);
  ASSERT_EQ(c.base.autopilot.mission.landing_region_tolerance_m, 0.08);
  for (const int run : kWindyLandings) {
    const RunOutcome r = FlyRun(c.base, c.spec, run);
    EXPECT_TRUE(r.success) << "run " << run << ": " << r.cause;
    EXPECT_LT(r.landing_error_m, 0.02) << "run " << run;
    EXPECT_GE(r.min_h.at("h_d_landing"), -0.02) << "run " << run;
  }
}

TEST(LandingRegion, TwoCentimetresAboveK3TheFunnelIsNarrowerThanTheGustsMoveTheDrone) {
  CampaignConfig c = RobustRectFov(3);
  c.base.autopilot.mission.landing_region_tolerance_m = 0.02;
  for (const int run : kWindyLandings) {
    EXPECT_LT(FlyRun(c.base, c.spec, run).min_h.at("h_d_landing"), -0.05) << "run " << run;
  }
}

constexpr int kLightDrones[] = {161, 617, 625};  // seed 4

TEST(MassScaledGains, ALightDroneKeepsTheBaseInViewWhileAscending) {
  const CampaignConfig c = RobustRectFov(4);
  ASSERT_EQ(c.base.autopilot.flight.velocity.gain_reference_mass_kg, 2.0);
  for (const int run : kLightDrones) {
    const RunOutcome r = FlyRun(c.base, c.spec, run);
    EXPECT_LT(r.inputs.mass_scale, 0.85) << "run " << run;
    EXPECT_TRUE(r.success) << "run " << run << ": " << r.cause;
    EXPECT_GE(r.min_h.at("h_v_ascending"), -0.02) << "run " << run;
    EXPECT_EQ(r.markers_out_s.at("base_ascending"), 0.0) << "run " << run;
  }
}

TEST(MassScaledGains, WithFixedGainsTheLightDronesLoseTheLock) {
  CampaignConfig c = RobustRectFov(4);
  c.base.autopilot.flight.velocity.gain_reference_mass_kg = 0.0;
  for (const int run : kLightDrones) {
    EXPECT_LT(FlyRun(c.base, c.spec, run).min_h.at("h_v_ascending"), -0.03) << "run " << run;
  }
}

void GuardTheApproach(core::MissionParams* mission) {
  mission->switch_off_axis_from = core::SwitchAxis::kVertical;
  mission->switch_image_margin_rad = 17.0 * std::numbers::pi / 180.0;
  mission->tilt_prediction.enabled = true;
}

constexpr int kApproachesThatLoseTheTarget[] = {340, 760};  // seed 3

TEST(ApproachGuard, TheTargetStaysInTheImageAndThePoseFreshWhileApproaching) {
  CampaignConfig c = RobustRectFov(3);
  GuardTheApproach(&c.base.autopilot.mission);
  for (const int run : kApproachesThatLoseTheTarget) {
    const RunOutcome r = FlyRun(c.base, c.spec, run);
    EXPECT_TRUE(r.success) << "run " << run << ": " << r.cause;
    EXPECT_EQ(r.pose_lost_by_phase_s.at("approaching"), 0.0) << "run " << run;
    EXPECT_EQ(r.markers_out_s.at("target_approaching"), 0.0) << "run " << run;
  }
}

TEST(ApproachGuard, WithoutItTheApproachsFirstAccelerationTakesTheTargetOut) {
  const CampaignConfig c = RobustRectFov(3);
  for (const int run : kApproachesThatLoseTheTarget) {
    const RunOutcome r = FlyRun(c.base, c.spec, run);
    EXPECT_GT(r.pose_lost_by_phase_s.at("approaching"), 0.0) << "run " << run;
    EXPECT_GT(r.markers_out_s.at("target_approaching"), 0.25) << "run " << run;
  }
}

TEST(ApproachGuard, AHighApproachFliesToItsTargetRatherThanHuntingTheImagesEdge) {
  CampaignConfig c = LoadCampaignConfig(kConfigs + "campaign_far.yaml");
  c.spec.seed = 2;
  core::MissionParams& mission = c.base.autopilot.mission;
  mission.robust_margin.enabled = true;
  mission.ascending_barrier = "rect_fov";
  GuardTheApproach(&mission);
  const RunOutcome r = FlyRun(c.base, c.spec, 312);
  EXPECT_TRUE(r.success) << r.cause;
  EXPECT_LT(r.phase_time_s.at("approaching"), 40.0);
}

}  // namespace
}  // namespace cbfnav::sim
