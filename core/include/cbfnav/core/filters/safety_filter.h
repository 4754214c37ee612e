#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "cbfnav/core/barriers/barrier_function.h"
#include "cbfnav/solvers/qp_result.h"

namespace cbfnav::core {

/// The most CBF rows one filter call holds: the barrier's and the request's extra rows, e.g. the
/// sixteen image-edge rows of a marker's corners beside the descending CBF. Fixed, so that a
/// filter step never allocates.
inline constexpr int kMaxFilterRows = 20;

/// A list of at most kMaxFilterRows entries in fixed storage (no allocation).
template <typename T>
class FilterRows {
 public:
  int size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == kMaxFilterRows; }
  void clear() { size_ = 0; }
  /// Keeps the first `size` entries (all of them when there are fewer).
  void truncate(int size) { size_ = size < 0 ? 0 : (size < size_ ? size : size_); }
  /// Appends `item`; returns false (and appends nothing) when the list is full.
  bool push_back(const T& item) {
    if (full()) return false;
    items_[size_++] = item;
    return true;
  }
  T& operator[](int i) { return items_[i]; }
  const T& operator[](int i) const { return items_[i]; }
  T* begin() { return items_.data(); }
  T* end() { return items_.data() + size_; }
  const T* begin() const { return items_.data(); }
  const T* end() const { return items_.data() + size_; }

 private:
  std::array<T, kMaxFilterRows> items_{};
  int size_ = 0;
};

/// A CBF condition already written as a row on the velocity: row . u >= bound (for a barrier h
/// with p' = s u: row = s dh/dp, bound = -alpha h, plus whatever margin the caller adds).
struct CbfRow {
  Eigen::Vector3d row = Eigen::Vector3d::Zero();
  double bound = 0.0;
};

/// One filter call: the barrier in force, its argument, the nominal velocity, the admissible
/// velocity box U, and any further CBF rows. Velocities are in the barrier's velocity frame (body
/// D for the visual-locking CBF, target T for the descending CBF), m/s.
struct FilterRequest {
  /// The barrier whose conditions are the first rows (BarrierFunction::EvaluateRows: one for
  /// the paper's barriers); may be null when extra_rows holds every row.
  const BarrierFunction* barrier = nullptr;
  /// The camera's attitude and rate, for a barrier of the camera's view (rect_fov); the paper's
  /// barriers ignore it.
  BarrierContext context;
  double alpha = 1.0;  ///< gain of the linear class-K function alpha(h) = alpha h, 1/s
  Eigen::Vector3d p = Eigen::Vector3d::Zero();      ///< the barrier's argument
  Eigen::Vector3d u_nom = Eigen::Vector3d::Zero();  ///< the pseudo virtual velocity input
  Eigen::Vector3d u_lo = Eigen::Vector3d::Constant(-0.1);  ///< lower velocity bounds
  Eigen::Vector3d u_hi = Eigen::Vector3d::Constant(0.1);   ///< upper velocity bounds
  /// More CBF conditions in the velocity's frame, after the barrier's (kMaxFilterRows in all).
  FilterRows<CbfRow> extra_rows;
  /// Robustness of the barrier's rows (docs/robust_lock.md): each row i becomes
  ///   s dh_i/dp . u >= -alpha (h_i - h_margin margin_scale_i) + ||dh_i/dp|| disturbance_mps
  ///                    - drift_i,
  /// which keeps h_i >= h_margin margin_scale_i for p' = s u + d with any |d| <=
  /// disturbance_mps (drift_i: the known part of h_i', BarrierRow). Both 0 (the paper's
  /// condition) unless the mission's robust_margin is on.
  /// In the barrier's units per margin_scale (rad for the VCBF and rect_fov, m for the DCBF).
  double h_margin = 0.0;
  double disturbance_mps = 0.0;  ///< bound on the velocity tracking error |p' - s u|, m/s
};

/// One barrier row's condition in the robust form of FilterRequest (h_margin, disturbance_mps,
/// the row's drift and margin_scale) as a filter row, for p' = s u.
inline CbfRow RobustCbfRow(const BarrierRow& eval, double s, double alpha, double h_margin,
                           double disturbance_mps) {
  const double bound = -alpha * (eval.h - h_margin * eval.margin_scale) +
                       eval.dh_dp.norm() * disturbance_mps - eval.drift;
  return {s * eval.dh_dp, bound};
}

enum class FilterStatus {
  kFiltered,      ///< u satisfies every CBF row within the box
  kRelaxed,       ///< some row cannot hold in the box: it was lowered to its sup over the box
  kFallback,      ///< the primary backend failed; u is the fallback backend's answer
  /// No backend gave a usable u (every one failed, or the plug-in threw or left the box): u is
  /// the hold command (zero velocity, clipped to U). Logged "hold" as before; not to be confused
  /// with PoseLossResponse::kHold, the mission's answer to a lost pose.
  kFilterFailed,
  kInvalidInput,  ///< the request or the barrier's value was not usable: u is the hold command
  kUnfiltered,    ///< a comparison filter that does not enforce the barrier (passthrough)
  /// The plug-in claimed to enforce its rows but its u breaks one (beyond the tolerance it
  /// reports) or a bound it relaxed further than the box requires: u is the hold command.
  /// Counted by SafetyFilter::rejected_count().
  kRejected,
};

std::string_view ToString(FilterStatus status);

/// One row as the filter saw and enforced it.
struct FilterRow {
  Eigen::Vector3d row = Eigen::Vector3d::Zero();  ///< row . u >= bound
  double bound = 0.0;           ///< what the CBF condition asks
  double enforced_bound = 0.0;  ///< what the QP was given (lowered when relaxed)
  double margin = 0.0;          ///< row . u - bound; < 0 means the condition is violated
};

/// The filtered velocity and what the filter saw and did. `u` is always finite.
///
/// rows holds every row, the barrier's first. The fields h ... margin are the single-barrier
/// view: row 0's values (h is the barrier's value), kept so that one-barrier callers read them
/// as before; Filter() sets them from rows[0] after the plug-in returns.
struct FilterResult {
  Eigen::Vector3d u = Eigen::Vector3d::Zero();  ///< the safe velocity, m/s
  FilterStatus status = FilterStatus::kFilterFailed;
  double h = 0.0;  ///< barrier value at the request's p (the smallest of its rows' values)
  /// The CBF condition as a row: constraint_row . u >= bound, constraint_row = s dh/dp.
  Eigen::Vector3d constraint_row = Eigen::Vector3d::Zero();
  double bound = 0.0;           ///< -alpha h
  double enforced_bound = 0.0;  ///< the bound the QP was given (lowered when relaxed)
  double margin = 0.0;          ///< constraint_row . u - bound; < 0 means the condition is violated
  FilterRows<FilterRow> rows;   ///< every row; plug-ins set each enforced_bound
  /// The relative tolerance within which the plug-in's u meets each enforced bound: row i may
  /// fall short by row_tolerance (1 + |enforced_bound| + sum_j |row_j u_j|). Set by the
  /// plug-in, at most kMaxRowTolerance; Filter() checks u against it.
  double row_tolerance = 0.0;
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

/// The loosest row_tolerance a plug-in may report (relative, as solvers::kFeasibilityTolerance).
inline constexpr double kMaxRowTolerance = 1e-6;

/// A safety filter: state (the barrier's argument) and nominal velocity in, safe velocity and
/// diagnostics out. Filter() validates the request, evaluates the barrier into row 0, appends the
/// extra rows, calls DoFilter() and guarantees its contract: it never throws, `u` is finite and
/// inside the box, and a u the plug-in marks as enforcing its rows (kFiltered, kRelaxed,
/// kFallback) does: every row holds at its enforced bound within the plug-in's row_tolerance,
/// and no enforced bound lies below both its bound and its sup over the box. When anything fails,
/// u is the hold command (zero velocity clipped to the box: with p' = s u it keeps h constant, so
/// a drone in the safe set stays there), never the unfiltered nominal velocity.
class SafetyFilter {
 public:
  virtual ~SafetyFilter() = default;
  SafetyFilter(const SafetyFilter&) = delete;
  SafetyFilter& operator=(const SafetyFilter&) = delete;

  void Filter(const FilterRequest& request, FilterResult* result) noexcept;
  FilterResult Filter(const FilterRequest& request) noexcept;

  /// The registry name of this filter ("cbf_qp", "passthrough", ...).
  virtual std::string_view name() const = 0;

  /// How many calls ended kRejected: the plug-in broke its own rows.
  std::int64_t rejected_count() const { return rejected_count_; }

 protected:
  SafetyFilter() = default;

  /// Called with a valid request; `result->rows` already holds every row (enforced_bound =
  /// bound). Sets u, status, the solver fields, row_tolerance and, for each row it relaxes, its
  /// enforced_bound. May throw: Filter() turns an exception into the hold command.
  virtual void DoFilter(const FilterRequest& request, FilterResult* result) = 0;

 private:
  std::int64_t rejected_count_ = 0;
  BarrierRows barrier_rows_;  // the barrier's rows this call, kept here so Filter never allocates
};

/// The hold command: zero velocity clipped to the box [lo, hi].
Eigen::Vector3d HoldVelocity(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);

}  // namespace cbfnav::core
