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
  virtual ~RelativePoseSource() = default;

  virtual std::optional<core::RelativePoseMeasurement> Poll(double t_s,
                                                            const PlantState& truth) = 0;

  /// Forgets measurements in flight and restarts the sampling clock (and any noise seed).
  virtual void Reset() = 0;

  /// A short name for logs ("ideal", "camera", ...).
  virtual std::string_view name() const = 0;
};

}  // namespace cbfnav::sim
