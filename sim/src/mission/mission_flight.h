#pragma once

// One flight of a mission scenario, in the steps MissionSimulation::Run takes: sense and control,
// record the position step, advance the plant, judge whether the flight has ended, summarize.

#include <memory>
#include <optional>
#include <vector>

#include "cbfnav/core/autopilot/autopilot.h"
#include "cbfnav/core/barriers/barrier_function.h"
#include "cbfnav/sim/faults/faulty_imu.h"
#include "cbfnav/sim/faults/faulty_pose_source.h"
#include "cbfnav/sim/faults/faulty_qp_solver.h"
#include "cbfnav/sim/mission/marker_visibility.h"
#include "cbfnav/sim/mission/mission_simulation.h"
#include "cbfnav/sim/plant/quadrotor_plant.h"
#include "cbfnav/sim/wind/dryden_wind.h"

namespace cbfnav::sim::internal {

/// The configured safety filter; with backend faults, the cbf_qp filter built around the
/// fault-injecting decorators (the registry builds the same filter without them).
struct SafetyFilterWithFaults {
  std::unique_ptr<core::SafetyFilter> filter;
  FaultyQpSolver* primary = nullptr;   ///< owned by filter; null without backend faults
  FaultyQpSolver* fallback = nullptr;  ///< owned by filter; null without fallback faults
};

/// The world, the drone, its sensors and software, and the judge's barriers at the true state,
/// for one flight. Writes into the MissionResult it is given.
class MissionFlight {
 public:
  MissionFlight(const MissionScenario& scenario, CameraPoseSource::FrameObserver observer,
                MissionResult* result);
  MissionFlight(const MissionFlight&) = delete;
  MissionFlight& operator=(const MissionFlight&) = delete;

  double time_s() const { return plant_.time_s(); }
  double dt_s() const { return plant_.dt_s(); }
  MissionProgress Progress() const;

  /// Polls the IMU and the pose source at the plant's time and steps the autopilot.
  const core::AutopilotOutput& Control();
  /// Records a position step: its trajectory row with the truth, and the per-phase statistics.
  void RecordPositionStep(const core::AutopilotOutput& out);
  /// Steps the plant and the wind with the rotors' command, and notes the landing's touchdown.
  void Advance(const core::AutopilotOutput& out);
  /// The flight has ended: crashed or flipped (the outcome is set), at rest after landing, or
  /// out of time (the outcome is set).
  bool Ended();
  /// The result's summary, once the flight has ended.
  void Summarize();

 private:
  // The navigator's error at the landing's touchdown against the truth (MissionResult).
  void RecordNavigatorErrorAtTouchdown();
  // The air's velocity in W now: the turbulent wind, plus the landing gust while it blows.
  Eigen::Vector3d WindNow_W() const;

  const MissionScenario& s_;
  MissionResult* result_;
  World world_;
  QuadrotorPlant plant_;
  DrydenWind wind_;
  LandingGust gust_;
  FaultyImu imu_;
  std::unique_ptr<RelativePoseSource> pose_source_;
  CameraPoseSource* camera_ = nullptr;       // pose_source_ or the source inside it
  FaultyPoseSource* pose_faults_ = nullptr;  // pose_source_ with pose faults
  SafetyFilterWithFaults filter_;
  core::Autopilot autopilot_;
  std::unique_ptr<core::BarrierFunction> true_vcbf_;
  std::unique_ptr<core::BarrierFunction> true_dcbf_;
  // The real camera, for the time the markers were out of its image.
  MarkerVisibility visibility_;
  std::vector<double> solve_times_;
  std::optional<double> motors_off_s_;
  int touchdowns_before_ = 0;
};

}  // namespace cbfnav::sim::internal
