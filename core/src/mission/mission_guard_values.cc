// How the mission computes its guards and its pose-loss response from one observation.
#include <algorithm>
#include <cmath>
#include <limits>

#include "cbfnav/core/mission/mission.h"

namespace cbfnav::core {
namespace {

double Age(const std::optional<StampedFramePose>& pose, double t_s) {
  return pose.has_value() && pose->pose.valid ? t_s - pose->stamp_s
                                              : std::numeric_limits<double>::infinity();
}

bool FliesOnAFrame(MissionPhase phase) {
  return phase == MissionPhase::kTakeOff || phase == MissionPhase::kAscending ||
         phase == MissionPhase::kApproaching || phase == MissionPhase::kLanding;
}

// The angle of p_D from Z_D, the camera's axis.
double OffAxisAngle(const Eigen::Vector3d& p_D) {
  return std::atan2(p_D.head<2>().norm(), p_D.z());
}

}  // namespace

const std::optional<StampedFramePose>& Mission::Site(const MissionObservation& obs) const {
  return site_ == LandingSite::kTarget ? obs.target : obs.base;
}

const std::optional<StampedFramePose>& Mission::FlownFrame(const MissionObservation& obs) const {
  return phase_ == MissionPhase::kTakeOff || phase_ == MissionPhase::kAscending ? obs.base
                                                                                 : Site(obs);
}

bool Mission::BlindTakeOff() const {
  return phase_ == MissionPhase::kTakeOff && !base_seen_ && params_.blind_takeoff_ceiling_m >= 0.0;
}

double Mission::Ceiling() const {
  return BlindTakeOff() ? std::min(params_.max_altitude_m, params_.blind_takeoff_ceiling_m)
                        : params_.max_altitude_m;
}

double Mission::MaxClimbSpeed(double altitude_m) const {
  const double room_m = Ceiling() - altitude_m;
  return std::clamp(params_.ceiling_gain_per_s * room_m, 0.0, params_.v_max_mps.z());
}

double Mission::FlownAltitude(const MissionObservation& obs) const {
  // The propagated pose, however old: it is the best estimate there is, and a stale one must
  // still bound the climb. Before the base is first seen, the IMU's climb since the start.
  const std::optional<StampedFramePose>& frame = FlownFrame(obs);
  return frame.has_value() && frame->pose.valid ? -frame->pose.p_F_D().z() : obs.climb_m;
}

PoseLossResponse Mission::LossResponse(const std::optional<StampedFramePose>& pose,
                                       double t_s) const {
  const double age_s = Age(pose, t_s);
  if (age_s <= params_.pose_timeout_s) return PoseLossResponse::kNone;
  if (age_s <= params_.pose_trust_s &&
      pose->position_sigma_m <= params_.max_position_sigma_m) {
    return PoseLossResponse::kPropagated;
  }
  return age_s <= params_.climb_after_s ? PoseLossResponse::kHold : PoseLossResponse::kClimb;
}

MissionGuardValues Mission::EvaluateGuards(const MissionObservation& obs) {
  MissionGuardValues g;
  g.takeoff_altitude_m = params_.takeoff_altitude_m;
  g.base_fresh = Age(obs.base, obs.t_s) <= params_.pose_timeout_s;
  if (g.base_fresh) g.altitude_over_base_m = -obs.base->pose.p_F_D().z();
  if (phase_ == MissionPhase::kAscending) EvaluateAscentGuards(obs, &g);
  if (phase_ == MissionPhase::kApproaching || phase_ == MissionPhase::kLanding) {
    EvaluateSiteGuards(obs, &g);
  }

  const PoseLossResponse loss = LossResponse(FlownFrame(obs), obs.t_s);
  const bool lost = loss == PoseLossResponse::kHold || loss == PoseLossResponse::kClimb;
  if (FliesOnAFrame(phase_) && lost && AtCeiling()) {
    if (!lost_at_ceiling_since_s_.has_value()) lost_at_ceiling_since_s_ = obs.t_s;
  } else {
    lost_at_ceiling_since_s_.reset();
  }
  g.lost_at_ceiling = lost_at_ceiling_since_s_.has_value() &&
                      obs.t_s - *lost_at_ceiling_since_s_ >= params_.failsafe_after_s;
  g.blind_takeoff_topped = BlindTakeOff() && AtCeiling();
  g.thrust_ramp_done =
      contact_since_s_.has_value() && obs.t_s - *contact_since_s_ >= params_.thrust_ramp_s;
  return g;
}

bool Mission::AtCeiling() const {
  // Within v_max_z / (2 ceiling_gain) of it (5 cm by default): the climb is at most half speed.
  return MaxClimbSpeed(altitude_m_) < 0.5 * params_.v_max_mps.z();
}

void Mission::EvaluateAscentGuards(const MissionObservation& obs, MissionGuardValues* g) {
  if (Age(obs.target, obs.t_s) > params_.pose_timeout_s) {
    target_streak_ = 0;
  } else if (obs.target->stamp_s > target_streak_stamp_s_) {
    ++target_streak_;
    target_streak_stamp_s_ = obs.target->stamp_s;
  }
  g->target_tracked = target_streak_ >= params_.switch_min_frames;
  target_tracked_once_ = target_tracked_once_ || g->target_tracked;
  // Seen lately, not only propagated: a target last seen seconds ago, far off at the edge of the
  // view, is an approach flown blind (on the far family such approaches flew away).
  const PoseLossResponse target_loss = LossResponse(obs.target, obs.t_s);
  g->target_held = g->target_tracked ||
                   (target_tracked_once_ && params_.switch_held_within_s >= 0.0 &&
                    Age(obs.target, obs.t_s) <= params_.switch_held_within_s &&
                    (target_loss == PoseLossResponse::kNone ||
                     target_loss == PoseLossResponse::kPropagated));
  // In view: the target's origin near the switch's axis (SwitchOffAxisAngle), and its marker
  // inside the image.
  const bool in_view =
      g->target_tracked &&
      SwitchOffAxisAngle(obs) <= params_.switch_max_off_axis_rad &&
      TargetWellInsideTheImage(obs);
  if (!in_view) switchable_but_tracking_since_s_.reset();
  g->target_switchable = in_view && TrackerSettled(obs);
  // Headway: a new farthest point along the a-priori direction (W's and D's headings agree
  // while ascending), or any point below the ceiling, restarts the stall clock; so does flying
  // without the base's pose (holding then is no sign of the lock's limit).
  const PoseLossResponse base_loss = LossResponse(obs.base, obs.t_s);
  if (base_loss != PoseLossResponse::kNone && base_loss != PoseLossResponse::kPropagated) {
    farthest_since_s_ = obs.t_s;
  } else {
    const Eigen::Vector2d direction = params_.u_D_apriori.head<2>().normalized();
    const double along_m = obs.base->pose.p_F_D().head<2>().dot(direction);
    if (!farthest_m_.has_value() || along_m > *farthest_m_ + params_.ascent_stall_distance_m ||
        !AtCeiling()) {
      farthest_m_ = std::max(along_m, farthest_m_.value_or(along_m));
      farthest_since_s_ = obs.t_s;
    }
  }
  g->ascent_stalled = farthest_m_.has_value() && AtCeiling() &&
                      obs.t_s - farthest_since_s_ >= params_.ascent_stall_time_s;
}

bool Mission::SwitchJudgedOnTheBodyAxis() const {
  // At the ceiling the ascent can climb no more to bring a level angle in: the body's axis, as
  // the paper's rule, rather than a stall and a return to the base.
  return params_.switch_off_axis_from == SwitchAxis::kBody || AtCeiling();
}

Eigen::Vector3d Mission::SwitchAxisInDbar(const MissionObservation& obs) const {
  const Eigen::Vector3d vertical = obs.target->pose.R_D_F().col(2);  // T's z axis (down) in Dbar
  const Eigen::Vector3d& hover_force = obs.hover_force_Dbar_N;
  return params_.switch_off_axis_from == SwitchAxis::kHover && hover_force.norm() > 0.0
             ? Eigen::Vector3d(-hover_force.normalized())
             : vertical;
}

double Mission::SwitchOffAxisAngle(const MissionObservation& obs) const {
  const FramePose& target = obs.target->pose;
  if (SwitchJudgedOnTheBodyAxis()) return OffAxisAngle(target.p_D_F);
  // The direction from the camera to T's origin, in Dbar's axes, against the chosen axis.
  const Eigen::Vector3d camera_to_target = target.p_D_F - params_.vcbf.p_D_C;
  const Eigen::Vector3d axis = SwitchAxisInDbar(obs);
  return std::atan2(camera_to_target.cross(axis).norm(), camera_to_target.dot(axis));
}

bool Mission::TrackerSettled(const MissionObservation& obs) {
  // The tracking test may hold a switch the other tests allow for switch_max_tracking_wait_s:
  // a lock that keeps the command changing must not keep the drone from its target.
  if (params_.switch_max_tracking_error_mps < 0.0 ||
      obs.tracking_error_mps <= params_.switch_max_tracking_error_mps) {
    return true;
  }
  if (!switchable_but_tracking_since_s_) switchable_but_tracking_since_s_ = obs.t_s;
  return obs.t_s - *switchable_but_tracking_since_s_ >= params_.switch_max_tracking_wait_s;
}

bool Mission::TargetWellInsideTheImage(const MissionObservation& obs) {
  if (switch_image_ == nullptr) return true;
  // The image judged is the one the switch's axis names: the camera as it is (body), or turned
  // so that the body's z axis is the chosen axis (the level or the hovering drone, its heading
  // kept), which is where the drone's attitude goes once the approach's accelerations are over.
  Eigen::Matrix3d R_D_Dbar = obs.R_D_Dbar;
  if (!SwitchJudgedOnTheBodyAxis()) {
    const Eigen::Vector3d z_D_in_Dbar = obs.R_D_Dbar.row(2).transpose();
    const Eigen::Matrix3d turn =
        Eigen::Quaterniond::FromTwoVectors(z_D_in_Dbar, SwitchAxisInDbar(obs)).toRotationMatrix();
    R_D_Dbar = obs.R_D_Dbar * turn.transpose();
  }
  EvaluateTargetImageRows(*switch_image_, obs, R_D_Dbar, obs.target->pose, &switch_image_rows_);
  for (int i = 0; i < switch_image_rows_.size; ++i) {
    if (!(switch_image_rows_.rows[i].h >= 0.0)) return false;
  }
  return true;
}

void Mission::EvaluateSiteGuards(const MissionObservation& obs, MissionGuardValues* g) {
  const std::optional<StampedFramePose>& site = Site(obs);
  g->site_fresh = Age(site, obs.t_s) <= params_.pose_timeout_s;
  g->site_lost_in_landing =
      phase_ == MissionPhase::kLanding && Age(site, obs.t_s) > params_.landing_loss_abort_s;
  if (!g->site_fresh) return;
  const Eigen::Vector3d p_F_D = site->pose.p_F_D();
  const Eigen::Vector3d focus_F(0.0, 0.0, -params_.focus_altitude_m);
  g->in_focus_region = (p_F_D - focus_F).norm() < params_.focus_radius_m;
  g->heading_aligned = std::abs(YawOfBodyIn(site->pose)) < params_.heading_tolerance_rad;
  g->in_landing_region =
      p_F_D.z() >= -(params_.landing_altitude_m + params_.landing_region_tolerance_m);
  const double K1 = dcbf_params_.K1;
  const bool outside = phase_ == MissionPhase::kLanding && K1 > 0.0 &&
                       p_F_D.head<2>().norm() > params_.funnel_abort_ratio / std::sqrt(K1);
  if (!outside) outside_funnel_since_s_.reset();
  if (outside && !outside_funnel_since_s_.has_value()) outside_funnel_since_s_ = obs.t_s;
  g->outside_landing_funnel =
      outside && obs.t_s - *outside_funnel_since_s_ >= params_.funnel_abort_delay_s;
}

}  // namespace cbfnav::core
