#pragma once

#include <optional>
#include <string_view>

#include "cbfnav/core/frames/relative_pose.h"
#include "cbfnav/sim/plant/quadrotor_plant.h"

namespace cbfnav::sim {

/// Where the controller's relative pose (both robots' frames seen from the body D) comes from in
/// simulation: the ideal sensor here, or the synthetic camera followed by the marker-based
/// estimator, which render and measure from the same true state.
///
/// The simulation loop calls Poll() once per plant step. A source samples at its own rate and
/// delivers each measurement after its own latency: Poll() returns the measurement that becomes
/// available at t_s, stamped with the time it was taken (stamp_s <= t_s), or nullopt when none
/// arrives now. Poll() must not throw; a frame it could not measure has valid = false.
class RelativePoseSource {
 public:
  /// Which robots' frames the mission needs now.
  struct SoughtFrames {
    bool base = true;
    bool target = true;
  };

  virtual ~RelativePoseSource() = default;

  /// Tells the source which frames the mission needs from now on (both, until told): a source
  /// may spend less on looking for the others. The camera's search does; what it returns of a
  /// frame it still sees is unchanged.
  virtual void Seek(SoughtFrames /*frames*/) {}

  virtual std::optional<core::RelativePoseMeasurement> Poll(double t_s,
                                                            const PlantState& truth) = 0;

  /// Forgets measurements in flight and restarts the sampling clock (and any noise seed).
  virtual void Reset() = 0;

  /// A short name for logs ("ideal", "camera", ...).
  virtual std::string_view name() const = 0;
};

}  // namespace cbfnav::sim
