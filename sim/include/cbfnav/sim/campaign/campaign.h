#pragma once

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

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
  double target_yaw_offset_rad = 0.0;  ///< target heading: uniform in +-this
  double start_offset_m = 0.0;       ///< start on the base: a uniform disc of this radius, in W
  double max_time_s = 120.0;         ///< the time limit; a run still flying then times out
  double landing_tolerance_m = 0.02; ///< a landing farther than this from T's origin fails
  /// A run fails when the true h_d in the landing phase falls below -barrier_margin (the other
  /// phases' minima are recorded, not judged: they may start outside their safe sets).
  double barrier_margin = 0.05;

  /// Empty when valid, otherwise a message naming the key, its value and the expected range.
  std::string Validate() const;
  /// The limits that depend on the mission, for either sensing: exposure_s below one camera
  /// frame, latency_s within what the sensors can hold in flight.
  std::string ValidateFor(const MissionScenario& base) const;
};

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

  bool operator==(const SampledInputs&) const = default;
};

/// The phases whose barrier minima and times a run records, in mission order.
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
  std::string cause;               ///< timeout, crashed, landed_off_target, not_landed,
                                   ///< barrier_violation, landing_error, error
  double landing_error_m = 0.0, touchdown_speed_mps = 0.0, mission_time_s = 0.0;
  std::map<std::string, double> min_h;     ///< "h_v_takeoff", "h_d_landing", ... (true state)
  std::map<std::string, double> phase_time_s;
  double wall_time_s = 0.0;        ///< not written to CSV: it differs between identical runs

  bool operator==(const RunOutcome& other) const;  ///< all but wall_time_s
};

/// The mission of run `run_index`: the base scenario with inputs drawn from the spec's ranges by
/// a generator seeded from (spec.seed, run_index) alone, so any shard reproduces any run.
MissionScenario SampleScenario(const MissionScenario& base, const CampaignSpec& spec,
                               int run_index, SampledInputs* inputs = nullptr);

/// Judges a finished run against the spec's failure rules (first failing rule is the cause:
/// timeout, not landed, barrier violation, landing error).
RunOutcome JudgeRun(int run_index, const SampledInputs& inputs, const MissionResult& result,
                    const CampaignSpec& spec);

/// Samples and flies one run; an exception becomes outcome "error". When `result` is given it
/// receives the whole MissionResult (trajectory rows included), e.g. to re-fly a worst run.
RunOutcome FlyRun(const MissionScenario& base, const CampaignSpec& spec, int run_index,
                  MissionResult* result = nullptr);

/// The `count` worst runs' indices, worst first: failures before successes, then the largest
/// landing error, then the lower index (the order of the worst-runs figure).
std::vector<int> WorstRuns(const std::vector<RunOutcome>& runs, int count);

/// The run indices of shard `shard` of `shards`: index % shards == shard.
std::vector<int> ShardIndices(int runs, int shard, int shards);

/// Flies `indices` on `jobs` threads (each run builds its own MissionSimulation). `progress`
/// (done, total), called after each run under a lock, may be empty. Returns runs by index.
/// `results`, when given, receives each run's whole MissionResult in the same order (meant for
/// a few runs, e.g. re-flying the worst: a result holds the trajectory).
std::vector<RunOutcome> RunCampaign(const MissionScenario& base, const CampaignSpec& spec,
                                    const std::vector<int>& indices, int jobs,
                                    const std::function<void(int, int)>& progress = {},
                                    std::vector<MissionResult>* results = nullptr);

/// Wilson score interval of a binomial proportion at normal quantile z (1.96: 95 %).
struct Interval {
  double low = 0.0, high = 0.0;
};
Interval WilsonInterval(int successes, int trials, double z = 1.96);

/// Linear-interpolated quantile q in [0, 1] of `values` (NaN when empty).
double Quantile(std::vector<double> values, double q);

/// The statistics of summary.json.
struct CampaignSummary {
  int runs = 0, successes = 0;
  double success_rate = 0.0;
  Interval success_ci95;
  int landed = 0;  ///< runs that touched down on the target (the landing errors' sample)
  double landing_error_p50_m = 0.0, landing_error_p90_m = 0.0, landing_error_p99_m = 0.0,
         landing_error_max_m = 0.0;
  struct Worst {
    double value = 0.0;
    int run = -1;
  };
  std::map<std::string, Worst> worst_min_h;        ///< per "h_v_takeoff" etc.
  std::map<std::string, double> mean_phase_time_s;  ///< over the runs that entered the phase
  std::map<std::string, int> failure_causes;
};
CampaignSummary Summarize(const std::vector<RunOutcome>& runs);

/// runs.csv: one row per run, inputs (degrees for angles, labelled) then outcomes. Numbers are
/// written with enough digits to read back exactly.
void WriteRunsCsv(const std::vector<RunOutcome>& runs, std::ostream& out);
/// Reads WriteRunsCsv's format, columns matched by the header's names (so older files without
/// the camera-error columns read too, with the SampledInputs defaults); throws
/// std::invalid_argument naming the source, the line and the column.
std::vector<RunOutcome> ReadRunsCsv(std::istream& in, const std::string& source);

/// Reads a campaign file: `mission:` (a mission file, relative to the campaign file's folder)
/// and `campaign:` (the spec's keys, docs/montecarlo.md). Throws std::invalid_argument naming
/// the key, the value and what was expected.
struct CampaignConfig {
  MissionScenario base;
  CampaignSpec spec;
};
CampaignConfig LoadCampaignConfig(const std::string& path);

}  // namespace cbfnav::sim
