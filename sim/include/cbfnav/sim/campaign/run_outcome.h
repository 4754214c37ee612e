#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>

#include <Eigen/Core>

namespace cbfnav::sim {

/// What one run sampled (besides the spec's fixed choices).
struct SampledInputs {
  std::uint64_t seed = 0;        ///< the run's scenario seed (wind, IMU, sensors)
  double wind_speed_mps = 0.0;
  double wind_direction_rad = 0.0;
  double mass_scale = 1.0, inertia_scale = 1.0, drag_scale = 1.0;
  double noise_sigma_dn = 0.0;
  double latency_s = 0.0;
  Eigen::Vector2d target_offset_W_m = Eigen::Vector2d::Zero();
  double target_yaw_offset_rad = 0.0;
  Eigen::Vector2d start_xy_W_m = Eigen::Vector2d::Zero();
  // What the run used (sampled, or the mission's value when the spec leaves it unset). Older
  // runs.csv files without these columns read back the CameraSensingParams defaults.
  double exposure_s = 0.0;
  double optics_blur_px = 0.5;
  double focal_length_error = 0.0;
  Eigen::Vector2d principal_point_offset_px = Eigen::Vector2d::Zero();   ///< true - believed
  Eigen::Vector3d camera_position_error_D_m = Eigen::Vector3d::Zero();  ///< true - believed p_D^C
  /// Rotation vector of the true mount relative to the believed one, in D:
  /// R_D_Copt(true) = Exp(this) R_D_Copt(believed).
  Eigen::Vector3d camera_rotation_error_D_rad = Eigen::Vector3d::Zero();
  double frame_drop_probability = 0.0;
  // The geometry the run flew (every campaign, sampled or the mission's): the target's distance
  // and bearing from the base's origin in W, and the direction of the a-priori velocity u_D's
  // horizontal part in D (which ascending holds aligned with W). Older files: 0.
  double target_distance_m = 0.0;
  double target_bearing_rad = 0.0;
  double apriori_direction_rad = 0.0;
  // The funnel family's landing gust (LandingGustParams); peak 0: none (older files too).
  double gust_peak_mps = 0.0;
  double gust_duration_s = 1.0;
  double gust_delay_s = 0.0;
  double gust_direction_rad = 0.0;

  bool operator==(const SampledInputs&) const = default;
};

/// The phases whose barrier minima and times a run records, in mission order. The markers' time
/// out of the real image is recorded for the base in the h_v phases, for the target in the h_d
/// phases.
inline constexpr const char* kBarrierVPhases[] = {"takeoff", "ascending"};
inline constexpr const char* kBarrierDPhases[] = {"approaching", "landing"};
inline constexpr const char* kTimedPhases[] = {"takeoff", "ascending", "approaching", "landing",
                                               "touchdown"};

/// One run of a campaign: its inputs, what happened and why it failed (empty when it succeeded).
struct RunOutcome {
  int index = 0;
  SampledInputs inputs;
  std::string outcome;             ///< MissionResult::outcome, or "error" when it threw
  bool success = false;
  std::string cause;               ///< empty, or the first failure rule (docs/montecarlo.md):
                                   ///< altitude_cap_exceeded, timeout, the outcome (crashed, ...),
                                   ///< not_returned_to_base, vcbf_violation, dcbf_violation,
                                   ///< landing_error, error
  std::string error;               ///< what the simulation threw (cause "error"), else empty
  double landing_error_m = 0.0, touchdown_speed_mps = 0.0, mission_time_s = 0.0;
  /// MissionResult::touchdown_nav_position_error_m, ..._velocity_error_mps (NaN: none).
  double nav_position_error_m = std::numeric_limits<double>::quiet_NaN();
  double nav_velocity_error_mps = std::numeric_limits<double>::quiet_NaN();
  double pose_lost_s = 0.0;        ///< MissionResult::pose_lost_s summed over the phases
  /// MissionResult::pose_lost_s per kTimedPhases phase, 0 in every phase the run entered
  /// without losing its pose (so a phase's share of runs with no loss can be read).
  std::map<std::string, double> pose_lost_by_phase_s;
  std::map<std::string, double> min_h;     ///< "h_v_takeoff", "h_d_landing", ... (true state)
  std::map<std::string, double> phase_time_s;
  /// Time the markers were out of the real image, s: "base_takeoff", "base_ascending",
  /// "target_approaching", "target_landing" (MissionResult::base_markers_out_s, ...).
  std::map<std::string, double> markers_out_s;
  double max_altitude_m = 0.0;     ///< MissionResult::max_altitude_m
  std::optional<bool> target_reachable;  ///< MissionResult::target_reachable
  double wall_time_s = 0.0;        ///< not written to CSV: it differs between identical runs

  bool operator==(const RunOutcome& other) const;  ///< all but wall_time_s
};

}  // namespace cbfnav::sim
