#include "cbfnav/core/mission/mission_barriers.h"

#include <numbers>
#include <stdexcept>
#include <string>

#include "cbfnav/core/barriers/barrier_registry.h"

namespace cbfnav::core {

std::unique_ptr<BarrierFunction> MakeAscendingBarrier(const MissionParams& params) {
  config::ParameterMap barrier_params = params.ascending_barrier_params;
  if (params.ascending_barrier == "rect_fov") {
    // One camera position for every barrier of the camera's view.
    if (barrier_params.contains("p_D_C")) {
      throw std::invalid_argument(
          "ascending_barrier_params.p_D_C: the rect_fov barrier's camera is the mission's p_D_C");
    }
    const Eigen::Vector3d& p_D_C = params.vcbf.p_D_C;
    barrier_params["p_D_C"] = {p_D_C.x(), p_D_C.y(), p_D_C.z()};
  }
  if (params.ascending_barrier == "visual_locking") {
    // One cone for the barrier, the reachability check and the switching guard.
    for (const char* key : {"p_D_C", "theta_f_rad"}) {
      if (barrier_params.contains(key)) {
        throw std::invalid_argument(
            std::string("ascending_barrier_params.") + key +
            ": the visual_locking barrier's cone is the mission's p_D_C and theta_f");
      }
    }
    const Eigen::Vector3d& p_D_C = params.vcbf.p_D_C;
    barrier_params["p_D_C"] = {p_D_C.x(), p_D_C.y(), p_D_C.z()};
    barrier_params["theta_f_rad"] = {params.vcbf.theta_f_rad};
    barrier_params.try_emplace("min_horizontal_distance_m",
                               std::vector<double>{params.vcbf.min_horizontal_distance_m});
  }
  return MakeBarrier(params.ascending_barrier, barrier_params);
}

std::unique_ptr<BarrierFunction> MakeTakeOffBarrier(const MissionParams& params,
                                                    const BarrierFunction& ascending) {
  if (ascending.num_rows() == 1) return nullptr;
  MissionParams cone = params;
  cone.ascending_barrier = "visual_locking";
  cone.ascending_barrier_params.clear();
  return MakeAscendingBarrier(cone);
}

namespace {

// rect_fov over the target marker's corners in T, as seen through the mission's camera.
std::unique_ptr<BarrierFunction> MakeTargetImageBarrier(const MissionParams& params,
                                                        double angle_margin_rad) {
  const Eigen::Vector3d& p_D_C = params.vcbf.p_D_C;
  return MakeBarrier("rect_fov", {{"p_D_C", {p_D_C.x(), p_D_C.y(), p_D_C.z()}},
                                  {"x_min_m", {-0.135}},
                                  {"x_max_m", {-0.005}},
                                  {"y_min_m", {-0.125}},
                                  {"y_max_m", {0.005}},
                                  {"angle_margin_rad", {angle_margin_rad}}});
}

}  // namespace

std::unique_ptr<BarrierFunction> MakeDescendingFovBarrier(const MissionParams& params) {
  if (!params.descending_fov_rows) return nullptr;
  return MakeTargetImageBarrier(params, 2.0 * std::numbers::pi / 180.0);  // rect_fov's default
}

std::unique_ptr<BarrierFunction> MakeTiltImageBarrier(const MissionParams& params) {
  if (!params.tilt_prediction.enabled) return nullptr;
  return MakeTargetImageBarrier(params, 2.0 * std::numbers::pi / 180.0);  // rect_fov's default
}

std::unique_ptr<BarrierFunction> MakeSwitchImageBarrier(const MissionParams& params) {
  if (params.switch_image_margin_rad < 0.0) return nullptr;
  return MakeTargetImageBarrier(params, params.switch_image_margin_rad);
}

std::unique_ptr<BarrierFunction> MakeDescendingBarrier(const MissionParams& params) {
  return MakeBarrier(params.descending_barrier, params.descending_barrier_params);
}

}  // namespace cbfnav::core
