#include "cbfnav/core/mission/mission.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cbfnav::core {
namespace {

bool IsFresh(const std::optional<StampedFramePose>& pose, double t_s, double timeout_s) {
  return pose.has_value() && pose->pose.valid && t_s - pose->stamp_s <= timeout_s;
}

Eigen::Vector3d Climb(const MissionParams& params) { return {0.0, 0.0, -params.v_max_mps.z()}; }

}  // namespace

double YawOfBodyIn(const FramePose& frame_in_D) {
  // D's x axis in F is the first column of R_F^D = (R_D^F)^T, i.e. the first row of R_D^F.
  const Eigen::Matrix3d R_D_F = frame_in_D.R_D_F();
  return std::atan2(R_D_F(0, 1), R_D_F(0, 0));
}

MissionPhase NextPhase(MissionPhase phase, const MissionGuardValues& g) {
  switch (phase) {
    case MissionPhase::kTakeOff:
      return g.base_fresh && g.altitude_over_base_m >= g.takeoff_altitude_m
                 ? MissionPhase::kAscending
                 : phase;
    case MissionPhase::kAscending:
      // Proximity assumption: the target comes into view while the base is still tracked.
      return g.target_fresh ? MissionPhase::kApproaching : phase;
    case MissionPhase::kApproaching:
      return g.target_fresh && g.in_focus_region && g.heading_aligned ? MissionPhase::kLanding
                                                                       : phase;
    case MissionPhase::kLanding:
      // Abort to the focus region when the target is lost or the drone left the funnel.
      if (g.target_lost_in_landing || g.outside_landing_funnel) return MissionPhase::kApproaching;
      return g.target_fresh && g.in_landing_region ? MissionPhase::kTouchdown : phase;
    case MissionPhase::kTouchdown:
      return g.thrust_ramp_done ? MissionPhase::kLanded : phase;
    case MissionPhase::kLanded:
      return phase;
  }
  return phase;
}

Mission::Mission(const MissionParams& params, std::unique_ptr<SafetyFilter> filter)
    : params_(params), filter_(std::move(filter)), vcbf_(params.vcbf) {
  if (std::string why = params_.Validate(); !why.empty()) {
    throw std::invalid_argument("mission: " + why);
  }
  if (filter_ == nullptr) throw std::invalid_argument("mission: no safety filter given");
  switches_.reserve(16);
  Reset();
}

void Mission::Reset() {
  phase_ = MissionPhase::kTakeOff;
  command_ = MissionCommand{};
  switches_.clear();
  dcbf_.set_params({.K1 = 0.0, .K2 = 0.0, .K3 = params_.focus_altitude_m});
  descent_seen_ = false;
  still_since_s_.reset();
  contact_since_s_.reset();
  outside_funnel_since_s_.reset();
  last_altitude_m_ = 0.0;
}

MissionGuardValues Mission::EvaluateGuards(const MissionObservation& obs) {
  MissionGuardValues g;
  g.takeoff_altitude_m = params_.takeoff_altitude_m;
  g.base_fresh = IsFresh(obs.base, obs.t_s, params_.pose_timeout_s);
  g.target_fresh = IsFresh(obs.target, obs.t_s, params_.pose_timeout_s);
  g.target_lost_in_landing = phase_ == MissionPhase::kLanding &&
                             !IsFresh(obs.target, obs.t_s, params_.landing_loss_abort_s);
  if (g.base_fresh) g.altitude_over_base_m = -obs.base->pose.p_F_D().z();
  if (g.target_fresh) {
    const Eigen::Vector3d p_T_D = obs.target->pose.p_F_D();
    const Eigen::Vector3d focus_T(0.0, 0.0, -params_.focus_altitude_m);
    g.in_focus_region = (p_T_D - focus_T).norm() < params_.focus_radius_m;
    g.heading_aligned = std::abs(YawOfBodyIn(obs.target->pose)) < params_.heading_tolerance_rad;
    g.in_landing_region =
        p_T_D.z() >= -(params_.landing_altitude_m + params_.landing_region_tolerance_m);
    const double K1 = dcbf_.params().K1;
    const bool outside = phase_ == MissionPhase::kLanding && K1 > 0.0 &&
                         p_T_D.head<2>().norm() > params_.funnel_abort_ratio / std::sqrt(K1);
    if (!outside) outside_funnel_since_s_.reset();
    if (outside && !outside_funnel_since_s_.has_value()) outside_funnel_since_s_ = obs.t_s;
    g.outside_landing_funnel =
        outside && obs.t_s - *outside_funnel_since_s_ >= params_.funnel_abort_delay_s;
  }
  g.thrust_ramp_done =
      contact_since_s_.has_value() && obs.t_s - *contact_since_s_ >= params_.thrust_ramp_s;

  // The altitude the climb-to-reacquire response is capped by: above the phase's frame.
  const bool in_target_frame = phase_ != MissionPhase::kTakeOff &&
                               phase_ != MissionPhase::kAscending;
  if (in_target_frame && g.target_fresh) last_altitude_m_ = -obs.target->pose.p_F_D().z();
  if (!in_target_frame && g.base_fresh) last_altitude_m_ = g.altitude_over_base_m;
  return g;
}

void Mission::Enter(MissionPhase next, const MissionObservation& obs) {
  PhaseSwitch record;
  record.t_s = obs.t_s;
  record.from = phase_;
  record.to = next;
  // eq. (K1_K2): the funnel's peak is put at the switching state. An abort out of landing
  // re-parameterizes from the last target pose, however old: it is flown on only once fresh.
  if ((next == MissionPhase::kApproaching || next == MissionPhase::kLanding) &&
      obs.target.has_value()) {
    record.p_T_D = obs.target->pose.p_F_D();
    const bool landing = next == MissionPhase::kLanding;
    const double K3 = landing ? params_.landing_altitude_m : params_.focus_altitude_m;
    // The landing funnel's ring is at least min_funnel_radius_m wide: outside its ring the DCBF
    // pushes the drone away from the axis, so a ring narrower than the wind's drift would push
    // it off the target (docs/deviations.md).
    const double r_min = landing ? params_.min_funnel_radius_m : 0.0;
    dcbf_.set_params(SwitchDescendingParams(
        record.p_T_D, K3, std::max(r_min * r_min, kMinSwitchingSquaredDistance_m2)));
  }
  if (next == MissionPhase::kTouchdown) {
    descent_started_ = false;
    touchdown_entered_s_ = obs.t_s;
    descent_seen_ = false;
    still_since_s_.reset();
    contact_since_s_.reset();
  }
  record.dcbf = dcbf_.params();
  outside_funnel_since_s_.reset();
  phase_ = next;
  if (switches_.size() < switches_.capacity()) switches_.push_back(record);
}

const MissionCommand& Mission::Step(const MissionObservation& obs) {
  try {
    const MissionGuardValues guards = EvaluateGuards(obs);
    const MissionPhase next = NextPhase(phase_, guards);
    command_.switched = next != phase_;
    if (command_.switched) Enter(next, obs);
    Command(obs, guards);
  } catch (...) {
    // Nothing here should throw; if it does, hover rather than fly an undefined command.
    command_.u.setZero();
    command_.filtered = false;
    command_.pose_loss = PoseLossResponse::kHold;
  }
  if (!command_.u.allFinite()) command_.u.setZero();
  return command_;
}

PoseLossResponse Mission::LossResponse(const std::optional<StampedFramePose>& pose,
                                       double t_s) const {
  const double age_s = pose.has_value() && pose->pose.valid
                           ? t_s - pose->stamp_s
                           : std::numeric_limits<double>::infinity();
  if (age_s <= params_.pose_timeout_s) return PoseLossResponse::kNone;
  if (age_s <= params_.climb_after_s || last_altitude_m_ >= params_.max_altitude_m) {
    return PoseLossResponse::kHold;
  }
  return PoseLossResponse::kClimb;
}

void Mission::CommandInFrame(const std::optional<StampedFramePose>& pose, double t_s,
                             const Eigen::Vector3d& u_nom, const BarrierFunction& barrier,
                             const Eigen::Vector3d& barrier_argument, double alpha) {
  command_.u_nom = u_nom;
  command_.pose_loss = LossResponse(pose, t_s);
  command_.filtered = command_.pose_loss == PoseLossResponse::kNone;
  if (!command_.filtered) {
    command_.u = command_.pose_loss == PoseLossResponse::kClimb ? Climb(params_)
                                                                : Eigen::Vector3d::Zero();
    return;
  }
  FilterRequest request;
  request.barrier = &barrier;
  request.alpha = alpha;
  request.p = barrier_argument;
  request.u_nom = u_nom;
  request.u_lo = -params_.v_max_mps;
  request.u_hi = params_.v_max_mps;
  filter_->Filter(request, &command_.filter);
  command_.u = command_.filter.u;
}

void Mission::Command(const MissionObservation& obs, const MissionGuardValues& guards) {
  command_.phase = phase_;
  command_.thrust_scale = 1.0;
  command_.yaw_des_rad = 0.0;  // X' = [1, 0, 0]: the heading frame's x axis
  command_.h_v.reset();
  command_.h_d.reset();
  const Eigen::Vector3d& K = params_.K_nominal;

  switch (phase_) {
    case MissionPhase::kTakeOff:
    case MissionPhase::kAscending: {
      command_.frame = VelocityFrame::kBody;
      command_.heading_frame = HeadingFrame::kBase;
      const Eigen::Vector3d p_D_W = guards.base_fresh ? obs.base->pose.p_D_F
                                                      : Eigen::Vector3d::Zero();
      // Take-off climbs while centring over the base; ascending flies the a-priori direction.
      const Eigen::Vector3d u_nom =
          phase_ == MissionPhase::kTakeOff
              ? Eigen::Vector3d(K.x() * p_D_W.x(), K.y() * p_D_W.y(), -params_.v_max_mps.z())
              : params_.u_D_apriori;
      CommandInFrame(obs.base, obs.t_s, u_nom, vcbf_, p_D_W, params_.alpha_v);
      // Before the base is first seen, take-off climbs blind: going up is how it gets seen.
      if (phase_ == MissionPhase::kTakeOff && !command_.filtered) {
        command_.u = Climb(params_);
        command_.pose_loss = PoseLossResponse::kClimb;
      }
      if (command_.filtered) command_.h_v = command_.filter.h;
      break;
    }
    case MissionPhase::kApproaching:
    case MissionPhase::kLanding: {
      command_.frame = VelocityFrame::kTarget;
      command_.heading_frame = HeadingFrame::kTarget;
      const Eigen::Vector3d p_T_D = guards.target_fresh ? obs.target->pose.p_F_D()
                                                        : Eigen::Vector3d::Zero();
      // The paper writes u_T = K p_T^D, which points away from the target; this is the
      // attractive form toward the goal above the target (docs/deviations.md).
      const Eigen::Vector3d goal_T(0.0, 0.0, -dcbf_.params().K3);
      const Eigen::Vector3d u_nom = K.cwiseProduct(goal_T - p_T_D);
      CommandInFrame(obs.target, obs.t_s, u_nom, dcbf_, p_T_D, params_.alpha_d);
      if (command_.filtered) command_.h_d = command_.filter.h;
      break;
    }
    case MissionPhase::kTouchdown:
      CommandTouchdown(obs);
      break;
    case MissionPhase::kLanded:
      command_.frame = VelocityFrame::kTarget;
      command_.u.setZero();
      command_.u_nom.setZero();
      command_.filtered = false;
      command_.pose_loss = PoseLossResponse::kNone;
      command_.thrust_scale = 0.0;
      break;
  }
}

void Mission::CommandTouchdown(const MissionObservation& obs) {
  // Below the landing region the markers are unreliable (paper): a slow descent to contact, not
  // filtered (the DCBF forbids going below K3), then the thrust ramps down.
  command_.frame = VelocityFrame::kTarget;
  command_.heading_frame = HeadingFrame::kTarget;
  // Hold the horizontal position on the last pose, propagated by the IMU's dead reckoning (it
  // is fresh enough for the second or two this takes); without one, hold the velocity.
  Eigen::Vector2d u_xy = Eigen::Vector2d::Zero();
  if (obs.target.has_value() && obs.target->pose.valid) {
    const Eigen::Vector3d p_T_D = obs.target->pose.p_F_D();
    u_xy = -params_.touchdown_position_gain_per_s * p_T_D.head<2>();
    u_xy = u_xy.cwiseMax(-params_.v_max_mps.head<2>()).cwiseMin(params_.v_max_mps.head<2>());
  }
  // Descend only once centred (or after touchdown_align_timeout_s): the last chance to correct.
  if (!descent_started_ && obs.target.has_value() &&
      (obs.target->pose.p_F_D().head<2>().norm() <= params_.touchdown_alignment_m ||
       obs.t_s - touchdown_entered_s_ >= params_.touchdown_align_timeout_s)) {
    descent_started_ = true;
  }
  if (!obs.target.has_value()) descent_started_ = true;
  command_.u_nom = Eigen::Vector3d(u_xy.x(), u_xy.y(),
                                   descent_started_ ? params_.touchdown_speed_mps : 0.0);
  command_.u = command_.u_nom;
  command_.filtered = false;
  command_.pose_loss = PoseLossResponse::kNone;

  const double v_down = obs.v_D.z();
  // Only a descent this phase commanded counts: the landing phase's own sink rate, carried into
  // a hover while centring, would make that hover look like contact.
  if (descent_started_ && v_down > 0.5 * params_.touchdown_speed_mps) descent_seen_ = true;
  if (!contact_since_s_.has_value()) {
    // "Not descending although told to": resting, or hopping on the feet (rising counts too).
    if (descent_seen_ && v_down < params_.land_detect_speed_mps) {
      if (!still_since_s_.has_value()) still_since_s_ = obs.t_s;
      if (obs.t_s - *still_since_s_ >= params_.land_detect_time_s) contact_since_s_ = obs.t_s;
    } else {
      still_since_s_.reset();
    }
  }
  if (contact_since_s_.has_value()) {
    const double ramp = params_.thrust_ramp_s > 0.0
                            ? (obs.t_s - *contact_since_s_) / params_.thrust_ramp_s
                            : 1.0;
    command_.thrust_scale = std::clamp(1.0 - ramp, 0.0, 1.0);
  }
}

}  // namespace cbfnav::core
