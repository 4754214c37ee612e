#pragma once

#include <memory>

#include "cbfnav/core/barriers/barrier_function.h"
#include "cbfnav/core/mission/mission_params.h"

namespace cbfnav::core {

/// The barrier of take-off and ascending that params.ascending_barrier names, from the registry
/// (barrier_registry.h) with params.ascending_barrier_params; "visual_locking" (eq. vcbf) takes
/// its cone from params.vcbf. Throws std::invalid_argument for an unknown name or a bad parameter.
std::unique_ptr<BarrierFunction> MakeAscendingBarrier(const MissionParams& params);

/// The barrier of take-off when it is not the ascending one, else null. A barrier of several rows
/// (rect_fov: the base array's corners in the image) cannot hold near the ground, where the array
/// overflows the image on opposite edges and their rows, each relaxed alone, conflict: take-off
/// then flies the paper's cone of params.vcbf, which only asks to climb while centring
/// (docs/rect_fov.md). `ascending` is MakeAscendingBarrier(params)'s barrier.
std::unique_ptr<BarrierFunction> MakeTakeOffBarrier(const MissionParams& params,
                                                    const BarrierFunction& ascending);

/// The rect_fov barrier of the target marker's corners in T (configs/layouts/target_marker.yaml:
/// x in [-0.135, -0.005] m, y in [-0.125, 0.005] m) with the mission's p_D_C, when
/// params.descending_fov_rows; else null. Its rows go beside the DCBF (docs/rect_fov.md).
std::unique_ptr<BarrierFunction> MakeDescendingFovBarrier(const MissionParams& params);

/// The same barrier when params.tilt_prediction.enabled, for the rows at the predicted attitude
/// (tilt_prediction.h); else null.
std::unique_ptr<BarrierFunction> MakeTiltImageBarrier(const MissionParams& params);

/// The same corners with params.switch_image_margin_rad inside each image edge, for the switching
/// guard (every row >= 0: the whole marker is that far inside the image); null when the margin
/// is negative (no image test).
std::unique_ptr<BarrierFunction> MakeSwitchImageBarrier(const MissionParams& params);

/// The barrier of approaching and landing that params.descending_barrier names, with
/// params.descending_barrier_params; the mission sets its funnel gains at every switch
/// (BarrierFunction::SetSwitchingParams, eq. K1_K2). Throws std::invalid_argument likewise.
std::unique_ptr<BarrierFunction> MakeDescendingBarrier(const MissionParams& params);

}  // namespace cbfnav::core
