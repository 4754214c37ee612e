#include "cbfnav/core/control/flight_controller.h"

#include <stdexcept>

#include "cbfnav/frames/format.h"

namespace cbfnav::core {

FlightControllerParams FlightControllerParams::Paper() {
  return {AdaptiveVelocityParams::Paper(), AttitudeParams::Paper(), QuadXMixerParams{}};
}

FlightControllerParams FlightControllerParams::Tuned() {
  return {AdaptiveVelocityParams::Tuned(), AttitudeParams::Tuned(), QuadXMixerParams{}};
}

FlightController::FlightController(const FlightControllerParams& params)
    : velocity_(params.velocity), attitude_(params.attitude), mixer_(params.mixer) {
  const double rotors_max_N = 4.0 * mixer_.max_rotor_thrust_N();
  if (params.velocity.max_thrust_N > rotors_max_N) {
    throw std::invalid_argument("FlightControllerParams: velocity.max_thrust_N = " +
                                FormatNumber(params.velocity.max_thrust_N) +
                                ": expected at most the rotors' 4 f_max = " +
                                FormatNumber(rotors_max_N));
  }
}

void FlightController::Reset() {
  velocity_.Reset();
  attitude_.Reset();
}

FlightCommand FlightController::Step(const InertialState& state_i, const FlightSetpoint& setpoint,
                                     double dt_s) noexcept {
  FlightCommand out;
  out.velocity = StepVelocity(state_i.v_i, setpoint.v_des_i, dt_s);
  out.attitude = StepAttitude(state_i, out.velocity.tau_p_i, setpoint.yaw_des_rad, dt_s);
  out.rotors = Mix(out.attitude.thrust_N, out.attitude.torque_D);
  return out;
}

}  // namespace cbfnav::core
