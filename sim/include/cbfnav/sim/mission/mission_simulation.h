#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cbfnav/core/autopilot/autopilot.h"
#include "cbfnav/core/filters/safety_filter_registry.h"
#include "cbfnav/sim/faults/fault_spec.h"
#include "cbfnav/sim/mission/camera_pose_source.h"
#include "cbfnav/sim/plant/contact_model.h"
#include "cbfnav/sim/sim_config.h"

namespace cbfnav::sim {

/// Where the controller's relative pose comes from.
enum class Sensing {
  kCamera,  ///< rendered images through ArUco detection, PnP and Ceres (the default)
  kIdeal,   ///< the noisy relative-pose sensor
};

std::string_view ToString(Sensing sensing);

/// One complete simulated mission: the world, the drone, its software and how it senses.
struct MissionScenario {
  std::string name = "mission";
  SimConfig sim;                   ///< plant, world, wind, IMU and ideal pose sensor
  core::AutopilotParams autopilot; ///< mission, controllers, navigation, loop rates
  std::string filter = "cbf_qp";   ///< safety filter by name (core::KnownSafetyFilterNames)
  core::SafetyFilterOptions filter_options;  ///< its backend and fallback
  Sensing sensing = Sensing::kCamera;
  CameraSensingParams camera;
  Eigen::Vector2d start_xy_W_m = Eigen::Vector2d::Zero();  ///< resting on the base, m
  double start_yaw_rad = 0.0;
  double max_time_s = 300.0;       ///< a mission not landed by then has failed
  double settle_after_landing_s = 1.0;  ///< keep simulating this long after motors off
  std::uint64_t seed = 1;          ///< mixed into every random source (wind, IMU, sensors)
  FaultSpec faults;                ///< injected faults (none by default), docs/faults.md

  std::string Validate() const;
};

/// One row of trajectory.csv, logged at the position-loop rate.
struct TrajectoryRow {
  double t_s = 0.0;
  core::MissionPhase phase = core::MissionPhase::kTakeOff;
  Eigen::Vector3d p_W_D_true = Eigen::Vector3d::Zero();  ///< the drone in W, truth
  Eigen::Vector3d p_T_D_true = Eigen::Vector3d::Zero();  ///< the drone in T, truth
  Eigen::Vector3d p_D_W_true = Eigen::Vector3d::Zero();  ///< the base in D, truth
  std::optional<Eigen::Vector3d> p_W_D_est;  ///< from the navigator, when the base was seen
  std::optional<Eigen::Vector3d> p_T_D_est;  ///< when the target was seen
  Eigen::Vector3d v_W_true = Eigen::Vector3d::Zero();
  Eigen::Vector3d u_nom = Eigen::Vector3d::Zero();  ///< in the mission frame (D or T)
  Eigen::Vector3d u = Eigen::Vector3d::Zero();      ///< filtered, same frame
  Eigen::Vector3d v_des_i = Eigen::Vector3d::Zero();
  Eigen::Vector3d e_i = Eigen::Vector3d::Zero();    ///< velocity tracking error
  std::optional<double> h_v, h_d;                   ///< as the filter saw them (estimates)
  double h_v_true = 0.0, h_d_true = 0.0;            ///< of the true state
  core::DescendingCbfParams dcbf;
  double kappa_hat_N = 0.0, m_hat_kg = 0.0;
  bool pose_trusted = false;  ///< MissionCommand::pose_trusted (trajectory.csv's `filtered`)
  core::FilterStatus filter_status = core::FilterStatus::kFilterFailed;
  solvers::QpStatus qp_status = solvers::QpStatus::kNotSolved;
  bool fallback_used = false;  ///< the primary backend failed, u is the fallback's answer
  double solve_time_s = 0.0;
  core::PoseLossResponse pose_loss = core::PoseLossResponse::kNone;
  double wind_speed_mps = 0.0;
  Eigen::Vector4d rotor_speed_radps = Eigen::Vector4d::Zero();  ///< what the motors were sent
  /// Where the phase's protected layout images in the real camera, px: the outer corners
  /// (MarkerVisibility) of the base's array in take-off and ascending, of the target's from
  /// approaching to touchdown; NaN in other phases, far out of the image (ImageCorners), and
  /// onboard.
  std::array<Eigen::Vector2d, 4> protected_corners_px = NanCorners();

  static std::array<Eigen::Vector2d, 4> NanCorners() {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {Eigen::Vector2d(nan, nan), Eigen::Vector2d(nan, nan), Eigen::Vector2d(nan, nan),
            Eigen::Vector2d(nan, nan)};
  }
};

/// The columns of a trajectory row that the onboard software knows, as of the autopilot's last
/// step: the phase, the navigator's estimates, the mission's and the tracker's commands and
/// diagnostics. The truth, the wind and the rotor speeds are the caller's (left at their
/// defaults). The simulator and the companion-computer app (`cbfnav offboard`) log the same.
TrajectoryRow OnboardRow(double t_s, const core::Autopilot& autopilot,
                         const core::AutopilotOutput& out);

/// A position step on which the safety filter's primary backend failed: the fallback's answer
/// was flown (kFallback, or kRelaxed), or every backend failed and the hold command was.
struct FilterEvent {
  double t_s = 0.0;
  core::MissionPhase phase = core::MissionPhase::kTakeOff;
  core::FilterStatus status = core::FilterStatus::kFilterFailed;
  solvers::QpStatus qp_status = solvers::QpStatus::kNotSolved;  ///< the last backend's
  std::string message;  ///< the filter's, naming the failed backend and why
};

/// Order statistics of a sample, for the solver times.
struct TimeStats {
  double median_s = 0.0, p99_s = 0.0, max_s = 0.0;
  int count = 0;
};

struct MissionResult {
  /// "landed" (on the target), "returned_to_base" (landed back on the base: the ascent found no
  /// target within reach), "failsafe_landed" (descended in place with nothing to fly on),
  /// "landed_off_target", "crashed", "flipped" or "timeout".
  std::string outcome;
  bool landed = false;          ///< landed and at rest on the target's platform
  std::optional<Touchdown> touchdown;  ///< the landing's first contact
  /// Horizontal distance at touchdown from the origin of the site landed on (T, or W after a
  /// return to the base), m.
  double landing_error_m = 0.0;
  double touchdown_speed_mps = 0.0;
  /// The navigator's error at touchdown, in the frame of the site landed on (T, or W after a
  /// return to the base): |p_F^D estimated - true|, m, and |v_F estimated - true|, m/s. NaN
  /// without a touchdown, or when the navigator had never seen that site.
  double touchdown_nav_position_error_m = std::numeric_limits<double>::quiet_NaN();
  double touchdown_nav_velocity_error_mps = std::numeric_limits<double>::quiet_NaN();
  double mission_time_s = 0.0;  ///< until motors off (or the end of the run)
  std::vector<core::PhaseSwitch> switches;
  int switches_dropped = 0;  ///< switches beyond the mission's log capacity
  std::map<std::string, double> min_h_v;  ///< true h_v per phase (ascending, take-off)
  std::map<std::string, double> min_h_d;  ///< true h_d per phase (approaching, landing)
  std::map<std::string, double> phase_time_s;
  /// Time per phase flown without a fresh pose (holding or climbing to reacquire), s.
  std::map<std::string, double> pose_lost_s;
  /// Time per phase the markers were out of the real camera's image, s: some marker corner
  /// projected through the true camera and mount (CameraSensingParams::true_camera; with ideal
  /// sensing the mission's camera) from the true pose, every position step, fell outside the
  /// image or behind the camera (AllInImage). The base's in every phase entered, the target's
  /// while approaching and landing; empty when the layout has no markers.
  std::map<std::string, double> base_markers_out_s, target_markers_out_s;
  /// The highest true altitude above the base's plane (-z_W of the drone) during the flight, m.
  double max_altitude_m = 0.0;
  /// Whether the target could be reached from the true geometry; nullopt: not computed.
  std::optional<bool> target_reachable;
  TimeStats solve_time;
  std::map<std::string, int> filter_status_counts;
  std::map<std::string, int> qp_status_counts;
  int position_overruns = 0;
  int poses_rejected = 0;       ///< pose frames rejected as outliers (innovation gate)
  int poses_invalid = 0;        ///< pose frames with non-finite fields, rejected at the input
  int poses_out_of_order = 0;   ///< pose frames older than the newest fused one, dropped
  int imu_samples_rejected = 0; ///< IMU samples with non-finite fields, rejected at the input
  /// Steps on which the autopilot replaced an unusable mixer output by a safe airborne command
  /// (SafeRotorSpeeds); must be 0: it means a stage upstream let a broken value through.
  int rotor_command_replacements = 0;
  FaultCounts faults_injected;  ///< what the scenario's `faults` injected
  /// Position steps flown on the fallback backend's answer, and on the hold command because
  /// every backend failed.
  int fallback_events = 0;
  int backend_hold_events = 0;
  /// The first kMaxFilterEvents of those steps.
  std::vector<FilterEvent> filter_events;
  static constexpr std::size_t kMaxFilterEvents = 20;
  int camera_frames = 0;
  int camera_full_frames = 0;    ///< searched whole (the rest in tracked regions)
  int camera_whole_renders = 0;  ///< rendered whole (the rest only where searched)
  double render_time_s = 0.0, estimate_time_s = 0.0;
  double wall_time_s = 0.0;
  double real_time_factor = 0.0;  ///< simulated seconds per wall second
  std::vector<TrajectoryRow> rows;
};

/// The navigator's counters of what it refused (outliers, invalid, out-of-order poses, rejected
/// IMU samples) into a result: the simulator and `cbfnav offboard` report the same.
void RecordNavigatorCounts(const core::RelativeNavigator& navigator, MissionResult* result);

/// Progress of a running mission, for a progress line.
struct MissionProgress {
  double t_s = 0.0;
  core::MissionPhase phase = core::MissionPhase::kTakeOff;
  Eigen::Vector3d p_T_D_true = Eigen::Vector3d::Zero();
};

/// The closed loop: the plant at its RK4 rate with wind, the IMU and the pose source polled
/// every plant step, the autopilot's attitude loop every step and its position loop at its rate.
class MissionSimulation {
 public:
  /// Throws std::invalid_argument for an invalid scenario (the message names what is wrong).
  explicit MissionSimulation(const MissionScenario& scenario);
  ~MissionSimulation();

  /// Flies the mission. `progress` is called about once per simulated second; `observer` (camera
  /// sensing only) sees every rendered frame.
  MissionResult Run(const std::function<void(const MissionProgress&)>& progress = {},
                    CameraPoseSource::FrameObserver observer = {});

  const MissionScenario& scenario() const { return scenario_; }

 private:
  MissionScenario scenario_;
};

/// A seed for random source `index` derived from the scenario's seed.
std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t index);

}  // namespace cbfnav::sim
