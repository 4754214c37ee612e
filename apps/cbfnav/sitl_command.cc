#include "sitl_command.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <numbers>
#include <thread>

#include <nlohmann/json.hpp>

#include "cbfnav/core/mission/mission_barriers.h"
#include "cbfnav/mavlink/connection.h"
#include "cbfnav/sim/mission/camera_pose_source.h"
#include "cbfnav/sim/mission/mission_config.h"
#include "cbfnav/sim/sensors/sample_clock.h"
#include "link_timing.h"
#include "sitl_camera.h"
#include "sitl_vehicle.h"

namespace cbfnav::app {
namespace {

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }

using Clock = std::chrono::steady_clock;

constexpr double kCrashSpeed_mps = 1.5;  // arriving faster than this breaks the landing gear

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

sim::Surface SurfaceUnder(const sim::QuadrotorPlant& plant) {
  for (int foot = 0; foot < 4; ++foot) {
    if (plant.contact().foot_surface(foot) != sim::Surface::kNone) {
      return plant.contact().foot_surface(foot);
    }
  }
  return sim::Surface::kNone;
}

void WriteTruthHeader(std::ostream& out) {
  out << "t_s,mode,armed,x_W_m,y_W_m,z_W_m,x_T_m,y_T_m,z_T_m,x_D_W_m,y_D_W_m,z_D_W_m,"
         "vx_W_mps,vy_W_mps,vz_W_mps,qw_W_D,qx_W_D,qy_W_D,qz_W_D,h_v_true,feet_in_contact,"
         "surface,setpoint_age_s\n";
}

// h_v_true is the mission's own ascending barrier (the one its file names) at the true state.
void WriteTruthRow(std::ostream& out, const SitlVehicle& v,
                   const core::BarrierFunction& ascending) {
  const sim::PlantState& x = v.truth();
  const Eigen::Vector3d p_T = v.world().ToTarget(x.p_W_D);
  const Eigen::Vector3d p_D_W = -(x.q_W_D.conjugate() * x.p_W_D);
  const double age = std::min(v.setpoint_age_s(), 1e6);
  out << v.time_s() << ',' << ToString(v.mode()) << ',' << (v.armed() ? 1 : 0);
  for (const Eigen::Vector3d& e : {x.p_W_D, p_T, p_D_W, x.v_W}) {
    out << ',' << e.x() << ',' << e.y() << ',' << e.z();
  }
  out << ',' << x.q_W_D.w() << ',' << x.q_W_D.x() << ',' << x.q_W_D.y() << ',' << x.q_W_D.z()
      << ',' << ascending.Evaluate(p_D_W).h << ',' << v.plant().contact().feet_in_contact() << ','
      << sim::ToString(SurfaceUnder(v.plant())) << ',' << age << '\n';
  out.flush();  // the offboard app's --truth reads it while this process runs
}

nlohmann::json TruthSummary(const sim::MissionScenario& scenario, const SitlVehicle& v,
                            const std::string& outcome, const mavlink::Connection& link,
                            const SitlCamera* camera, double speed, double wall_s) {
  nlohmann::json touchdown = nullptr;
  double landing_error = -1.0;
  if (const auto& td = v.landing_touchdown()) {
    landing_error = td->p_T_D.head<2>().norm();
    touchdown = {{"t_s", td->t_s},
                 {"surface", sim::ToString(td->surface)},
                 {"p_T_D_m", {td->p_T_D.x(), td->p_T_D.y(), td->p_T_D.z()}},
                 {"vertical_speed_mps", td->vertical_speed_mps}};
  }
  nlohmann::json events = nlohmann::json::array();
  for (const VehicleEvent& e : v.events()) {
    events.push_back({{"t_s", e.t_s}, {"what", e.what}, {"setpoint_age_s", e.setpoint_age_s}});
  }
  const IntervalStats intervals = Intervals(v.setpoint_times_s());
  return {
      {"scenario", scenario.name},
      {"speed", speed},
      {"outcome", outcome},
      {"touchdown", touchdown},
      {"landing_error_m", landing_error >= 0.0 ? nlohmann::json(landing_error) : nullptr},
      {"events", events},
      {"setpoints",
       {{"received", v.setpoints_received()},
        {"invalid", v.invalid_setpoints()},
        {"interval_median_s", intervals.median_s},
        {"interval_p99_s", intervals.p99_s},
        {"interval_max_s", intervals.max_s},
        {"jitter_std_s", intervals.std_s}}},
      {"commands_received", v.commands_received()},
      {"messages_sent", link.sent()},
      {"decoder", DecoderJson(link.stats())},
      {"camera",
       {{"frames_written", camera ? camera->frames_written() : 0},
        {"frames_dropped", camera ? camera->frames_dropped() : 0},
        {"render_time_s", camera ? camera->render_time_s() : 0.0}}},
      {"vehicle_time_s", v.time_s()},
      {"wall_time_s", wall_s},
  };
}

}  // namespace

void AddSitlCommand(CLI::App* app, SitlCommand* o) {
  CLI::App* sitl = app->add_subcommand(
      "sitl", "Run the simulator as a MAVLink vehicle (PX4-like) for `cbfnav offboard`");
  sitl->add_option("--config", o->config, "Mission file (plant, wind, world, camera)")
      ->required()
      ->check(CLI::ExistingFile);
  sitl->add_option("--vehicle", o->vehicle, "Vehicle file (default configs/px4/x500.yaml)")
      ->check(CLI::ExistingFile);
  sitl->add_option("--mavlink", o->mavlink, "Link to the companion computer")->capture_default_str();
  sitl->add_option("--video", o->video, "Camera stream: udp://HOST:PORT, a file, or none")
      ->capture_default_str();
  sitl->add_option("--out", o->out, "Folder for truth.csv and truth.json")->capture_default_str();
  sitl->add_option("--speed", o->speed, "Vehicle seconds per wall second (both sides agree)")
      ->check(CLI::Range(0.05, 20.0))
      ->capture_default_str();
  sitl->add_option("--max-time", o->max_time_s, "Stop after this many vehicle seconds");
  sitl->add_option("--seed", o->seed, "Seed of wind and IMU noise (overrides the config)")
      ->check(CLI::NonNegativeNumber);
  sitl->add_flag("--keep-running", o->keep_running, "Do not exit once landed and disarmed");
  sitl->add_flag("--quiet", o->quiet, "No progress line");
}

int RunSitl(const SitlCommand& o) {
  sim::MissionScenario scenario;
  Px4LinkConfig config;
  std::unique_ptr<SitlVehicle> vehicle;
  std::unique_ptr<mavlink::Connection> link;
  std::unique_ptr<SitlCamera> camera;
  try {
    scenario = sim::LoadMissionScenario(o.config);
    if (o.seed >= 0) scenario.seed = static_cast<std::uint64_t>(o.seed);
    config = LoadPx4LinkConfig(o.vehicle.empty() ? DefaultVehicleFile() : o.vehicle);
    vehicle = std::make_unique<SitlVehicle>(scenario, config);
    link = std::make_unique<mavlink::Connection>(mavlink::OpenLink(o.mavlink), 1,
                                                 mavlink::px4::kComponentAutopilot);
    if (o.video != "none") camera = std::make_unique<SitlCamera>(scenario.camera, vehicle->world(), o.video);
  } catch (const std::exception& e) {
    std::cerr << "cbfnav sitl: " << e.what() << "\n";
    return 2;
  }
  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  std::ofstream truth(o.out + "/truth.csv");
  if (ec || !truth) {
    std::cerr << "cbfnav sitl: cannot write " << o.out << "/truth.csv\n";
    return 3;
  }
  truth.precision(9);
  WriteTruthHeader(truth);
  const std::unique_ptr<core::BarrierFunction> ascending =
      core::MakeAscendingBarrier(scenario.autopilot.mission);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  if (!o.quiet) {
    std::cerr << "cbfnav sitl: vehicle on " << link->link().Describe() << ", camera "
              << o.video << ", " << o.speed << "x real time\n";
  }

  const double max_time = o.max_time_s > 0 ? o.max_time_s : scenario.max_time_s;
  sim::SampleClock camera_clock(scenario.camera.rate_hz), truth_clock(100.0), progress_clock(1.0);
  std::vector<mavlink::Message> out;
  std::uint32_t frame_sequence = 0;
  std::size_t events_logged = 0;
  std::string outcome = "stopped";
  bool tipped_after_disarm = false;
  const auto wall_start = Clock::now();
  const auto handle = [&](const mavlink::Decoded& frame) { vehicle->Receive(frame, &out); };
  while (!g_stop) {
    // Real time (times `speed`): the vehicle's clock may not run ahead of the wall's.
    const double ahead_s = vehicle->time_s() - o.speed * Seconds(Clock::now() - wall_start);
    link->Poll(ahead_s > 0.0 ? std::min(ahead_s / o.speed, 0.002) : 0.0, handle);
    if (ahead_s > 0.0) {
      for (const auto& m : out) link->Send(m);
      out.clear();
      continue;
    }
    vehicle->Step(&out);
    const double t = vehicle->time_s();
    if (camera && camera_clock.Due(t) && camera->Offer(sim::BodyPose(vehicle->truth()), frame_sequence)) {
      out.push_back(mavlink::CameraTrigger{static_cast<std::uint64_t>(std::llround(t * 1e6)),
                                           frame_sequence});
      ++frame_sequence;
    }
    for (const auto& m : out) link->Send(m);
    out.clear();
    if (truth_clock.Due(t)) WriteTruthRow(truth, *vehicle, *ascending);
    for (; events_logged < vehicle->events().size(); ++events_logged) {
      const VehicleEvent& e = vehicle->events()[events_logged];
      if (!o.quiet) std::fprintf(stderr, "\n[%7.2f s] %s\n", e.t_s, e.what.c_str());
    }
    if (!o.quiet && progress_clock.Due(t)) {
      const Eigen::Vector3d p_T = vehicle->world().ToTarget(vehicle->truth().p_W_D);
      std::fprintf(stderr, "\r[%7.1f s] %-11s %s p_T_D = [%+.3f, %+.3f, %+.3f] m   ", t,
                   ToString(vehicle->mode()), vehicle->armed() ? "armed   " : "disarmed",
                   p_T.x(), p_T.y(), p_T.z());
    }
    // A crash is a hard arrival or a flip; a failsafe landing on the ground is a landing.
    const Eigen::Vector3d z_D_W = vehicle->truth().q_W_D * Eigen::Vector3d::UnitZ();
    const auto& touchdown = vehicle->plant().contact().last_touchdown();
    if (touchdown && touchdown->vertical_speed_mps > kCrashSpeed_mps) {
      outcome = "crashed";
      break;
    }
    const bool tipped = z_D_W.z() < std::cos(80.0 * std::numbers::pi / 180.0);
    if (tipped && vehicle->armed()) {
      outcome = "flipped";
      break;
    }
    if (tipped && !tipped_after_disarm) {
      // Disarmed on a platform's edge, it fell over: the flight was over, the landing spot poor.
      tipped_after_disarm = true;
      if (!o.quiet) std::fprintf(stderr, "\n[%7.2f s] tipped over after disarming\n", t);
    }
    if (!o.keep_running && vehicle->FlightOver(1.0)) {
      const sim::Surface on = vehicle->disarmed_on();
      outcome = on == sim::Surface::kTargetPlatform ? "landed_on_target"
                : on == sim::Surface::kBasePlatform ? "landed_on_base"
                                                     : "landed_on_ground";
      break;
    }
    if (t >= max_time) {
      outcome = "timeout";
      break;
    }
  }
  if (!o.quiet) std::fprintf(stderr, "\n");
  const double wall_s = Seconds(Clock::now() - wall_start);
  nlohmann::json summary =
      TruthSummary(scenario, *vehicle, outcome, *link, camera.get(), o.speed, wall_s);
  summary["tipped_over_after_disarm"] = tipped_after_disarm;
  std::ofstream(o.out + "/truth.json") << summary.dump(2) << "\n";
  if (!o.quiet) {
    std::cout << "sitl: " << outcome << ", landing error " << summary["landing_error_m"]
              << " m, wrote " << o.out << "/truth.csv, " << o.out << "/truth.json\n";
  }
  return outcome == "crashed" || outcome == "flipped" || outcome == "timeout" ? 1 : 0;
}

}  // namespace cbfnav::app
