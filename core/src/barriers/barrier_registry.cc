#include "cbfnav/core/barriers/barrier_registry.h"

#include <mutex>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "cbfnav/core/barriers/descending_cbf.h"
#include "cbfnav/core/barriers/rect_fov_cbf.h"
#include "cbfnav/core/barriers/visual_locking_cbf.h"

namespace cbfnav::core {
namespace {

std::unique_ptr<BarrierFunction> MakeVisualLocking(config::ParameterReader& reader) {
  VisualLockingCbfParams p;
  reader.Vector3("p_D_C", &p.p_D_C);
  reader.Scalar("theta_f_rad", &p.theta_f_rad, 1e-6, std::numbers::pi - 1e-6);
  reader.Scalar("min_horizontal_distance_m", &p.min_horizontal_distance_m, 1e-12, 1.0);
  reader.RejectUnknownKeys();
  return std::make_unique<VisualLockingCbf>(p);
}

std::unique_ptr<BarrierFunction> MakeDescending(config::ParameterReader& reader) {
  DescendingCbfParams p;
  reader.Scalar("K1", &p.K1, 0.0, 1e12);
  reader.Scalar("K2", &p.K2, 0.0, 1e6);
  reader.Scalar("K3", &p.K3, 0.0, 1e3);
  reader.RejectUnknownKeys();
  return std::make_unique<DescendingCbf>(p);
}

std::unique_ptr<BarrierFunction> MakeRectFov(config::ParameterReader& reader) {
  RectFovCbfParams p;
  constexpr double kRight = std::numbers::pi / 2.0;
  reader.Vector3("p_D_C", &p.p_D_C);
  reader.Scalar("half_angle_x_rad", &p.half_angle_x_rad, 1e-6, kRight - 1e-6);
  reader.Scalar("half_angle_y_rad", &p.half_angle_y_rad, 1e-6, kRight - 1e-6);
  reader.Scalar("angle_margin_rad", &p.angle_margin_rad, 0.0, kRight);
  reader.Scalar("x_min_m", &p.x_min_m, -100.0, 100.0);
  reader.Scalar("x_max_m", &p.x_max_m, -100.0, 100.0);
  reader.Scalar("y_min_m", &p.y_min_m, -100.0, 100.0);
  reader.Scalar("y_max_m", &p.y_max_m, -100.0, 100.0);
  // Switches as 0 or 1 (a ParameterMap holds numbers).
  double true_attitude = p.true_attitude ? 1.0 : 0.0;
  double body_rate = p.body_rate ? 1.0 : 0.0;
  reader.Scalar("true_attitude", &true_attitude, 0.0, 1.0);
  reader.Scalar("body_rate", &body_rate, 0.0, 1.0);
  p.true_attitude = true_attitude >= 0.5;
  p.body_rate = body_rate >= 0.5;
  reader.RejectUnknownKeys();
  return std::make_unique<RectFovCbf>(p);
}

struct BarrierEntry {
  std::string_view name;
  std::unique_ptr<BarrierFunction> (*make)(config::ParameterReader&);
};

// The one table of barrier functions: a new barrier is one file and one line here.
constexpr BarrierEntry kBarriers[] = {
    {"visual_locking", &MakeVisualLocking},  // eq. (vcbf)
    {"descending", &MakeDescending},         // eq. (dcbf)
    {"rect_fov", &MakeRectFov},              // docs/rect_fov.md
};

// The barriers added at run time (RegisterBarrier), after the table's.
struct AddedBarriers {
  std::mutex mutex;
  std::vector<std::pair<std::string, BarrierFactory>> entries;
};

AddedBarriers& Added() {
  static AddedBarriers added;
  return added;
}

BarrierFactory FindBuiltIn(std::string_view name) {
  for (const BarrierEntry& entry : kBarriers) {
    if (entry.name == name) return entry.make;
  }
  return {};
}

// Call with added.mutex held.
const BarrierFactory* FindAdded(const AddedBarriers& added, std::string_view name) {
  for (const auto& [added_name, factory] : added.entries) {
    if (added_name == name) return &factory;
  }
  return nullptr;
}

// The factory registered as `name`, or an empty one.
BarrierFactory FindFactory(std::string_view name) {
  if (BarrierFactory built_in = FindBuiltIn(name)) return built_in;
  AddedBarriers& added = Added();
  const std::lock_guard lock(added.mutex);
  const BarrierFactory* found = FindAdded(added, name);
  return found != nullptr ? *found : BarrierFactory();
}

}  // namespace

std::vector<std::string> KnownBarrierNames() {
  std::vector<std::string> names;
  for (const BarrierEntry& entry : kBarriers) names.emplace_back(entry.name);
  AddedBarriers& added = Added();
  const std::lock_guard lock(added.mutex);
  for (const auto& entry : added.entries) names.push_back(entry.first);
  return names;
}

std::unique_ptr<BarrierFunction> MakeBarrier(std::string_view name,
                                             const config::ParameterMap& params) {
  if (const BarrierFactory factory = FindFactory(name)) {
    config::ParameterReader reader("barrier '" + std::string(name) + "'", params);
    std::unique_ptr<BarrierFunction> barrier = factory(reader);
    if (barrier == nullptr) {
      throw std::invalid_argument("barrier '" + std::string(name) + "': its factory made none");
    }
    return barrier;
  }
  std::string known;
  for (const std::string& n : KnownBarrierNames()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown barrier '" + std::string(name) + "'; known: " + known);
}

void RegisterBarrier(std::string name, BarrierFactory factory) {
  if (name.empty()) throw std::invalid_argument("RegisterBarrier: the name is empty");
  if (!factory) throw std::invalid_argument("RegisterBarrier '" + name + "': no factory");
  AddedBarriers& added = Added();
  const std::lock_guard lock(added.mutex);
  if (FindBuiltIn(name) || FindAdded(added, name) != nullptr) {
    throw std::invalid_argument("RegisterBarrier: '" + name + "' is already registered");
  }
  added.entries.emplace_back(std::move(name), std::move(factory));
}

}  // namespace cbfnav::core
