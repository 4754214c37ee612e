#include "cbfnav/core/mission/mission.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cbfnav/core/barriers/rect_fov_cbf.h"
#include "cbfnav/core/mission/mission_barriers.h"

namespace cbfnav::core {
namespace {

bool IsTargetPhase(MissionPhase phase) {
  return phase == MissionPhase::kApproaching || phase == MissionPhase::kLanding;
}

VelocityFrame FrameOf(LandingSite site) {
  return site == LandingSite::kTarget ? VelocityFrame::kTarget : VelocityFrame::kBase;
}

HeadingFrame HeadingOf(LandingSite site) {
  return site == LandingSite::kTarget ? HeadingFrame::kTarget : HeadingFrame::kBase;
}

}  // namespace

double YawOfBodyIn(const FramePose& frame_in_D) {
  // D's x axis in F is the first column of R_F^D = (R_D^F)^T, i.e. the first row of R_D^F.
  const Eigen::Matrix3d R_D_F = frame_in_D.R_D_F();
  return std::atan2(R_D_F(0, 1), R_D_F(0, 0));
}

Mission::Mission(const MissionParams& params, std::unique_ptr<SafetyFilter> filter)
    : params_(params), filter_(std::move(filter)) {
  if (std::string why = params_.Validate(); !why.empty()) {
    throw std::invalid_argument("mission: " + why);
  }
  if (filter_ == nullptr) throw std::invalid_argument("mission: no safety filter given");
  ascending_barrier_ = MakeAscendingBarrier(params_);
  takeoff_barrier_ = MakeTakeOffBarrier(params_, *ascending_barrier_);
  descending_fov_ = MakeDescendingFovBarrier(params_);
  switch_image_ = MakeSwitchImageBarrier(params_);
  tilt_image_ = MakeTiltImageBarrier(params_);
  descending_barrier_ = MakeDescendingBarrier(params_);
  switches_.reserve(kSwitchLogCapacity);
  Reset();
}

void Mission::Reset() {
  phase_ = MissionPhase::kTakeOff;
  site_ = LandingSite::kTarget;
  command_ = MissionCommand{};
  switches_.clear();
  switches_dropped_ = 0;
  failsafe_engaged_ = false;
  dcbf_params_ = {.K1 = 0.0, .K2 = 0.0, .K3 = params_.focus_altitude_m};
  descending_barrier_->SetSwitchingParams(dcbf_params_);
  target_streak_ = 0;
  target_streak_stamp_s_ = -1.0;
  target_tracked_once_ = false;
  farthest_m_.reset();
  switchable_but_tracking_since_s_.reset();
  lost_at_ceiling_since_s_.reset();
  tilt_deviation_rad_.Reset();
  tracking_error_mps_.Reset();
  descent_seen_ = false;
  still_since_s_.reset();
  contact_since_s_.reset();
  outside_funnel_since_s_.reset();
  altitude_m_ = 0.0;
  turned_to_ascend_ = false;
  base_seen_ = false;
}

void Mission::Enter(const PhaseTransition& next, const MissionObservation& obs) {
  PhaseSwitch record;
  record.t_s = obs.t_s;
  record.from = phase_;
  record.to = next.phase;
  record.site = next.site;
  if (next.phase == MissionPhase::kFailsafe) {
    failsafe_frame_ = IsTargetPhase(phase_) ? FrameOf(site_) : VelocityFrame::kBase;
    failsafe_engaged_ = true;
  }
  site_ = next.site;
  const std::optional<StampedFramePose>& site = Site(obs);
  // eq. (K1_K2): the funnel's peak is put at the switching state. An abort out of landing
  // re-parameterizes from the last site pose, however old: it is flown on only once usable.
  if (IsTargetPhase(next.phase) && site.has_value()) {
    record.p_site_D = site->pose.p_F_D();
    const bool landing = next.phase == MissionPhase::kLanding;
    const double K3 = landing ? params_.landing_altitude_m : params_.focus_altitude_m;
    // The ring is put outside the drone, by funnel_ring_ratio and at least min_funnel_radius_m:
    // outside its ring the DCBF pushes the drone away from the axis, so a ring through the drone,
    // or narrower than the wind's drift, would push it off the site (docs/deviations.md).
    const double r_min = params_.min_funnel_radius_m;
    const double ratio = params_.funnel_ring_ratio;
    const double l_ring = ratio * ratio * record.p_site_D.head<2>().squaredNorm();
    dcbf_params_ = SwitchDescendingParams(
        record.p_site_D, K3, std::max({l_ring, r_min * r_min, kMinSwitchingSquaredDistance_m2}));
    descending_barrier_->SetSwitchingParams(dcbf_params_);
  }
  if (next.phase == MissionPhase::kTouchdown || next.phase == MissionPhase::kFailsafe) {
    descent_started_ = next.phase == MissionPhase::kFailsafe;
    touchdown_entered_s_ = obs.t_s;
    descent_seen_ = false;
    still_since_s_.reset();
    contact_since_s_.reset();
  }
  record.dcbf = dcbf_params_;
  outside_funnel_since_s_.reset();
  lost_at_ceiling_since_s_.reset();
  phase_ = next.phase;
  if (switches_.size() < kSwitchLogCapacity) {
    switches_.push_back(record);
  } else {
    ++switches_dropped_;
  }
}

const MissionCommand& Mission::Step(const MissionObservation& obs) {
  try {
    base_seen_ = base_seen_ || (obs.base.has_value() && obs.base->pose.valid &&
                                obs.base->from_markers);
    altitude_m_ = FlownAltitude(obs);
    TrackMargins(obs);
    const MissionGuardValues guards = EvaluateGuards(obs);
    const PhaseTransition next = NextPhase(phase_, site_, guards);
    command_.switched = next.phase != phase_ || next.site != site_;
    if (command_.switched) {
      if (phase_ == MissionPhase::kAscending) {
        approach_took_target_in_view_ = guards.target_switchable;
      }
      Enter(next, obs);
      altitude_m_ = FlownAltitude(obs);  // the new phase may fly on another frame
    }
    Command(obs);
  } catch (...) {
    // Nothing here should throw; if it does, hover rather than fly an undefined command.
    command_.u.setZero();
    command_.pose_trusted = false;
    command_.pose_loss = PoseLossResponse::kHold;
  }
  if (!command_.u.allFinite()) command_.u.setZero();
  return command_;
}

void Mission::TrackMargins(const MissionObservation& obs) {
  tilt_deviation_rad_.Push(obs.t_s, obs.tilt_deviation_rad);
  tracking_error_mps_.Push(obs.t_s, obs.tracking_error_mps);
}

double Mission::TiltMargin(double t_s) const {
  const RobustMarginParams& r = params_.robust_margin;
  return r.enabled ? tilt_deviation_rad_.Max(t_s, r.window_s, r.tilt_floor_rad) : 0.0;
}

double Mission::DisturbanceBound(double t_s) const {
  const RobustMarginParams& r = params_.robust_margin;
  return r.enabled ? tracking_error_mps_.Max(t_s, r.window_s, r.tracking_error_floor_mps) : 0.0;
}

void Mission::CommandInFrame(const std::optional<StampedFramePose>& pose, double t_s,
                             const Eigen::Vector3d& u_nom, const BarrierFunction& barrier,
                             const Eigen::Vector3d& barrier_argument,
                             const BarrierContext& context, double alpha, double h_margin,
                             double disturbance_mps, bool outside_safe_set) {
  command_.u_nom = u_nom;
  command_.pose_loss = LossResponse(pose, t_s);
  command_.pose_trusted = command_.pose_loss == PoseLossResponse::kNone ||
                      command_.pose_loss == PoseLossResponse::kPropagated;
  // The ceiling is part of the admissible box: its climb bound shrinks to zero there (z-down:
  // climbing is u_z < 0).
  const double max_climb_mps = MaxClimbSpeed(altitude_m_);
  if (!command_.pose_trusted) {
    // At the ceiling a climb is a hold, and the log says so.
    if (command_.pose_loss == PoseLossResponse::kClimb && max_climb_mps <= 0.0) {
      command_.pose_loss = PoseLossResponse::kHold;
    }
    command_.u = command_.pose_loss == PoseLossResponse::kClimb
                     ? Eigen::Vector3d(0.0, 0.0, -max_climb_mps)
                     : Eigen::Vector3d::Zero();
    return;
  }
  FilterRequest request;
  request.barrier = &barrier;
  request.extra_rows = extra_rows_;
  request.context = context;
  request.alpha = alpha;
  request.h_margin = h_margin;
  request.disturbance_mps = disturbance_mps;
  request.p = barrier_argument;
  request.u_nom = u_nom;
  request.u_lo = -params_.v_max_mps;
  request.u_lo.z() = -max_climb_mps;
  request.u_hi = params_.v_max_mps;
  SafetyFilter& filter = outside_safe_set ? static_cast<SafetyFilter&>(passthrough_) : *filter_;
  filter.Filter(request, &command_.filter);
  // The tilt-predicted rows are a prediction, not a barrier: when they and the barrier's rows
  // cannot all hold in the box, the filter would hold, and stopping is itself a change of
  // command that tilts the drone; when a row cannot hold in the box at all, the filter would
  // fly the box's corner that best meets it, hard away from the target, and then back. So the
  // step is filtered again without them.
  const bool cannot_hold = command_.filter.relaxed() ||
                           (command_.filter.status == FilterStatus::kFilterFailed &&
                            command_.filter.qp_status == solvers::QpStatus::kInfeasible);
  if (predicted_rows_ > 0 && cannot_hold) {
    request.extra_rows.truncate(request.extra_rows.size() - predicted_rows_);
    filter_->Filter(request, &command_.filter);
    command_.predicted_rows_dropped = true;
  }
  command_.u = command_.filter.u;
}

void Mission::Command(const MissionObservation& obs) {
  command_.phase = phase_;
  command_.site = site_;
  command_.thrust_scale = 1.0;
  command_.yaw_des_rad = 0.0;  // X' = [1, 0, 0]: the heading frame's x axis
  command_.altitude_m = altitude_m_;
  command_.h_v.reset();
  command_.h_d.reset();
  extra_rows_.clear();
  predicted_rows_ = 0;
  command_.predicted_rows_dropped = false;
  const Eigen::Vector3d& K = params_.K_nominal;

  switch (phase_) {
    case MissionPhase::kTakeOff:
    case MissionPhase::kAscending: {
      command_.frame = VelocityFrame::kBody;
      command_.heading_frame = HeadingFrame::kBase;
      // The turn to the ascent's heading waits for half the take-off height: lower, the camera
      // is a decimetre over the base's array and its offset swings the array out of view.
      if (altitude_m_ >= 0.5 * params_.takeoff_altitude_m) turned_to_ascend_ = true;
      command_.yaw_des_rad = turned_to_ascend_ ? params_.AscendingYaw() : 0.0;
      const bool base_known = obs.base.has_value() && obs.base->pose.valid;
      const Eigen::Vector3d p_D_W = base_known ? obs.base->pose.p_D_F : Eigen::Vector3d::Zero();
      // Take-off climbs while centring over the base; ascending flies the a-priori direction.
      const Eigen::Vector3d u_nom =
          phase_ == MissionPhase::kTakeOff
              ? Eigen::Vector3d(K.x() * p_D_W.x(), K.y() * p_D_W.y(), -params_.v_max_mps.z())
              : params_.AscendingVelocity_D(base_known ? YawOfBodyIn(obs.base->pose)
                                                       : params_.AscendingYaw());
      // Only while ascending: in take-off the base's array fills the view, the VCBF is far
      // below zero, and the margin would only make its condition infeasible for longer.
      const bool ascending = phase_ == MissionPhase::kAscending;
      // The camera's true attitude and rate, and W's axes to place the base's corners.
      BarrierContext context;
      if (base_known) context.R_B_F = obs.base->pose.R_D_F();
      context.R_D_B = obs.R_D_Dbar;
      context.omega_D = obs.omega_D;
      const BarrierFunction& barrier = !ascending && takeoff_barrier_ != nullptr
                                           ? *takeoff_barrier_
                                           : *ascending_barrier_;
      // Take-off starts outside the VCBF's safe set: from 0.1 m over the base the camera's cone
      // holds the base's origin only with the camera right above it. There the relaxed filter
      // would fly the box's corner that raises h fastest, against the centring that keeps the
      // base under the drone, and a gust then carries the base out of view a few centimetres
      // up. So while h < 0 take-off flies its nominal climb (the passthrough), and wherever
      // h >= 0 the filter keeps it (docs/deviations.md). Take-off's barrier has one row
      // (MakeTakeOffBarrier).
      bool outside_safe_set = false;
      if (!ascending && base_known) {
        barrier.EvaluateRows(p_D_W, context, &takeoff_rows_);
        outside_safe_set = takeoff_rows_.rows[0].h < 0.0;
      }
      CommandInFrame(obs.base, obs.t_s, u_nom, barrier, p_D_W, context,
                     params_.alpha_v,
                     ascending ? TiltMargin(obs.t_s) : 0.0,
                     ascending ? DisturbanceBound(obs.t_s) : 0.0, outside_safe_set);
      // Before the base is first seen, take-off climbs blind: going up is how it gets seen.
      if (phase_ == MissionPhase::kTakeOff && !command_.pose_trusted) {
        command_.u = Eigen::Vector3d(0.0, 0.0, -MaxClimbSpeed(altitude_m_));
        command_.pose_loss = PoseLossResponse::kClimb;
      }
      if (command_.pose_trusted) command_.h_v = command_.filter.h;
      break;
    }
    case MissionPhase::kApproaching:
    case MissionPhase::kLanding: {
      command_.frame = FrameOf(site_);
      command_.heading_frame = HeadingOf(site_);
      const std::optional<StampedFramePose>& site = Site(obs);
      const bool site_known = site.has_value() && site->pose.valid;
      const Eigen::Vector3d p_F_D = site_known ? site->pose.p_F_D() : Eigen::Vector3d::Zero();
      // The paper writes u_T = K p_T^D, which points away from the target; this is the
      // attractive form toward the goal above the site (docs/deviations.md).
      const Eigen::Vector3d goal_F(0.0, 0.0, -dcbf_params_.K3);
      const Eigen::Vector3d u_nom = K.cwiseProduct(goal_F - p_F_D);
      if (descending_fov_ != nullptr && site_ == LandingSite::kTarget && site_known) {
        AddTargetFovRows(obs, site->pose);
      }
      // Only while approaching: low in the funnel the marker is wide in the image, and rows
      // that hold its corners against every gust's tilt starve the DCBF. Only while the camera
      // sees it: rows of a marker already lost, relaxed to the box, would fly the drone away
      // from it for as long as it stays lost (docs/rect_fov.md). Only after a switch that took
      // the target well in view: one that a stalled ascent took at the image's edge they would
      // hold there, since any acceleration toward it tilts it out, and the approach never starts.
      if (tilt_image_ != nullptr && phase_ == MissionPhase::kApproaching &&
          approach_took_target_in_view_ && site_ == LandingSite::kTarget && site_known &&
          LossResponse(site, obs.t_s) == PoseLossResponse::kNone) {
        AddTiltPredictedRows(obs, site->pose);
      }
      CommandInFrame(site, obs.t_s, u_nom, *descending_barrier_, p_F_D, BarrierContext{},
                     params_.alpha_d, 0.0,
                     params_.robust_margin.descending ? DisturbanceBound(obs.t_s) : 0.0);
      if (command_.pose_trusted) command_.h_d = command_.filter.h;
      break;
    }
    case MissionPhase::kTouchdown:
      CommandTouchdown(obs);
      break;
    case MissionPhase::kFailsafe:
      CommandFailsafe(obs);
      break;
    case MissionPhase::kLanded:
      command_.u.setZero();
      command_.u_nom.setZero();
      command_.pose_trusted = false;
      command_.pose_loss = PoseLossResponse::kNone;
      command_.thrust_scale = 0.0;
      break;
  }
}

void Mission::EvaluateTargetImageRows(const BarrierFunction& barrier,
                                      const MissionObservation& obs,
                                      const Eigen::Matrix3d& R_D_Dbar,
                                      const FramePose& target_in_Dbar, BarrierRows* rows) {
  // The velocity frame is T (level at the drone): the marker's origin seen from the drone, in
  // T's axes, is -p_T^D and moves by -u (s = -1); the camera's attitude in T is
  // R_D^T = R_D^Dbar R_Dbar^T.
  BarrierContext context;
  context.R_D_B = R_D_Dbar * target_in_Dbar.R_D_F();
  context.omega_D = obs.omega_D;
  barrier.EvaluateRows(-target_in_Dbar.p_F_D(), context, rows);
}

void Mission::AddTargetFovRows(const MissionObservation& obs, const FramePose& target_in_Dbar) {
  EvaluateTargetImageRows(*descending_fov_, obs, obs.R_D_Dbar, target_in_Dbar, &fov_rows_);
  // The robust form only with robust_margin.descending, as the DCBF's: the ascent's 12 degree
  // floor leaves no room for the marker in the image below about 1 m.
  const bool robust = params_.robust_margin.descending;
  const double m = robust ? TiltMargin(obs.t_s) : 0.0;
  const double delta = robust ? DisturbanceBound(obs.t_s) : 0.0;
  for (int i = 0; i < fov_rows_.size; ++i) {
    extra_rows_.push_back(RobustCbfRow(fov_rows_.rows[i], descending_fov_->kinematics_sign(),
                                       params_.alpha_d, m, delta));
  }
}

void Mission::AddTiltPredictedRows(const MissionObservation& obs,
                                   const FramePose& target_in_Dbar) {
  EvaluateTargetImageRows(*tilt_image_, obs, obs.R_D_Dbar, target_in_Dbar, &tilt_rows_);
  // All in T's axes, the approach's velocity frame; R_D^T maps T's axes to D's, so its last row
  // is D's z axis in T.
  const Eigen::Matrix3d R_T_Dbar = target_in_Dbar.R_D_F().transpose();
  const Eigen::Matrix3d R_D_T = obs.R_D_Dbar * target_in_Dbar.R_D_F();
  const TiltResponse response = PredictTiltResponse(
      R_D_T.row(2).transpose(), R_T_Dbar * obs.tracker_force_Dbar_N,
      R_T_Dbar * obs.last_command_Dbar_mps, obs.tracker_gain_Ns_per_m);
  if (!response.valid) return;
  // One row per image edge, its nearest corner's at the last command: a turn moves every corner
  // by nearly the same angle, and four rows keep the filter small.
  constexpr int kEdges = RectFovCbf::kEdges;  // tilt_image_ is a rect_fov: row 4 k + e
  for (int edge = 0; edge < kEdges; ++edge) {
    const BarrierRow* nearest = nullptr;
    double nearest_h = 0.0;
    for (int i = edge; i < tilt_rows_.size; i += kEdges) {
      const BarrierRow& row = tilt_rows_.rows[i];
      const double h = row.h + row.dh_dtilt.dot(response.psi);
      if (nearest == nullptr || h < nearest_h) {
        nearest = &row;
        nearest_h = h;
      }
    }
    if (nearest != nullptr &&
        extra_rows_.push_back(
            TiltPredictedRow(*nearest, response, params_.tilt_prediction.margin_rad))) {
      ++predicted_rows_;
    }
  }
}

void Mission::CommandTouchdown(const MissionObservation& obs) {
  // Below the landing region the markers are unreliable (paper): a slow descent to contact, not
  // filtered (the DCBF forbids going below K3), then the thrust ramps down.
  command_.frame = FrameOf(site_);
  command_.heading_frame = HeadingOf(site_);
  // Hold the horizontal position on the last pose, propagated by the IMU's dead reckoning (it
  // is fresh enough for the second or two this takes); without one, hold the velocity.
  const std::optional<StampedFramePose>& site = Site(obs);
  const bool site_known = site.has_value() && site->pose.valid;
  Eigen::Vector2d u_xy = Eigen::Vector2d::Zero();
  if (site_known) {
    const Eigen::Vector3d p_F_D = site->pose.p_F_D();
    u_xy = -params_.touchdown_position_gain_per_s * p_F_D.head<2>();
    u_xy = u_xy.cwiseMax(-params_.v_max_mps.head<2>()).cwiseMin(params_.v_max_mps.head<2>());
  }
  // Descend only once centred (or after touchdown_align_timeout_s): the last chance to correct.
  if (!descent_started_ &&
      (!site_known || site->pose.p_F_D().head<2>().norm() <= params_.touchdown_alignment_m ||
       obs.t_s - touchdown_entered_s_ >= params_.touchdown_align_timeout_s)) {
    descent_started_ = true;
  }
  command_.u_nom = Eigen::Vector3d(u_xy.x(), u_xy.y(),
                                   descent_started_ ? params_.touchdown_speed_mps : 0.0);
  command_.u = command_.u_nom;
  command_.pose_trusted = false;
  command_.pose_loss = PoseLossResponse::kNone;
  DetectContact(obs);
}

void Mission::CommandFailsafe(const MissionObservation& obs) {
  // Nothing left to fly on: hold still on the IMU and descend to contact, as a flight
  // controller's own failsafe would.
  command_.frame = failsafe_frame_;
  command_.heading_frame =
      failsafe_frame_ == VelocityFrame::kTarget ? HeadingFrame::kTarget : HeadingFrame::kBase;
  const double speed_mps = obs.climb_m > params_.failsafe_slow_height_m
                               ? params_.failsafe_descent_speed_mps
                               : params_.touchdown_speed_mps;
  command_.u_nom = Eigen::Vector3d(0.0, 0.0, speed_mps);
  command_.u = command_.u_nom;
  command_.pose_trusted = false;
  command_.pose_loss = PoseLossResponse::kHold;
  DetectContact(obs);
}

void Mission::DetectContact(const MissionObservation& obs) {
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
