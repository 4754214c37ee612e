#include "fly_command.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "cbfnav/estimation/marker_localizer.h"
#include "cbfnav/sim/camera/frame_recorder.h"
#include "cbfnav/sim/mission/mission_config.h"
#include "data_dir.h"
#include "mission_output.h"

namespace cbfnav::app {

void AddFlyCommand(CLI::App* app, FlyCommand* o) {
  CLI::App* fly = app->add_subcommand("fly", "Fly one mission in simulation");
  fly->add_option("--config", o->config,
                  "Mission file (e.g. configs/setting1.yaml, or setting1.yaml: the installed one)")
      ->required()
      ->transform([](const std::string& path) { return ResolveConfig(path); })
      ->check(CLI::ExistingFile);
  fly->add_option("--backend", o->backend, "QP backend of the CBF filter (overrides the config)")
      ->check(CLI::IsMember(solvers::KnownQpSolverIds()));
  fly->add_option("--out", o->out, "Output folder")->capture_default_str();
  fly->add_option("--sensing", o->sensing, "camera (rendered images) or ideal (pose sensor)")
      ->check(CLI::IsMember({"camera", "ideal"}));
  fly->add_flag("--robust-lock", o->robust_lock,
                "Fly the ascent's VCBF in its robust form (mission.robust_margin, "
                "docs/robust_lock.md)");
  fly->add_option("--filter", o->filter, "Safety filter by name (overrides the config)")
      ->check(CLI::IsMember(core::KnownSafetyFilterNames()));
  AddBarrierOptions(fly, &o->barriers);
  fly->add_option("--fallback", o->fallback,
                  "Backend asked when the backend fails (empty: none; default: the config's)");
  fly->add_option("--seed", o->seed, "Seed of every random source (overrides the config)")
      ->check(CLI::NonNegativeNumber);
  fly->add_flag("--save-frames", o->save_frames,
                "Write the camera view with detections drawn to OUT/camera.avi");
  fly->add_flag("!--no-plots", o->plots, "Skip the figures");
  fly->add_flag("--strict", o->strict,
                "A figure that cannot be made fails the command (exit 3) instead of a warning");
  fly->add_flag("--quiet", o->quiet, "No progress line");
  fly->footer(
      "Exit codes: 0 landed on the target; 1 the mission ended otherwise (returned to the base, "
      "failsafe, crashed, timeout, ...); 2 bad input; 3 an output (trajectory.csv, summary.json, "
      "camera.avi, or with --strict a figure) could not be written.");
}

int RunFly(const FlyCommand& o) {
  sim::MissionScenario scenario;
  std::unique_ptr<sim::MissionSimulation> simulation;
  try {
    scenario = sim::LoadMissionScenario(o.config);
    if (!o.backend.empty()) scenario.filter_options.backend = o.backend;
    if (!o.sensing.empty()) {
      scenario.sensing = o.sensing == "camera" ? sim::Sensing::kCamera : sim::Sensing::kIdeal;
    }
    if (!o.filter.empty()) scenario.filter = o.filter;
    if (o.robust_lock) scenario.autopilot.mission.robust_margin.enabled = true;
    SetBarriers(o.barriers, &scenario.autopilot.mission);
    if (o.fallback != kFromConfig) scenario.filter_options.fallback_backend = o.fallback;
    if (o.seed >= 0) scenario.seed = static_cast<std::uint64_t>(o.seed);
    if (o.save_frames && scenario.sensing != sim::Sensing::kCamera) {
      throw std::invalid_argument(
          "--save-frames records the camera's view, but the sensing is ideal (no images): "
          "use --sensing camera, or drop --save-frames");
    }
    simulation = std::make_unique<sim::MissionSimulation>(scenario);
  } catch (const std::exception& e) {
    std::cerr << "cbfnav fly: " << e.what() << "\n";
    return 2;
  }

  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  if (ec) {
    std::cerr << "cbfnav fly: cannot create " << o.out << ": " << ec.message() << "\n";
    return 3;
  }

  std::unique_ptr<sim::FrameRecorder> recorder;
  sim::CameraPoseSource::FrameObserver observer;
  int frames_not_written = 0;
  const std::string video_path = o.out + "/camera.avi";
  if (o.save_frames) {
    recorder = std::make_unique<sim::FrameRecorder>(video_path, scenario.camera.rate_hz);
    const estimation::CameraModel camera = scenario.camera.camera;
    observer = [&recorder, &frames_not_written, camera](
                   const cv::Mat& image, const estimation::LocalizationFrame& frame) {
      if (!recorder->Write(estimation::Annotate(image, frame, camera))) ++frames_not_written;
    };
  }
  const auto progress = [&](const sim::MissionProgress& p) {
    if (o.quiet) return;
    std::fprintf(stderr, "\r[%7.1f s] %-12s p_T_D = [%+.3f, %+.3f, %+.3f] m   ", p.t_s,
                 std::string(core::ToString(p.phase)).c_str(), p.p_T_D_true.x(),
                 p.p_T_D_true.y(), p.p_T_D_true.z());
  };

  sim::MissionResult result;
  try {
    result = simulation->Run(progress, observer);
  } catch (const std::exception& e) {
    std::cerr << "\ncbfnav fly: the simulation stopped: " << e.what() << "\n";
    return 1;
  }
  if (!o.quiet) std::fprintf(stderr, "\n");

  const nlohmann::json summary = SummaryJson(scenario, result);
  try {
    WriteTrajectoryCsv(result, o.out + "/trajectory.csv");
    WriteSummary(summary, o.out + "/summary.json");
  } catch (const std::exception& e) {
    std::cerr << "cbfnav fly: " << e.what() << "\n";
    return 3;
  }
  if (recorder) {
    recorder.reset();  // closes the video
    if (frames_not_written > 0 || !std::filesystem::exists(video_path)) {
      std::cerr << "cbfnav fly: " << video_path << ": " << frames_not_written << " of "
                << result.camera_frames << " frames could not be written (no MJPG writer in "
                << "this OpenCV build, or the disk)\n";
      return 3;
    }
  }
  if (!o.quiet) {
    std::cout << "outcome: " << result.outcome << ", landing error "
              << result.landing_error_m << " m, touchdown " << result.touchdown_speed_mps
              << " m/s, mission " << result.mission_time_s << " s, " << result.real_time_factor
              << "x real time\n"
              << "wrote " << o.out << "/trajectory.csv, " << o.out << "/summary.json"
              << (o.save_frames ? ", " + video_path : std::string()) << "\n";
  }
  // A landing with a failed figure is still a landing: a warning, unless --strict.
  if (o.plots && !MakeFigures(o.out, o.quiet, "cbfnav fly") && o.strict) return 3;
  return result.landed ? 0 : 1;
}

}  // namespace cbfnav::app
