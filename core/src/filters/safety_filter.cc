#include "cbfnav/core/filters/safety_filter.h"

#include <cmath>
#include <exception>

#include "cbfnav/core/common/text.h"

namespace cbfnav::core {
namespace {

// How far outside the velocity box a filter's answer may lie and still be clipped onto it, m/s.
constexpr double kBoxTolerance = 1e-6;

// Empty when the request can be filtered, otherwise what is wrong with it.
std::string ValidateRequest(const FilterRequest& request) {
  if (request.barrier == nullptr) return "no barrier function given";
  if (!(std::isfinite(request.alpha) && request.alpha >= 0.0)) {
    return "alpha = " + FormatNumber(request.alpha) + " must be finite and >= 0";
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
  return {};
}

}  // namespace

std::string_view ToString(FilterStatus status) {
  switch (status) {
    case FilterStatus::kFiltered: return "filtered";
    case FilterStatus::kRelaxed: return "relaxed";
    case FilterStatus::kFallback: return "fallback";
    case FilterStatus::kHold: return "hold";
    case FilterStatus::kInvalidInput: return "invalid_input";
    case FilterStatus::kUnfiltered: return "unfiltered";
  }
  return "unknown";
}

Eigen::Vector3d HoldVelocity(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return Eigen::Vector3d::Zero().cwiseMax(lo).cwiseMin(hi);
}

void SafetyFilter::Filter(const FilterRequest& request, FilterResult* result) noexcept {
  result->status = FilterStatus::kHold;
  result->qp_status = solvers::QpStatus::kNotSolved;
  result->iterations = 0;
  result->solve_time_s = 0.0;
  result->solver_id = {};
  result->fallback_used = false;
  result->message.clear();
  result->h = 0.0;
  result->constraint_row.setZero();
  result->bound = result->enforced_bound = result->margin = 0.0;

  const auto hold = [&](FilterStatus status, std::string why) {
    result->status = status;
    result->fallback_used = false;
    // The box may itself be non-finite here; zero is then the only safe command.
    result->u = request.u_lo.allFinite() && request.u_hi.allFinite()
                    ? HoldVelocity(request.u_lo, request.u_hi)
                    : Eigen::Vector3d::Zero();
    result->margin = result->constraint_row.dot(result->u) - result->bound;
    try {
      result->message = std::move(why);
    } catch (...) {  // out of memory for the message: the command matters, the text does not
    }
  };

  try {
    if (std::string why = ValidateRequest(request); !why.empty()) {
      return hold(FilterStatus::kInvalidInput, std::move(why));
    }
    const BarrierEvaluation eval = request.barrier->Evaluate(request.p);
    if (!std::isfinite(eval.h) || !eval.dh_dp.allFinite()) {
      return hold(FilterStatus::kInvalidInput,
                  "barrier '" + std::string(request.barrier->name()) + "' gave h = " +
                      FormatNumber(eval.h) + ", dh/dp = " + FormatVector(eval.dh_dp) + " at p = " +
                      FormatVector(request.p));
    }
    result->h = eval.h;
    result->constraint_row = request.barrier->kinematics_sign() * eval.dh_dp;
    result->bound = result->enforced_bound = -request.alpha * eval.h;

    DoFilter(request, result);

    // Backends meet the box to their tolerance; clip that away, but refuse real excursions.
    const Eigen::Vector3d clipped = result->u.cwiseMax(request.u_lo).cwiseMin(request.u_hi);
    if (!result->u.allFinite() || (clipped - result->u).lpNorm<Eigen::Infinity>() > kBoxTolerance) {
      return hold(FilterStatus::kHold, "filter '" + std::string(name()) + "' returned u = " +
                                           FormatVector(result->u) + " outside the box");
    }
    result->u = clipped;
    result->margin = result->constraint_row.dot(result->u) - result->bound;
  } catch (const std::exception& e) {
    hold(FilterStatus::kHold, std::string("filter '") + std::string(name()) + "' threw: " + e.what());
  } catch (...) {
    hold(FilterStatus::kHold, "filter threw a non-standard exception");
  }
}

FilterResult SafetyFilter::Filter(const FilterRequest& request) noexcept {
  FilterResult result;
  Filter(request, &result);
  return result;
}

}  // namespace cbfnav::core
