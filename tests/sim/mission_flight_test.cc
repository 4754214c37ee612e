// End-to-end flights of the paper's two settings in 5 m/s of wind with turbulence, sized for CI:
// every backend lands within the paper's 0.02 m, the backends' trajectories agree, the switches
// follow the phase machine, and without the barriers the base leaves the view.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cbfnav/sim/mission/mission_config.h"

namespace cbfnav::sim {
namespace {

using core::MissionPhase;

MissionScenario Setting(const std::string& name, Sensing sensing, const std::string& backend) {
  MissionScenario s = LoadMissionScenario(std::string(CBFNAV_SOURCE_DIR) + "/configs/" + name +
                                          ".yaml");
  s.sensing = sensing;
  s.filter_options.backend = backend;
  s.filter_options.fallback_backend.clear();  // a failing backend must show, not be covered
  return s;
}

void ExpectLandedLikeThePaper(const MissionResult& r) {
  EXPECT_EQ(r.outcome, "landed");
  ASSERT_TRUE(r.touchdown.has_value());
  EXPECT_LE(r.landing_error_m, 0.02);  // the paper's landing platform tolerance
  EXPECT_LT(r.touchdown_speed_mps, 0.3);
  // The navigator's error at touchdown: finite, and close to what its last logged estimate of
  // T gave against the truth (the last position step is at most one step before touchdown).
  ASSERT_TRUE(std::isfinite(r.touchdown_nav_position_error_m));
  ASSERT_TRUE(std::isfinite(r.touchdown_nav_velocity_error_mps));
  EXPECT_LT(r.touchdown_nav_position_error_m, 0.05);
  EXPECT_LT(r.touchdown_nav_velocity_error_mps, 0.2);
  const TrajectoryRow* last = nullptr;
  for (const TrajectoryRow& row : r.rows) {
    if (row.t_s <= r.touchdown->t_s && row.p_T_D_est) last = &row;
  }
  ASSERT_NE(last, nullptr);
  EXPECT_NEAR(r.touchdown_nav_position_error_m, (*last->p_T_D_est - last->p_T_D_true).norm(),
              0.01);
  // take-off -> ascending -> approaching -> landing -> touchdown -> landed, in that order
  const MissionPhase expected[] = {MissionPhase::kAscending, MissionPhase::kApproaching,
                                   MissionPhase::kLanding, MissionPhase::kTouchdown,
                                   MissionPhase::kLanded};
  ASSERT_EQ(r.switches.size(), std::size(expected));
  for (std::size_t i = 0; i < r.switches.size(); ++i) EXPECT_EQ(r.switches[i].to, expected[i]);
  // The switch to T (setting 1: W turned by 90 degrees) adds no lurch: in the 3 s after it the
  // true horizontal speed stays below 0.3 m/s, the box's corner (0.14 m/s) and the tracking
  // error of a command that turns. Before the tracker's wind estimate was turned with the frame
  // it reached 0.34 m/s in setting 1 (the ascent's 0.24). (A comparison with the ascent's last
  // 3 s depended on whether the ascent's last turn fell before the switch or after it.)
  const double t_switch = r.switches[1].t_s;
  double after_mps = 0.0;
  for (const TrajectoryRow& row : r.rows) {
    const double speed = row.v_W_true.head<2>().norm();
    if (row.t_s >= t_switch && row.t_s < t_switch + 3.0) after_mps = std::max(after_mps, speed);
  }
  EXPECT_LT(after_mps, 0.3) << "at the switch to approaching, t = " << t_switch << " s";
  // The approach switch sets K3 = the focus altitude, the landing switch the landing altitude.
  EXPECT_EQ(r.switches[1].dcbf.K3, 1.75);
  EXPECT_EQ(r.switches[2].dcbf.K3, 0.35);
  // eq. (K1_K2) at the switching state, the ring at 1.25 times its radius
  // (mission.funnel_ring_ratio) and at least the minimum ring radius
  const double r_min = 0.2;  // mission.min_funnel_radius_m
  EXPECT_NEAR(r.switches[1].dcbf.K1,
              1.0 / std::max(1.5625 * r.switches[1].p_site_D.head<2>().squaredNorm(),
                             r_min * r_min),
              1e-6 * r.switches[1].dcbf.K1);
  EXPECT_NEAR(r.switches[2].dcbf.K1,
              1.0 / std::max(r.switches[2].p_site_D.head<2>().squaredNorm(), r_min * r_min),
              1e-6 * r.switches[2].dcbf.K1);
  EXPECT_NEAR(r.switches[2].dcbf.K2, -std::numbers::e * (r.switches[2].p_site_D.z() + 0.35), 1e-9);
}

class IdealSensingFlight : public ::testing::TestWithParam<std::string> {};

TEST_P(IdealSensingFlight, EveryBackendLandsAndTheTrajectoriesAgree) {
  const MissionResult analytic =
      MissionSimulation(Setting(GetParam(), Sensing::kIdeal, "analytic")).Run();
  ExpectLandedLikeThePaper(analytic);
  for (const std::string backend : {"nlopt", "ipopt"}) {
    const MissionResult r = MissionSimulation(Setting(GetParam(), Sensing::kIdeal, backend)).Run();
    SCOPED_TRACE(backend);
    ExpectLandedLikeThePaper(r);
    EXPECT_EQ(r.filter_status_counts.count("hold"), 0u);
    // Same seed, same world: in the air the trajectories differ only by the solvers' tolerances
    // (4e-7 m/s in the command at the first difference), which the closed loop carries through
    // the flight. How far depends on the realization: on setting 2 the ascent rides the VCBF's
    // relaxed rows for a second, where the difference grew to 0.1 mm, 0.22 mm and, with Boost's
    // normals (2026-12-25), 2.98 mm; on setting 1 it stays below 0.01 mm. A quarter of the
    // paper's 2 cm landing tolerance is the bound. From touchdown on, contact and the land
    // detector's thresholds make micrometres into different step counts, so only where the
    // drone lands is compared there.
    const std::size_t n = std::min(r.rows.size(), analytic.rows.size());
    double worst_m = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      if (r.rows[k].phase >= MissionPhase::kTouchdown ||
          analytic.rows[k].phase >= MissionPhase::kTouchdown) {
        break;
      }
      worst_m = std::max(worst_m, (r.rows[k].p_W_D_true - analytic.rows[k].p_W_D_true).norm());
    }
    EXPECT_LT(worst_m, 5e-3);
    EXPECT_NEAR(r.landing_error_m, analytic.landing_error_m, 0.005);
  }
}

INSTANTIATE_TEST_SUITE_P(PaperSettings, IdealSensingFlight,
                         ::testing::Values("setting1", "setting2"));

TEST(CameraSensingFlight, Setting1LandsOnTheMarkersAlone) {
  const MissionResult r = MissionSimulation(Setting("setting1", Sensing::kCamera, "analytic")).Run();
  ExpectLandedLikeThePaper(r);
  EXPECT_GT(r.camera_frames, 300);
}

// Rendering only the regions the tracked search reads is a saving, not a change: the flight is
// the same bit for bit with every frame rendered whole (first 26 s: take-off to landing).
TEST(CameraSensingFlight, RenderingOnlyTheSearchedRegionsFliesTheSameFlight) {
  MissionScenario s = Setting("setting1", Sensing::kCamera, "analytic");
  s.max_time_s = 26.0;
  ASSERT_TRUE(s.camera.render_searched_only) << "the default";
  const MissionResult regions = MissionSimulation(s).Run();
  s.camera.render_searched_only = false;
  const MissionResult whole = MissionSimulation(s).Run();
  ASSERT_EQ(regions.rows.size(), whole.rows.size());
  for (std::size_t i = 0; i < whole.rows.size(); ++i) {
    ASSERT_EQ(regions.rows[i].p_W_D_true, whole.rows[i].p_W_D_true) << "row " << i;
    ASSERT_EQ(regions.rows[i].v_W_true, whole.rows[i].v_W_true) << "row " << i;
  }
  EXPECT_EQ(regions.camera_full_frames, whole.camera_full_frames);
  EXPECT_EQ(whole.camera_whole_renders, whole.camera_frames);
  EXPECT_LT(regions.camera_whole_renders, 0.6 * regions.camera_frames);
  EXPECT_GT(regions.phase_time_s.count("landing"), 0u) << "the flight reached the landing";
}

// Resting on the base before lift-off the camera sees no whole marker, and its view does not
// change: it is searched whole only at the every-10th-frame rate; once airborne, with nothing
// tracked, every frame is (blind_search_frames) until the base is found.
TEST(CameraSensingFlight, TheCameraSearchesLittleOnTheGroundAndEveryFrameOnceAirborne) {
  MissionScenario s = Setting("setting1", Sensing::kCamera, "analytic");
  s.max_time_s = 7.0;
  // The take-off straight up: centring on the assumed start moves the drone sideways while it
  // is low, tilted, with a foot still on the pad after the body has risen (and with a foot on
  // the pad the base is not sought), so "airborne" would need the contact model's word.
  s.autopilot.start_on_base.enabled = false;
  struct Seen {
    double t_s;
    bool full, posed;
  };
  std::vector<Seen> frames;
  const MissionResult r = MissionSimulation(s).Run(
      {}, [&](const cv::Mat&, const estimation::LocalizationFrame& f) {
        bool posed = false;
        for (const auto& layout : f.layouts) posed = posed || layout.valid();
        frames.push_back({f.stamp_s, f.full_frame, posed});
      });
  ASSERT_FALSE(r.rows.empty());
  const double z0_m = r.rows.front().p_W_D_true.z();
  double lift_off_s = -1.0;  // z down: 5 mm up
  for (const TrajectoryRow& row : r.rows) {
    if (row.p_W_D_true.z() < z0_m - 0.005) {
      lift_off_s = row.t_s;
      break;
    }
  }
  ASSERT_GT(lift_off_s, 1.0) << "the drone rests on the base for a while";
  int on_ground = 0, on_ground_full = 0, airborne_blind = 0, airborne_blind_full = 0;
  bool seen = false;
  for (const Seen& f : frames) {
    seen = seen || f.posed;
    // The landing gear's feet leave the base about 0.5 s after the body has risen 5 mm.
    if (f.t_s < lift_off_s) {
      ++on_ground;
      on_ground_full += f.full;
    } else if (f.t_s > lift_off_s + 0.6 && !seen) {
      ++airborne_blind;
      airborne_blind_full += f.full;
    }
  }
  ASSERT_GT(on_ground, 20);
  EXPECT_LE(on_ground_full, on_ground / 10 + 1);
  EXPECT_GE(airborne_blind, 5) << "the base was found too soon after lift-off for this test";
  EXPECT_EQ(airborne_blind_full, airborne_blind);
}

TEST(PassthroughFlight, WithoutTheBarriersTheBaseLeavesTheView) {
  // GIVEN setting 1 with the target 1.8 m out (still within the proximity assumption: both robots
  // are in view from about 1.8 m up), so that the ascent is long, in calm air
  MissionScenario s = Setting("setting1", Sensing::kIdeal, "analytic");
  s.sim.world.p_W_T_m.x() = 1.8;
  s.sim.wind.mean_speed_mps = 0.0;
  s.sim.wind.turbulence = false;
  const MissionResult filtered = MissionSimulation(s).Run();
  s.filter = "passthrough";
  const MissionResult unfiltered = MissionSimulation(s).Run();
  // THEN with the VCBF the base stays in view while ascending (a few dropped frames when the
  // drone tilts to brake at the cone's edge); without it the drone flies out at the box speed,
  // the base leaves the view for seconds (the mission has to hold and climb to find it again)
  // and h_v goes further below the cone.
  ExpectLandedLikeThePaper(filtered);
  ExpectLandedLikeThePaper(unfiltered);  // thanks to the pose-loss policy, not to the barrier
  const auto lost = [](const MissionResult& r) {
    return r.pose_lost_s.count("ascending") ? r.pose_lost_s.at("ascending") : 0.0;
  };
  EXPECT_LT(lost(filtered), 1.0);  // 0.59 s measured with the tuned gamma_d = 30 (was 18: 0.4 s)
  EXPECT_GT(lost(unfiltered), 2.0);
  EXPECT_LT(unfiltered.min_h_v.at("ascending"), filtered.min_h_v.at("ascending") - 0.05);
}

TEST(LandingGustFlight, TheGustHitsOnlyAfterTheLandingStartsAndReachesThePlant) {
  // GIVEN setting 1 in calm air, flown without and with a 3 m/s gust of 1.5 s that starts 0.5 s
  // into the landing, toward +X_W
  MissionScenario s = Setting("setting1", Sensing::kIdeal, "analytic");
  s.sim.wind.mean_speed_mps = 0.0;
  s.sim.wind.turbulence = false;
  const MissionResult calm = MissionSimulation(s).Run();
  s.sim.wind.landing_gust = {3.0, 1.5, 0.5, 0.0};
  const MissionResult gusty = MissionSimulation(s).Run();
  ASSERT_EQ(calm.outcome, "landed");
  // THEN the two flights are the same row for row until the landing phase starts ...
  double landing_start_s = -1.0;
  for (const core::PhaseSwitch& sw : gusty.switches) {
    if (sw.to == MissionPhase::kLanding) landing_start_s = sw.t_s;
  }
  ASSERT_GT(landing_start_s, 0.0);
  double max_gust_mps = 0.0;
  std::size_t k = 0;
  for (; k < std::min(calm.rows.size(), gusty.rows.size()); ++k) {
    const TrajectoryRow &a = calm.rows[k], &b = gusty.rows[k];
    if (a.t_s <= landing_start_s + 0.5) {
      ASSERT_EQ(a.p_W_D_true, b.p_W_D_true) << "t = " << a.t_s;
      EXPECT_EQ(b.wind_speed_mps, 0.0);
    } else if (b.t_s <= landing_start_s + 2.0) {
      max_gust_mps = std::max(max_gust_mps, b.wind_speed_mps);
    }
  }
  // ... the recorded wind during the gust peaks at its 3 m/s (within a position step), and it
  // moves the drone: the landing differs.
  EXPECT_NEAR(max_gust_mps, 3.0, 0.05);
  EXPECT_NE(calm.landing_error_m, gusty.landing_error_m);
}

}  // namespace
}  // namespace cbfnav::sim
