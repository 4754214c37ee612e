#pragma once

#include <string>
#include <string_view>

#include <Eigen/Core>

#include "cbfnav/core/barriers/barrier_function.h"
#include "cbfnav/solvers/qp_result.h"

namespace cbfnav::core {

/// One filter call: the barrier in force, its argument, the nominal velocity and the admissible
/// velocity box U. Velocities are in the barrier's velocity frame (body D for the visual-locking
/// CBF, target T for the descending CBF), m/s.
struct FilterRequest {
  const BarrierFunction* barrier = nullptr;
  double alpha = 1.0;  ///< gain of the linear class-K function alpha(h) = alpha h, 1/s
  Eigen::Vector3d p = Eigen::Vector3d::Zero();      ///< the barrier's argument
  Eigen::Vector3d u_nom = Eigen::Vector3d::Zero();  ///< the pseudo virtual velocity input
  Eigen::Vector3d u_lo = Eigen::Vector3d::Constant(-0.1);  ///< lower velocity bounds
  Eigen::Vector3d u_hi = Eigen::Vector3d::Constant(0.1);   ///< upper velocity bounds
};

enum class FilterStatus {
  kFiltered,      ///< u satisfies the CBF condition grad_h . u >= -alpha h within the box
  kRelaxed,       ///< no u in the box satisfies it: u is the closest of the least-violating ones
  kFallback,      ///< the primary backend failed; u is the fallback backend's answer
  kHold,          ///< every backend failed: u is the hold command (zero velocity, clipped to U)
  kInvalidInput,  ///< the request or the barrier's value was not usable: u is the hold command
  kUnfiltered,    ///< a comparison filter that does not enforce the barrier (passthrough)
};

std::string_view ToString(FilterStatus status);

/// The filtered velocity and what the filter saw and did. `u` is always finite.
struct FilterResult {
  Eigen::Vector3d u = Eigen::Vector3d::Zero();  ///< the safe velocity, m/s
  FilterStatus status = FilterStatus::kHold;
  double h = 0.0;                               ///< barrier value at the request's p
  /// The CBF condition as a row: constraint_row . u >= bound, constraint_row = s dh/dp.
  Eigen::Vector3d constraint_row = Eigen::Vector3d::Zero();
  double bound = 0.0;           ///< -alpha h
  double enforced_bound = 0.0;  ///< the bound the QP was given (lowered when relaxed)
  double margin = 0.0;          ///< constraint_row . u - bound; < 0 means the condition is violated
  solvers::QpStatus qp_status = solvers::QpStatus::kNotSolved;  ///< last backend's status
  int iterations = 0;
  double solve_time_s = 0.0;    ///< backend time, summed over primary and fallback
  std::string_view solver_id;   ///< the backend whose answer u is (empty when none)
  /// The primary backend failed and u is the fallback backend's answer (status kFallback, or
  /// kRelaxed when the problem was relaxed as well).
  bool fallback_used = false;
  std::string message;          ///< empty unless something went wrong

  bool relaxed() const { return status == FilterStatus::kRelaxed; }
};

/// A safety filter: state (the barrier's argument) and nominal velocity in, safe velocity and
/// diagnostics out. Filter() validates the request, evaluates the barrier, calls DoFilter() and
/// guarantees its contract: it never throws, and `u` is finite and inside the box. When anything
/// fails, u is the hold command (zero velocity clipped to the box: with p' = s u it keeps h
/// constant, so a drone in the safe set stays there), never the unfiltered nominal velocity.
class SafetyFilter {
 public:
  virtual ~SafetyFilter() = default;
  SafetyFilter(const SafetyFilter&) = delete;
  SafetyFilter& operator=(const SafetyFilter&) = delete;

  void Filter(const FilterRequest& request, FilterResult* result) noexcept;
  FilterResult Filter(const FilterRequest& request) noexcept;

  /// The registry name of this filter ("cbf_qp", "passthrough", ...).
  virtual std::string_view name() const = 0;

 protected:
  SafetyFilter() = default;

  /// Called with a valid request; `result` already holds h, constraint_row and bound. Sets u,
  /// status and the solver fields. May throw: Filter() turns an exception into the hold command.
  virtual void DoFilter(const FilterRequest& request, FilterResult* result) = 0;
};

/// The hold command: zero velocity clipped to the box [lo, hi].
Eigen::Vector3d HoldVelocity(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);

}  // namespace cbfnav::core
