#include "cbfnav/core/filters/safety_filter.h"

#include <algorithm>
#include <cmath>
#include <exception>

#include "cbfnav/frames/format.h"
#include "cbfnav/solvers/qp_arithmetic.h"

namespace cbfnav::core {
namespace {

// How far outside the velocity box a filter's answer may lie and still be clipped onto it, m/s.
constexpr double kBoxTolerance = 1e-6;

// Empty when the request can be filtered, otherwise what is wrong with it.
std::string ValidateRequest(const FilterRequest& request) {
  if (request.barrier == nullptr && request.extra_rows.empty()) {
    return "no barrier function given (and no extra rows)";
  }
  if (request.barrier != nullptr) {
    const int barrier_rows = request.barrier->num_rows();
    if (barrier_rows < 1 || barrier_rows > kMaxBarrierRows ||
        barrier_rows + request.extra_rows.size() > kMaxFilterRows) {
      return "the barrier's " + std::to_string(barrier_rows) + " rows (at most " +
             std::to_string(kMaxBarrierRows) + ") and " +
             std::to_string(request.extra_rows.size()) + " extra rows exceed kMaxFilterRows = " +
             std::to_string(kMaxFilterRows);
    }
  }
  if (!request.context.R_B_F.allFinite() || !request.context.R_D_B.allFinite() ||
      !request.context.omega_D.allFinite()) {
    return "the barrier context (R_B_F, R_D_B, omega_D) is not finite";
  }
  if (!(std::isfinite(request.alpha) && request.alpha >= 0.0)) {
    return "alpha = " + FormatNumber(request.alpha) + " must be finite and >= 0";
  }
  if (!(std::isfinite(request.h_margin) && request.h_margin >= 0.0)) {
    return "h_margin = " + FormatNumber(request.h_margin) + " must be finite and >= 0";
  }
  if (!(std::isfinite(request.disturbance_mps) && request.disturbance_mps >= 0.0)) {
    return "disturbance_mps = " + FormatNumber(request.disturbance_mps) +
           " must be finite and >= 0";
  }
  if (!request.p.allFinite()) return "p = " + FormatVector(request.p) + " is not finite";
  if (!request.u_nom.allFinite()) return "u_nom = " + FormatVector(request.u_nom) + " is not finite";
  if (!request.u_lo.allFinite() || !request.u_hi.allFinite()) {
    return "velocity box [" + FormatVector(request.u_lo) + ", " + FormatVector(request.u_hi) +
           "] is not finite";
  }
  for (int i = 0; i < 3; ++i) {
    if (request.u_lo[i] > request.u_hi[i]) {
      return "velocity box u_lo[" + std::to_string(i) + "] = " + FormatNumber(request.u_lo[i]) +
             " > u_hi[" + std::to_string(i) + "] = " + FormatNumber(request.u_hi[i]);
    }
  }
  for (int i = 0; i < request.extra_rows.size(); ++i) {
    const CbfRow& row = request.extra_rows[i];
    if (!row.row.allFinite() || !std::isfinite(row.bound)) {
      return "extra row " + std::to_string(i) + ": " + FormatVector(row.row) + " . u >= " +
             FormatNumber(row.bound) + " is not finite";
    }
  }
  return {};
}

bool ClaimsToEnforceRows(FilterStatus status) {
  return status == FilterStatus::kFiltered || status == FilterStatus::kRelaxed ||
         status == FilterStatus::kFallback;
}

// Empty when the plug-in kept its word at u (already inside the box): every enforced bound is
// met within its row_tolerance, and none was lowered except to relax a row to its sup over the
// box (kRelaxed). Otherwise what it broke.
std::string BrokenPromise(const FilterRequest& request, const FilterResult& result) {
  const double tolerance = result.row_tolerance;
  if (!(tolerance >= 0.0 && tolerance <= kMaxRowTolerance)) {
    return "reported row_tolerance = " + FormatNumber(tolerance) + ", outside [0, " +
           FormatNumber(kMaxRowTolerance) + "]";
  }
  for (int i = 0; i < result.rows.size(); ++i) {
    const FilterRow& row = result.rows[i];
    const double sup = solvers::RowSupremumOverBox(row.row, request.u_lo, request.u_hi);
    const double lowest =
        result.status == FilterStatus::kRelaxed ? std::min(row.bound, sup) : row.bound;
    if (!(row.enforced_bound >= lowest - solvers::BoundAllowance(lowest, tolerance))) {
      return "row " + std::to_string(i) + ": enforced bound " + FormatNumber(row.enforced_bound) +
             " is below " + FormatNumber(lowest) + " (bound " + FormatNumber(row.bound) +
             ", sup over the box " + FormatNumber(sup) + ")";
    }
    const double lhs = row.row.dot(result.u);
    const double allowance = solvers::RowAllowance(row.row, row.enforced_bound, result.u, tolerance);
    if (!(lhs >= row.enforced_bound - allowance)) {
      return "row " + std::to_string(i) + ": row . u = " + FormatNumber(lhs) +
             " < enforced bound " + FormatNumber(row.enforced_bound) + " (allowance " +
             FormatNumber(allowance) + ")";
    }
  }
  return {};
}

// Each row's margin at u, and the single-barrier view of row 0.
void SetMargins(FilterResult* result) {
  for (FilterRow& row : result->rows) row.margin = row.row.dot(result->u) - row.bound;
  if (result->rows.empty()) return;
  const FilterRow& first = result->rows[0];
  result->constraint_row = first.row;
  result->bound = first.bound;
  result->enforced_bound = first.enforced_bound;
  result->margin = first.margin;
}

}  // namespace

std::string_view ToString(FilterStatus status) {
  switch (status) {
    case FilterStatus::kFiltered: return "filtered";
    case FilterStatus::kRelaxed: return "relaxed";
    case FilterStatus::kFallback: return "fallback";
    case FilterStatus::kFilterFailed: return "hold";
    case FilterStatus::kInvalidInput: return "invalid_input";
    case FilterStatus::kUnfiltered: return "unfiltered";
    case FilterStatus::kRejected: return "rejected";
  }
  return "unknown";
}

Eigen::Vector3d HoldVelocity(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return Eigen::Vector3d::Zero().cwiseMax(lo).cwiseMin(hi);
}

void SafetyFilter::Filter(const FilterRequest& request, FilterResult* result) noexcept {
  result->status = FilterStatus::kFilterFailed;
  result->qp_status = solvers::QpStatus::kNotSolved;
  result->iterations = 0;
  result->solve_time_s = 0.0;
  result->solver_id = {};
  result->fallback_used = false;
  result->message.clear();
  result->h = 0.0;
  result->constraint_row.setZero();
  result->bound = result->enforced_bound = result->margin = 0.0;
  result->rows.clear();
  result->row_tolerance = 0.0;

  const auto hold = [&](FilterStatus status, std::string why) {
    result->status = status;
    result->fallback_used = false;
    // The box may itself be non-finite here; zero is then the only safe command.
    result->u = request.u_lo.allFinite() && request.u_hi.allFinite()
                    ? HoldVelocity(request.u_lo, request.u_hi)
                    : Eigen::Vector3d::Zero();
    for (FilterRow& row : result->rows) row.enforced_bound = row.bound;
    SetMargins(result);
    try {
      result->message = std::move(why);
    } catch (...) {  // out of memory for the message: the command matters, the text does not
    }
  };

  try {
    if (std::string why = ValidateRequest(request); !why.empty()) {
      return hold(FilterStatus::kInvalidInput, std::move(why));
    }
    if (request.barrier != nullptr) {
      const double s = request.barrier->kinematics_sign();
      request.barrier->EvaluateRows(request.p, request.context, &barrier_rows_);
      for (int i = 0; i < barrier_rows_.size; ++i) {
        const BarrierRow& eval = barrier_rows_.rows[i];
        if (!std::isfinite(eval.h) || !eval.dh_dp.allFinite() || !std::isfinite(eval.drift) ||
            !(eval.margin_scale >= 0.0 && std::isfinite(eval.margin_scale))) {
          return hold(FilterStatus::kInvalidInput,
                      "barrier '" + std::string(request.barrier->name()) + "' row " +
                          std::to_string(i) + " gave h = " + FormatNumber(eval.h) +
                          ", dh/dp = " + FormatVector(eval.dh_dp) + ", drift = " +
                          FormatNumber(eval.drift) + ", margin scale = " +
                          FormatNumber(eval.margin_scale) + " at p = " + FormatVector(request.p));
        }
        result->h = i == 0 ? eval.h : std::min(result->h, eval.h);
        // The robust form of the condition (FilterRequest::h_margin, disturbance_mps), less the
        // part of h' that u does not move.
        const CbfRow row =
            RobustCbfRow(eval, s, request.alpha, request.h_margin, request.disturbance_mps);
        result->rows.push_back({row.row, row.bound, row.bound, 0.0});
      }
    }
    for (const CbfRow& extra : request.extra_rows) {
      result->rows.push_back({extra.row, extra.bound, extra.bound, 0.0});
    }
    SetMargins(result);  // the single-barrier view of the request, for DoFilter

    DoFilter(request, result);

    // Backends meet the box to their tolerance; clip that away, but refuse real excursions.
    const Eigen::Vector3d clipped = result->u.cwiseMax(request.u_lo).cwiseMin(request.u_hi);
    if (!result->u.allFinite() || (clipped - result->u).lpNorm<Eigen::Infinity>() > kBoxTolerance) {
      return hold(FilterStatus::kFilterFailed, "filter '" + std::string(name()) +
                                                   "' returned u = " + FormatVector(result->u) +
                                                   " outside the box");
    }
    result->u = clipped;
    if (ClaimsToEnforceRows(result->status)) {
      if (std::string why = BrokenPromise(request, *result); !why.empty()) {
        ++rejected_count_;
        return hold(FilterStatus::kRejected, "filter '" + std::string(name()) + "' returned u = " +
                                                 FormatVector(result->u) + " marked " +
                                                 std::string(ToString(result->status)) +
                                                 ", but " + why + "; holding");
      }
    }
    SetMargins(result);
  } catch (const std::exception& e) {
    hold(FilterStatus::kFilterFailed,
         std::string("filter '") + std::string(name()) + "' threw: " + e.what());
  } catch (...) {
    hold(FilterStatus::kFilterFailed, "filter threw a non-standard exception");
  }
}

FilterResult SafetyFilter::Filter(const FilterRequest& request) noexcept {
  FilterResult result;
  Filter(request, &result);
  return result;
}

}  // namespace cbfnav::core
