#include "cbfnav/core/autopilot/autopilot.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "cbfnav/config/param_check.h"

namespace cbfnav::core {
namespace {

// A robot frame seen from another body-fixed frame B instead of D: p_B^F = R_B^D p_D^F,
// R_B^F = R_B^D R_D^F. The drone's position in F (p_F_D) is unchanged.
std::optional<StampedFramePose> SeenFrom(std::optional<StampedFramePose> seen,
                                         const Eigen::Matrix3d& R_B_D) {
  if (seen.has_value()) {
    seen->pose.p_D_F = R_B_D * seen->pose.p_D_F;
    seen->pose.q_D_F = Eigen::Quaterniond(R_B_D * seen->pose.R_D_F());
  }
  return seen;
}

RobotFrame FrameOf(VelocityFrame frame) {
  return frame == VelocityFrame::kTarget ? RobotFrame::kTarget : RobotFrame::kBase;
}

}  // namespace

std::string StartOnBase::Validate() const {
  return config::ParamCheck()
      .Finite("start_on_base.p_W_D_m", p_W_D_m)
      .InRange("start_on_base.yaw_rad", yaw_rad, -7.0, 7.0)
      .InRange("start_on_base.position_sigma_m", position_sigma_m, 1e-3, 1.0)
      .InRange("start_on_base.heading_sigma_rad", heading_sigma_rad, 1e-3, 1.0)
      .message();
}

std::string AutopilotParams::Validate() const {
  if (start_on_base.enabled) {
    if (std::string why = start_on_base.Validate(); !why.empty()) return why;
  }
  return config::ParamCheck()
      .InRange("position_rate_hz", position_rate_hz, 1.0, 1e4)
      .InRange("body_frame_time_constant_s", body_frame_time_constant_s, 0.0, 60.0)
      .Positive("max_yaw_rate_radps", max_yaw_rate_radps)
      .InRange("ground_alignment_s", ground_alignment_s, 0.0, 600.0)
      .message();
}

Autopilot::Autopilot(const AutopilotParams& params, std::unique_ptr<SafetyFilter> filter)
    : params_(params),
      navigator_(params.navigation),
      mission_(params.mission, std::move(filter)),
      flight_(params.flight),
      position_period_s_(1.0 / params.position_rate_hz) {
  if (std::string why = params_.Validate(); !why.empty()) {
    throw std::invalid_argument("autopilot: " + why);
  }
}

void Autopilot::Reset() {
  navigator_.Reset();
  mission_.Reset();
  flight_.Reset();
  output_ = AutopilotOutput{};
  mission_command_ = MissionCommand{};
  next_position_s_ = 0.0;
  started_ = false;
  first_imu_s_.reset();
  aligned_ = false;
  has_last_rotor_speed_ = false;
}

void Autopilot::PositionStep(double t_s) {
  // The mission sees the robots from the smoothed body frame Dbar (the body's attitude low-passed
  // over body_frame_time_constant_s), not from the instantaneous body: the steady tilt into the
  // wind still counts, the fast tilting of the attitude loop does not feed back into the CBF
  // (docs/deviations.md, "The VCBF's frame").
  const InertialState imu_N = navigator_.StateIn(RobotFrame::kBase);
  const double dt = started_ ? t_s - last_position_s_ : position_period_s_;
  const double tau = params_.body_frame_time_constant_s;
  q_N_Dbar_ = started_ && tau > 0.0 ? q_N_Dbar_.slerp(dt / (tau + dt), imu_N.q_i_D).normalized()
                                    : imu_N.q_i_D.normalized();
  const Eigen::Matrix3d R_Dbar_N = q_N_Dbar_.conjugate().toRotationMatrix();
  const Eigen::Matrix3d R_Dbar_D = R_Dbar_N * imu_N.R_i_D();
  MissionObservation obs;
  obs.t_s = t_s;
  obs.base = SeenFrom(navigator_.Frame(RobotFrame::kBase), R_Dbar_D);
  obs.target = SeenFrom(navigator_.Frame(RobotFrame::kTarget), R_Dbar_D);
  obs.v_D = R_Dbar_N * imu_N.v_i;
  obs.climb_m = navigator_.HeightAboveBoot_m();
  // What the robust margins need: how far the camera's axis is from Dbar's (the cone is about
  // the axis, so only the z axes' angle counts), and the tracker's error against the last
  // command, in the frame that command was flown in.
  obs.tilt_deviation_rad = std::acos(std::clamp(R_Dbar_D(2, 2), -1.0, 1.0));
  // A barrier of the camera's view uses the camera's true attitude and rate (docs/rect_fov.md).
  obs.R_D_Dbar = R_Dbar_D.transpose();
  obs.omega_D = imu_N.omega_D;
  if (started_) {
    const InertialState last_i = navigator_.StateIn(output_.frame);
    obs.tracking_error_mps = (last_i.v_i - output_.v_des_i).norm();
    // The tilt a new command will cause starts from the last force and command.
    const Eigen::Matrix3d R_Dbar_i = R_Dbar_D * last_i.R_i_D().transpose();
    obs.tracker_force_Dbar_N = R_Dbar_i * output_.velocity.tau_p_i;
    obs.last_command_Dbar_mps = R_Dbar_i * output_.v_des_i;
    const AdaptiveVelocityController& tracker = flight_.velocity();
    obs.tracker_gain_Ns_per_m = tracker.params().K_v_Ns_per_m;
    obs.tracker_gain_Ns_per_m.head<2>() *= tracker.HorizontalGainScale();
    obs.hover_force_Dbar_N =
        R_Dbar_i * Eigen::Vector3d(tracker.d_hat_N().x(), tracker.d_hat_N().y(),
                                   -tracker.m_hat_kg() * kGravity_mps2);
  }
  mission_command_ = mission_.Step(obs);

  const RobotFrame frame = FrameOf(mission_command_.frame);
  const InertialState state_i = navigator_.StateIn(frame);
  if (frame != output_.frame || !started_) {
    // A new frame i: start the heading setpoint where the drone points now, and turn the
    // tracker's disturbance estimate into the new frame's axes.
    if (started_) {
      flight_.ChangeFrame(state_i.R_i_D() * navigator_.StateIn(output_.frame).R_i_D().transpose());
    }
    output_.yaw_setpoint_rad = HeadingOf(state_i.R_i_D());
    output_.frame = frame;
  }
  // eq. (des_vel): body-frame velocities are flown in W through R_W^D, with Dbar for D.
  output_.v_des_i = mission_command_.frame == VelocityFrame::kBody
                        ? Eigen::Vector3d(state_i.R_i_D() * R_Dbar_D.transpose() *
                                          mission_command_.u)
                        : mission_command_.u;
  if (mission_command_.thrust_scale < 1.0) {
    // On the platform with the thrust ramping down: stop adapting to a velocity the ground
    // prevents, and push straight up so the drone is held level while the thrust goes.
    output_.velocity.tau_p_i.head<2>().setZero();
  } else {
    output_.velocity = flight_.StepVelocity(state_i.v_i, output_.v_des_i, dt);
  }

  const double max_turn = params_.max_yaw_rate_radps * dt;
  const double turn = WrapAngle(mission_command_.yaw_des_rad - output_.yaw_setpoint_rad);
  output_.yaw_setpoint_rad =
      WrapAngle(output_.yaw_setpoint_rad + std::clamp(turn, -max_turn, max_turn));

  if (mission_command_.pose_trusted && mission_command_.filter.solve_time_s > position_period_s_) {
    ++output_.overruns;
  }
  last_position_s_ = t_s;
  started_ = true;
}

void Autopilot::OnImu(const ImuSample& imu) {
  if (!first_imu_s_.has_value() && std::isfinite(imu.stamp_s)) first_imu_s_ = imu.stamp_s;
  const bool aligning =
      first_imu_s_.has_value() && imu.stamp_s < *first_imu_s_ + params_.ground_alignment_s;
  if (!navigator_.AddImu(imu, aligning) || aligning || aligned_) return;
  aligned_ = true;
  // AssumeFrame refuses a base that already has a track (seen while aligning).
  if (params_.start_on_base.enabled) AssumeStartOnBase(imu);
}

void Autopilot::AssumeStartOnBase(const ImuSample& imu) {
  // The flight controller's roll and pitch (the pad may not be level), the configured heading:
  // R_W^D = Rz(yaw) Rz(-heading_N) R_N^D.
  const StartOnBase& start = params_.start_on_base;
  const Eigen::Matrix3d R_N_D = imu.q_N_D.normalized().toRotationMatrix();
  const Eigen::Matrix3d R_W_D =
      YawRotation(start.yaw_rad) * YawRotation(-HeadingOf(R_N_D)) * R_N_D;
  FramePose pose;
  pose.valid = true;
  pose.q_D_F = Eigen::Quaterniond(R_W_D.transpose());
  pose.p_D_F = -R_W_D.transpose() * start.p_W_D_m;
  pose.covariance.topLeftCorner<3, 3>().diagonal().setConstant(start.position_sigma_m *
                                                               start.position_sigma_m);
  pose.covariance(5, 5) = start.heading_sigma_rad * start.heading_sigma_rad;
  navigator_.AssumeFrame(RobotFrame::kBase, pose, imu.stamp_s);
}

const AutopilotOutput& Autopilot::Step(double t_s, double dt_s) noexcept {
  output_.position_step = false;
  // On the ground, aligning: motors off, no loop runs.
  if (!first_imu_s_.has_value() || t_s < *first_imu_s_ + params_.ground_alignment_s) {
    output_.rotor_speed_radps.setZero();
    return output_;
  }
  if (!started_ || t_s + 1e-9 >= next_position_s_) {
    const bool first = !started_;
    PositionStep(t_s);
    output_.position_step = true;
    // Keep the position loop on its own grid; after a stall, restart the grid from now.
    next_position_s_ = first ? t_s + position_period_s_ : next_position_s_ + position_period_s_;
    if (next_position_s_ <= t_s) next_position_s_ = t_s + position_period_s_;
  }

  output_.attitude = flight_.StepAttitude(navigator_.StateIn(output_.frame),
                                          output_.velocity.tau_p_i, output_.yaw_setpoint_rad,
                                          dt_s);

  const double scale = std::clamp(mission_command_.thrust_scale, 0.0, 1.0);
  if (mission_command_.phase == MissionPhase::kLanded || scale == 0.0) {
    output_.rotor_speed_radps.setZero();  // motors off
    return output_;
  }
  // Only the collective thrust ramps: the attitude keeps its full authority until motors off.
  const RotorCommand rotors = flight_.Mix(scale * output_.attitude.thrust_N,
                                          output_.attitude.torque_D);
  output_.rotor_command_replaced = rotors.input_invalid || !rotors.speed_radps.allFinite();
  if (output_.rotor_command_replaced) {
    ++output_.rotor_command_replacements;
    const Eigen::Vector4d hover =
        flight_.Mix(flight_.velocity().m_hat_kg() * kGravity_mps2, Eigen::Vector3d::Zero())
            .speed_radps;
    output_.rotor_speed_radps = SafeRotorSpeeds(
        rotors, has_last_rotor_speed_ ? &last_rotor_speed_radps_ : nullptr, hover);
  } else {
    output_.rotor_speed_radps = rotors.speed_radps;
    last_rotor_speed_radps_ = rotors.speed_radps;
    has_last_rotor_speed_ = true;
  }
  return output_;
}

Eigen::Vector4d SafeRotorSpeeds(const RotorCommand& mixed, const Eigen::Vector4d* last_radps,
                                const Eigen::Vector4d& hover_radps) {
  if (!mixed.input_invalid && mixed.speed_radps.allFinite()) return mixed.speed_radps;
  if (last_radps != nullptr && last_radps->allFinite()) return *last_radps;
  return hover_radps.allFinite() ? hover_radps : Eigen::Vector4d::Zero();
}

}  // namespace cbfnav::core
