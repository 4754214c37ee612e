#include "cbfnav/sim/plant/quadrotor_params.h"

#include <algorithm>
#include <cmath>

#include "cbfnav/config/param_check.h"

namespace cbfnav::sim {

std::string QuadrotorParams::Validate() const {
  config::ParamCheck check;
  check.InRange("mass_kg", mass_kg, 0.05, 100.0)
      .Positive("inertia_kgm2", inertia_kgm2)
      .Positive("arm_m", arm_m)
      .Positive("rotor.thrust_coefficient_N_per_radps2", rotor.thrust_coefficient_N_per_radps2)
      .Positive("rotor.torque_coefficient_Nm_per_radps2", rotor.torque_coefficient_Nm_per_radps2)
      .NonNegative("rotor.min_speed_radps", rotor.min_speed_radps)
      .Positive("rotor.max_speed_radps", rotor.max_speed_radps)
      .Require(rotor.min_speed_radps < rotor.max_speed_radps,
               "rotor.min_speed_radps < rotor.max_speed_radps")
      .Positive("rotor.time_constant_up_s", rotor.time_constant_up_s)
      .Positive("rotor.time_constant_down_s", rotor.time_constant_down_s)
      .NonNegative("drag.linear_Ns_per_m", drag.linear_Ns_per_m)
      .NonNegative("drag.quadratic_Ns2_per_m2", drag.quadratic_Ns2_per_m2)
      .NonNegative("drag.rotational_Nms_per_rad", drag.rotational_Nms_per_rad)
      .Positive("gear.stiffness_N_per_m", gear.stiffness_N_per_m)
      .NonNegative("gear.damping_Ns_per_m", gear.damping_Ns_per_m)
      .Positive("gear.tangential_stiffness_N_per_m", gear.tangential_stiffness_N_per_m)
      .NonNegative("gear.tangential_damping_Ns_per_m", gear.tangential_damping_Ns_per_m)
      .InRange("gear.friction_coefficient", gear.friction_coefficient, 0.0, 5.0)
      .InRange("rate_hz", rate_hz, 50.0, 100000.0);
  for (const Eigen::Vector3d& foot : gear.feet_D) check.Finite("gear.feet_D", foot);
  // RK4 is stable for |lambda dt| < 2.8; the stiffest modes are the motor lag and the contact.
  const double dt = 1.0 / rate_hz;
  check.Require(std::min(rotor.time_constant_up_s, rotor.time_constant_down_s) > 0.5 * dt,
                "rotor time constants > half a step (RK4 stability)")
      .Require(std::sqrt(4.0 * gear.stiffness_N_per_m / mass_kg) * dt < 1.0,
               "sqrt(4 gear.stiffness_N_per_m / mass_kg) / rate_hz < 1 (RK4 stability)");
  return check.message();
}

}  // namespace cbfnav::sim
