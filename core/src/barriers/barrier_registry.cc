#include "cbfnav/core/barriers/barrier_registry.h"

#include <numbers>
#include <stdexcept>

#include "cbfnav/core/barriers/descending_cbf.h"
#include "cbfnav/core/barriers/visual_locking_cbf.h"

namespace cbfnav::core {
namespace {

std::unique_ptr<BarrierFunction> MakeVisualLocking(ParameterReader& reader) {
  VisualLockingCbfParams p;
  reader.Vector3("p_D_C", &p.p_D_C);
  reader.Scalar("theta_f_rad", &p.theta_f_rad, 1e-6, std::numbers::pi - 1e-6);
  reader.Scalar("min_horizontal_distance_m", &p.min_horizontal_distance_m, 1e-12, 1.0);
  reader.RejectUnknownKeys();
  return std::make_unique<VisualLockingCbf>(p);
}

std::unique_ptr<BarrierFunction> MakeDescending(ParameterReader& reader) {
  DescendingCbfParams p;
  reader.Scalar("K1", &p.K1, 0.0, 1e12);
  reader.Scalar("K2", &p.K2, 0.0, 1e6);
  reader.Scalar("K3", &p.K3, 0.0, 1e3);
  reader.RejectUnknownKeys();
  return std::make_unique<DescendingCbf>(p);
}

struct BarrierEntry {
  std::string_view name;
  std::unique_ptr<BarrierFunction> (*make)(ParameterReader&);
};

// The one table of barrier functions: a new barrier is one file and one line here.
constexpr BarrierEntry kBarriers[] = {
    {"visual_locking", &MakeVisualLocking},  // eq. (vcbf)
    {"descending", &MakeDescending},         // eq. (dcbf)
};

}  // namespace

std::vector<std::string> KnownBarrierNames() {
  std::vector<std::string> names;
  for (const BarrierEntry& entry : kBarriers) names.emplace_back(entry.name);
  return names;
}

std::unique_ptr<BarrierFunction> MakeBarrier(std::string_view name, const ParameterMap& params) {
  for (const BarrierEntry& entry : kBarriers) {
    if (entry.name != name) continue;
    ParameterReader reader("barrier '" + std::string(name) + "'", params);
    return entry.make(reader);
  }
  std::string known;
  for (const std::string& n : KnownBarrierNames()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown barrier '" + std::string(name) + "'; known: " + known);
}

}  // namespace cbfnav::core
