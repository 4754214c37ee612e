#include "offboard_command.h"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>

#include <nlohmann/json.hpp>

#include "cbfnav/core/filters/safety_filter_registry.h"
#include "cbfnav/estimation/camera_model.h"
#include "cbfnav/mavlink/connection.h"
#include "cbfnav/sim/mission/mission_config.h"
#include "link_timing.h"
#include "mission_output.h"
#include "offboard_adapter.h"
#include "offboard_camera.h"
#include "offboard_flight_log.h"
#include "offboard_session.h"
#include "offboard_truth.h"

namespace cbfnav::app {
namespace {

namespace px4 = mavlink::px4;

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }

double WallNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The latest telemetry, as the adapter needs it.
struct Telemetry {
  std::optional<mavlink::AttitudeQuaternion> attitude;
  std::optional<Eigen::Vector3d> v_ned;  // from LOCAL_POSITION_NED
  double v_stamp_s = -1e9;
  bool imu_seen = false;  // a HIGHRES_IMU has reached the navigator
  std::map<std::uint32_t, double> exposures_s;  // CAMERA_TRIGGER: sequence -> exposure time
};

}  // namespace

void AddOffboardCommand(CLI::App* app, OffboardCommand* o) {
  CLI::App* c = app->add_subcommand(
      "offboard", "Fly a PX4 vehicle over MAVLink from a camera stream (companion computer)");
  c->add_option("--config", o->config, "Mission file (e.g. configs/setting1.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--calibration", o->calibration, "Camera intrinsics (default: the mission file's)")
      ->check(CLI::ExistingFile);
  c->add_option("--vehicle", o->vehicle, "Vehicle file (default configs/px4/x500.yaml)")
      ->check(CLI::ExistingFile);
  c->add_option("--mavlink", o->mavlink,
                "Vehicle link: udp://[HOST]:PORT, udpout://HOST:PORT, serial://DEVICE[:BAUD]")
      ->capture_default_str();
  c->add_option("--video", o->video,
                "Camera: udp:PORT (RTP H.264), /dev/videoN, a GStreamer pipeline, a file, none")
      ->capture_default_str();
  c->add_option("--out", o->out, "Output folder")->capture_default_str();
  c->add_option("--truth", o->truth, "The simulator's truth.csv, merged into the outputs");
  c->add_option("--speed", o->speed, "Vehicle seconds per wall second (the simulator's)")
      ->check(CLI::Range(0.05, 20.0))
      ->capture_default_str();
  c->add_option("--max-time", o->max_time_s, "Stop after this many vehicle seconds");
  c->add_flag("--arm", o->arm, "Arm the vehicle (without it, wait for it to be armed)");
  c->add_flag("--dry-run", o->dry_run, "Command nothing: read, compute, log what would be sent");
  c->add_flag("!--no-plots", o->plots, "Skip the figures");
  c->add_flag("--quiet", o->quiet, "No progress line");
}

int RunOffboard(const OffboardCommand& o) {
  sim::MissionScenario scenario;
  Px4LinkConfig config;
  std::unique_ptr<core::Autopilot> autopilot;
  std::unique_ptr<mavlink::Connection> link;
  std::unique_ptr<OffboardCamera> camera;
  try {
    scenario = sim::LoadMissionScenario(o.config);
    if (!o.calibration.empty()) scenario.camera.camera = estimation::LoadCameraYaml(o.calibration);
    config = LoadPx4LinkConfig(o.vehicle.empty() ? DefaultVehicleFile() : o.vehicle);
    autopilot = std::make_unique<core::Autopilot>(
        scenario.autopilot, core::MakeSafetyFilter(scenario.filter, scenario.filter_options));
    link = std::make_unique<mavlink::Connection>(mavlink::OpenLink(o.mavlink), 1,
                                                 px4::kComponentOnboardComputer);
    if (o.video != "none") {
      camera = std::make_unique<OffboardCamera>(
          o.video, scenario.camera.camera,
          std::vector<estimation::MarkerLayout>{scenario.camera.base_layout,
                                                scenario.camera.target_layout},
          scenario.camera.localizer);
    }
  } catch (const std::exception& e) {
    std::cerr << "cbfnav offboard: " << e.what() << "\n";
    return 2;
  }
  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  if (ec) {
    std::cerr << "cbfnav offboard: cannot create " << o.out << ": " << ec.message() << "\n";
    return 3;
  }
  std::ofstream log_file(o.out + "/offboard.log");
  const auto log = [&](double t, const std::string& what) {
    char stamp[32];
    std::snprintf(stamp, sizeof(stamp), "[%8.3f s] ", t);
    log_file << stamp << what << "\n";
    log_file.flush();
    if (!o.quiet) std::fprintf(stderr, "\n%s%s\n", stamp, what.c_str());
  };
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);

  OffboardSession session(config.offboard, o.arm, o.dry_run, log);
  VehicleClock clock(o.speed);
  Telemetry tm;
  BarometerZero barometer_zero(config.offboard.barometer_zero_samples);
  long barometer_fused = 0;
  OffboardFlightLog flight(scenario, *autopilot);
  const double period = 1.0 / scenario.autopilot.position_rate_hz;  // vehicle seconds
  const double max_time = o.max_time_s > 0 ? o.max_time_s : scenario.max_time_s;
  log(0.0, "offboard: " + link->link().Describe() + ", camera " + o.video + ", " +
               std::to_string(o.speed) + "x real time" + (o.dry_run ? ", DRY RUN" : "") +
               (o.arm ? ", arming" : ", not arming"));
  if (o.dry_run) {
    log(0.0, "dry run: would send " + mavlink::ToString(px4::SetModeCommand(1, 1, px4::MainMode::kOffboard)) +
                 (o.arm ? " and " + mavlink::ToString(px4::ArmCommand(1, 1, true)) : ""));
  }

  const auto on_frame = [&](const mavlink::Decoded& frame) {
    const double wall = WallNow();
    std::optional<double> stamp;
    if (const auto* a = std::get_if<mavlink::AttitudeQuaternion>(&frame.message)) {
      stamp = a->time_boot_ms * 1e-3;
    } else if (const auto* p = std::get_if<mavlink::LocalPositionNed>(&frame.message)) {
      stamp = p->time_boot_ms * 1e-3;
    } else if (const auto* h = std::get_if<mavlink::HighresImu>(&frame.message)) {
      stamp = h->time_usec * 1e-6;
    }
    // The vehicle's clock from its stamped telemetry (from any system until a HEARTBEAT names
    // the vehicle); the session sees frames only on that clock.
    if (stamp && (session.target_system() == 0 || frame.system_id == session.target_system())) {
      clock.Observe(*stamp, wall);
    }
    if (!clock.synced()) return;
    const double t = clock.Now(wall);
    session.OnMessage(frame, t);
    if (frame.system_id != session.target_system()) return;
    if (const auto* a = std::get_if<mavlink::AttitudeQuaternion>(&frame.message)) {
      tm.attitude = *a;
    } else if (const auto* p = std::get_if<mavlink::LocalPositionNed>(&frame.message)) {
      tm.v_ned = px4::VelocityFromPx4(*p);
      tm.v_stamp_s = *stamp;
    } else if (const auto* h = std::get_if<mavlink::HighresImu>(&frame.message)) {
      // The navigator's IMU sample: HIGHRES_IMU's specific force and rate with the latest
      // attitude, its barometer, and the vehicle's velocity only when the config trusts it (a
      // PX4 without GPS or flow has none worth fusing: by default the markers and the barometer
      // aid the inertial filter alone).
      if (tm.attitude) {
        const bool velocity = config.offboard.fuse_vehicle_velocity && tm.v_ned &&
                              *stamp - tm.v_stamp_s < 0.1;
        const px4::ImuReading reading = px4::ImuFromPx4(*h);
        std::optional<double> baro_height_m;
        if (config.offboard.fuse_barometer && reading.pressure_altitude_m) {
          baro_height_m = barometer_zero.HeightAboveBoot(*reading.pressure_altitude_m);
          if (baro_height_m) ++barometer_fused;
        }
        autopilot->OnImu(ToAutopilotImu(
            reading, px4::InertialFromPx4(*tm.attitude, Eigen::Vector3d::Zero(), *stamp).q_N_D,
            *stamp, velocity ? tm.v_ned : std::nullopt, config.offboard.vehicle_velocity_sigma_mps,
            baro_height_m, config.offboard.barometer_sigma_m));
        tm.imu_seen = true;
      }
    } else if (const auto* c = std::get_if<mavlink::CameraTrigger>(&frame.message)) {
      tm.exposures_s[c->seq] = c->time_usec * 1e-6;
      while (tm.exposures_s.size() > 512) tm.exposures_s.erase(tm.exposures_s.begin());
    }
  };

  const double wall_start = WallNow();
  double next_step_wall = wall_start;
  double next_heartbeat_s = 0.0, next_dry_log_s = 0.0;
  std::optional<double> autopilot_t;  // the position loop's grid, vehicle time
  std::optional<double> last_frame_s;
  bool camera_lost_logged = false;
  int exit_code = 0;
  while (!g_stop) {
    link->Poll(std::max(0.0, next_step_wall - WallNow()), on_frame);
    const double wall = WallNow();
    if (wall < next_step_wall) continue;
    next_step_wall += period / o.speed;
    if (next_step_wall < wall) next_step_wall = wall + period / o.speed;  // stalled: restart
    if (!clock.synced()) {
      if (wall - wall_start > config.offboard.connect_timeout_s) {
        log(0.0, "no HEARTBEAT and telemetry from the vehicle on " + link->link().Describe() +
                     " within " + std::to_string(config.offboard.connect_timeout_s) + " s");
        exit_code = 4;
        break;
      }
      continue;
    }
    const double t = clock.Now(wall);

    // Camera frames: stamped with their exposure (the vehicle's CAMERA_TRIGGER for a tagged
    // frame), fed to the navigator, and remembered until the command that used them is sent.
    std::vector<double> exposures_fed;
    if (camera) {
      for (LocalizedFrame& f : camera->Take()) {
        const double received = clock.Now(f.received_wall_s);
        const auto it = f.tag ? tm.exposures_s.find(*f.tag) : tm.exposures_s.end();
        const bool exact = it != tm.exposures_s.end();
        const double exposure = exact ? it->second : received - config.offboard.video_latency_s;
        f.measurement.stamp_s = exposure;
        autopilot->OnPose(f.measurement);
        flight.OnFrame(received, exact);
        if (exact) exposures_fed.push_back(exposure);
        if (camera_lost_logged) {
          log(t, "camera: frames again after " + std::to_string(t - last_frame_s.value_or(0.0)) + " s");
          camera_lost_logged = false;
        }
        last_frame_s = received;
      }
      if (!camera_lost_logged && t - last_frame_s.value_or(0.0) > config.offboard.camera_timeout_s &&
          session.state() != SessionState::kConnecting) {
        log(t, "camera: no frame for " + std::to_string(t - last_frame_s.value_or(0.0)) +
                   " s (timeout " + std::to_string(config.offboard.camera_timeout_s) +
                   " s): the mission's marker-loss policy applies" + (camera->ended() ? "; the source ended" : ""));
        camera_lost_logged = true;
      }
    }

    const bool landed = autopilot->mission().phase() == core::MissionPhase::kLanded;
    const OffboardSession::Actions actions = session.Update(t, landed);
    if (session.finished()) break;
    AttitudeSetpoint setpoint = IdleSetpoint(
        tm.attitude ? core::HeadingOf(px4::InertialFromPx4(*tm.attitude, Eigen::Vector3d::Zero(), t)
                                          .q_N_D.toRotationMatrix())
                    : 0.0);
    if (actions.autopilot_flies && tm.attitude && tm.imu_seen) {
      // The position loop on its own grid; after a stall the grid restarts from now.
      if (!autopilot_t || t - *autopilot_t > 2.0 * period) autopilot_t = t;
      const core::AutopilotOutput& out = autopilot->Step(*autopilot_t, period);
      const Eigen::Quaterniond q_N_D =
          px4::InertialFromPx4(*tm.attitude, Eigen::Vector3d::Zero(), t).q_N_D;
      setpoint = SetpointFromAutopilot(*autopilot, out, q_N_D, config.thrust);
      if (out.position_step) flight.OnPositionStep(*autopilot_t, out, setpoint);
      *autopilot_t += period;
    }
    if (actions.send_setpoint) {
      link->Send(ToSetAttitudeTarget(setpoint, t, session.target_system(), session.target_component()));
      flight.OnSetpointSent(clock.Now(WallNow()), exposures_fed);
    } else if (o.dry_run && t >= next_dry_log_s && actions.autopilot_flies) {
      next_dry_log_s = t + 1.0;
      log(t, "dry run: would send " + mavlink::ToString(ToSetAttitudeTarget(
                                          setpoint, t, session.target_system(), session.target_component())));
    }
    for (const mavlink::CommandLong& command : actions.commands) {
      log(t, "offboard: sending " + mavlink::ToString(command));
      link->Send(command);
    }
    if (!o.dry_run && t >= next_heartbeat_s) {
      next_heartbeat_s = t + 1.0;
      mavlink::Heartbeat h;
      h.type = px4::kTypeOnboardController;
      h.autopilot = px4::kAutopilotInvalid;
      h.system_status = px4::kStateActive;
      link->Send(h);
    }
    if (!o.quiet && flight.ProgressDue(t)) {
      const std::optional<core::StampedFramePose> target =
          autopilot->navigator().Frame(core::RobotFrame::kTarget);
      const Eigen::Vector3d p_T = target ? target->pose.p_F_D() : Eigen::Vector3d::Constant(NAN);
      std::fprintf(stderr, "\r[%7.1f s] %-12s p_T_D = [%+.3f, %+.3f, %+.3f] m   ", t,
                   std::string(core::ToString(autopilot->mission().phase())).c_str(), p_T.x(),
                   p_T.y(), p_T.z());
    }
    if (t >= max_time) {
      log(t, "offboard: max time " + std::to_string(max_time) + " s reached");
      break;
    }
  }
  const double t_end = clock.synced() ? clock.Now(WallNow()) : 0.0;
  if (g_stop) log(t_end, "offboard: stopped by a signal");
  if (session.state() == SessionState::kLinkLost || exit_code == 4) {
    if (!session.error().empty()) std::cerr << "cbfnav offboard: " << session.error() << "\n";
    exit_code = 4;
  } else if (session.state() == SessionState::kFailed) {
    std::cerr << "cbfnav offboard: " << session.error() << "\n";
    exit_code = 1;
  }
  if (camera) flight.OnCameraEnd(camera->frames(), camera->bad_frames());
  camera.reset();

  sim::MissionResult result = flight.Finish(t_end);
  if (!o.truth.empty() && !result.rows.empty()) {
    try {
      MergeTruth(ReadTruth(o.truth, result.rows.back().t_s, 3.0), scenario.autopilot.mission,
                 &result);
    } catch (const std::exception& e) {
      std::cerr << "cbfnav offboard: " << e.what() << "\n";
    }
  }
  nlohmann::json summary = SummaryJson(scenario, result);
  summary["offboard"] = flight.Json(session, *link, o.speed, o.dry_run);
  summary["offboard"]["barometer"] = {
      {"readings_fused", barometer_fused},
      {"boot_altitude_m",
       barometer_zero.ready() ? nlohmann::json(barometer_zero.boot_altitude_m()) : nlohmann::json()}};
  try {
    WriteTrajectoryCsv(result, o.out + "/trajectory.csv");
    WriteSummary(summary, o.out + "/summary.json");
  } catch (const std::exception& e) {
    std::cerr << "cbfnav offboard: " << e.what() << "\n";
    return 3;
  }
  if (!o.quiet) {
    std::cout << "offboard: " << ToString(session.state()) << ", outcome " << result.outcome
              << ", landing error " << result.landing_error_m << " m, wrote " << o.out
              << "/trajectory.csv, " << o.out << "/summary.json, " << o.out << "/offboard.log\n";
  }
  // As for `cbfnav fly`: a failed figure is a warning, the flight's outcome decides.
  if (o.plots && !result.rows.empty()) MakeFigures(o.out, o.quiet, "cbfnav offboard");
  if (exit_code != 0) return exit_code;
  if (o.dry_run) return 0;
  return session.state() == SessionState::kDone && result.outcome != "landed_off_target" ? 0 : 1;
}

}  // namespace cbfnav::app
