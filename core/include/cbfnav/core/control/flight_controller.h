#pragma once

#include "cbfnav/core/control/adaptive_velocity_controller.h"
#include "cbfnav/core/control/attitude_controller.h"
#include "cbfnav/core/control/quad_x_mixer.h"
#include "cbfnav/core/control/vehicle_state.h"

namespace cbfnav::core {

struct FlightControllerParams {
  AdaptiveVelocityParams velocity;
  AttitudeParams attitude;
  QuadXMixerParams mixer;

  /// Both loops with the paper's values (K_v is ours: the paper gives none).
  static FlightControllerParams Paper();
  /// Both loops tuned for the simulated X500 (docs/deviations.md).
  static FlightControllerParams Tuned();
};

/// What the mission asks of the inner loops, in the same frame i as the state.
struct FlightSetpoint {
  Eigen::Vector3d v_des_i = Eigen::Vector3d::Zero();  ///< eq. (des_vel), m/s
  double yaw_des_rad = 0.0;                           ///< heading psi of X', rad
};

/// Everything one cascade step decided, for logging.
struct FlightCommand {
  RotorCommand rotors;
  VelocityCommand velocity;
  AttitudeCommand attitude;

  /// Any stage saw invalid input (its safe command was used).
  bool input_invalid() const {
    return velocity.input_invalid || attitude.input_invalid || rotors.input_invalid;
  }
};

/// The paper's two inner loops and the mixer: velocity tracker -> desired rotation and attitude
/// PID -> rotor speeds. The one control stack: the Autopilot that missions fly runs these stages
/// at their own rates (StepVelocity at the position rate, StepAttitude and Mix at the IMU rate),
/// and Step() runs all three at one rate for the closed-loop tests, so both fly the same objects.
/// Frame i is whichever z-down level frame the state and the setpoint are given in (W while
/// ascending, T while descending); the adaptive estimates carry over a frame switch, the
/// horizontal force turned into the new frame (ChangeFrame). No allocation, never throws.
class FlightController {
 public:
  /// Throws std::invalid_argument when a part's params are invalid, or when the velocity loop
  /// may ask more thrust than the mixer's rotors can give (velocity.max_thrust_N > 4 f_max).
  /// No default: the gains flown are named (Paper() or Tuned(); see AdaptiveVelocityParams).
  explicit FlightController(const FlightControllerParams& params);

  /// The three stages at one rate.
  FlightCommand Step(const InertialState& state_i, const FlightSetpoint& setpoint,
                     double dt_s) noexcept;

  /// The velocity tracker alone (eq. pos_control): the force tau_p to fly v_des_i.
  VelocityCommand StepVelocity(const Eigen::Vector3d& v_i, const Eigen::Vector3d& v_des_i,
                               double dt_s) noexcept {
    return velocity_.Step(v_i, v_des_i, dt_s);
  }
  /// The attitude PID alone (eq. att_control), toward the rotation that points the thrust along
  /// tau_p_i with heading yaw_des_rad.
  AttitudeCommand StepAttitude(const InertialState& state_i, const Eigen::Vector3d& tau_p_i,
                               double yaw_des_rad, double dt_s) noexcept {
    return attitude_.Step(MakeAttitudeInput(state_i, tau_p_i, yaw_des_rad, dt_s));
  }
  /// The mixer alone: rotor speeds for a collective thrust and body torques.
  RotorCommand Mix(double thrust_N, const Eigen::Vector3d& torque_D) const noexcept {
    return mixer_.Mix(thrust_N, torque_D);
  }

  void Reset();

  /// Frame i switches (R_new_old: the new frame's axes from the old's): see
  /// AdaptiveVelocityController::ChangeFrame. The attitude loop's state is in the body frame.
  void ChangeFrame(const Eigen::Matrix3d& R_new_old) noexcept { velocity_.ChangeFrame(R_new_old); }

  const AdaptiveVelocityController& velocity() const { return velocity_; }
  const AttitudeController& attitude() const { return attitude_; }
  const QuadXMixer& mixer() const { return mixer_; }

 private:
  AdaptiveVelocityController velocity_;
  AttitudeController attitude_;
  QuadXMixer mixer_;
};

}  // namespace cbfnav::core
