#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "cbfnav/sim/mission/mission_simulation.h"

namespace cbfnav::sim {

/// A closed interval [min, max] to sample uniformly from; min == max fixes the value.
struct Range {
  double min = 0.0, max = 0.0;
};

/// A Monte Carlo campaign over one mission (docs/montecarlo.md): how many runs, the seed they
/// derive from, the ranges each run samples its inputs from and what counts as a failure.
struct CampaignSpec {
  int runs = 100;
  std::uint64_t seed = 1;
  Range wind_speed_mps{0.0, 6.0};                   ///< mean wind speed
  Range wind_direction_rad{-3.14159265358979, 3.14159265358979};  ///< from any direction
  bool turbulence = true;
  Range mass_scale{1.0, 1.0};        ///< true mass / the config's (the controller keeps m0)
  Range inertia_scale{1.0, 1.0};     ///< true inertia / the config's, all axes
  Range drag_scale{1.0, 1.0};        ///< every drag coefficient
  Range noise_sigma_dn{2.0, 2.0};    ///< camera read noise, 8-bit DN (camera sensing)
  Range latency_s{0.05, 0.05};       ///< of the sensing in use (camera or pose sensor)
  // Camera blur (camera sensing); unset: the mission's values.
  std::optional<Range> exposure_s;      ///< motion-blur exposure time, s, below 1 / camera rate
  std::optional<Range> optics_blur_px;  ///< optics point-spread, Gaussian sigma, px
  // Calibration errors (camera sensing): the renderer images with the true camera, the
  // estimator and the controller keep the mission's (believed) intrinsics and p_D^C.
  Range focal_length_error{0.0, 0.0};         ///< true focal length / believed - 1 (fx, fy)
  Range principal_point_offset_px{0.0, 0.0};  ///< |true - believed principal point|, any direction
  Range camera_position_error_m{0.0, 0.0};    ///< |true - believed p_D^C|, any direction in D
  Range camera_rotation_error_rad{0.0, 0.0};  ///< angle of the true mount's rotation, any axis
  /// Pose frames lost (the fault layer's frame_drop_probability); unset: the mission's.
  std::optional<Range> frame_drop_probability;
  double target_offset_m = 0.0;      ///< target position: a uniform disc of this radius, in W
  /// The far-target family: the target's distance and bearing from the base's origin, in W (the
  /// bearing is atan2(y_W, x_W): 0 along x_W, +pi/2 along y_W, to the right seen from above).
  /// Both or neither; when set, the mission's own target position is ignored (its height and
  /// heading kept) and target_offset_m must be 0.
  std::optional<Range> target_distance_m;
  std::optional<Range> target_bearing_rad;
  /// With a sampled bearing, the a-priori direction u_D points at it up to an error uniform in
  /// +-this (SampleScenario).
  double apriori_direction_error_rad = 0.0;
  double target_yaw_offset_rad = 0.0;  ///< target heading: uniform in +-this
  /// The funnel family: a discrete gust during the landing (LandingGustParams) with its peak
  /// speed from this range, toward any horizontal direction; unset: none. Its duration, and its
  /// onset after the landing phase starts, from the two ranges below.
  std::optional<Range> landing_gust_peak_mps;
  Range landing_gust_duration_s{1.0, 1.0};
  Range landing_gust_delay_s{0.0, 0.0};
  double start_offset_m = 0.0;       ///< start on the base: a uniform disc of this radius, in W
  double max_time_s = 120.0;         ///< the time limit; a run still flying then times out
  double landing_tolerance_m = 0.02; ///< a landing farther than this from T's origin fails
  /// A run fails when the true h_v while ascending or the true h_d while landing falls below
  /// -barrier_margin (take-off's h_v and approaching's h_d are recorded, not judged: those phases
  /// start outside their safe sets).
  double barrier_margin = 0.05;
  /// A run fails when its true altitude above the base's plane exceeded the mission's cap
  /// (AltitudeCapOverBase) by more than this, m.
  double altitude_tolerance_m = 0.05;

  /// Empty when valid, otherwise a message naming the key, its value and the expected range.
  std::string Validate() const;
  /// The limits that depend on the mission, for either sensing: exposure_s below one camera
  /// frame, latency_s within what the sensors can hold in flight.
  std::string ValidateFor(const MissionScenario& base) const;
};

/// Reads a campaign file: `mission:` (a mission file, relative to the campaign file's folder)
/// and `campaign:` (the spec's keys, docs/montecarlo.md). Throws std::invalid_argument naming
/// the key, the value and what was expected.
struct CampaignConfig {
  MissionScenario base;
  CampaignSpec spec;
  std::string mission_path;  ///< the mission file the campaign file names, resolved
};
CampaignConfig LoadCampaignConfig(const std::string& path);

}  // namespace cbfnav::sim
