#pragma once

#include <array>
#include <string>

#include <Eigen/Core>

namespace cbfnav::sim {

/// The simulated rotors (the truth; the controller's mixer has its own copy). Defaults: the
/// PX4 Gazebo X500 (k_f 8.54858e-6 N/(rad/s)^2, k_m/k_f 0.016 m, 1000 rad/s, 12.5/25 ms lag).
struct RotorParams {
  double thrust_coefficient_N_per_radps2 = 8.54858e-6;   ///< f = k_f w^2
  double torque_coefficient_Nm_per_radps2 = 8.54858e-6 * 0.016;  ///< yaw reaction k_m w^2
  double min_speed_radps = 0.0;     ///< commands are saturated to [min, max]
  double max_speed_radps = 1000.0;
  double time_constant_up_s = 0.0125;    ///< first-order lag while spinning up
  double time_constant_down_s = 0.025;   ///< and down
};

/// Aerodynamic drag on the air-relative velocity v_rel = v - wind, per body axis:
/// F_D = -(c_lin + c_quad |v_rel_D|) v_rel_D, and a rotational damping -c_rot omega_D.
/// Defaults give about 2.5 N (a 7 degree tilt) in 5 m/s of wind on a 2 kg drone.
struct DragParams {
  Eigen::Vector3d linear_Ns_per_m{0.25, 0.25, 0.30};
  Eigen::Vector3d quadratic_Ns2_per_m2{0.05, 0.05, 0.10};
  Eigen::Vector3d rotational_Nms_per_rad{0.002, 0.002, 0.002};
};

/// The landing gear's feet against the ground and the robots' platforms: a spring-damper normal
/// force per foot and a stick-slip tangential force (a tangential spring to the stick point,
/// limited to mu N). Defaults: vertical mode sqrt(4 k / m) = 100 rad/s at damping ratio 0.6 for
/// 2 kg, a static sag of m g / (4 k) = 1 mm, 0.1 rad per step at 1 kHz.
struct LandingGearParams {
  /// Foot positions in D, m: the body origin sits 0.2 m above the feet (z-down: feet at +0.2).
  std::array<Eigen::Vector3d, 4> feet_D{Eigen::Vector3d{0.15, 0.15, 0.2},
                                        Eigen::Vector3d{-0.15, -0.15, 0.2},
                                        Eigen::Vector3d{0.15, -0.15, 0.2},
                                        Eigen::Vector3d{-0.15, 0.15, 0.2}};
  double stiffness_N_per_m = 5000.0;            ///< per foot
  double damping_Ns_per_m = 60.0;               ///< per foot
  double tangential_stiffness_N_per_m = 5000.0;  ///< stick spring per foot
  double tangential_damping_Ns_per_m = 60.0;
  double friction_coefficient = 0.6;
};

/// The simulated quadrotor: the truth the controllers never see. An X500-like default.
struct QuadrotorParams {
  double mass_kg = 2.0;
  Eigen::Vector3d inertia_kgm2{0.0217, 0.0217, 0.040};  ///< principal inertia, body axes
  double arm_m = 0.25;  ///< centre to rotor; X layout of core::QuadXAllocation
  RotorParams rotor;
  DragParams drag;
  LandingGearParams gear;
  double rate_hz = 1000.0;  ///< fixed RK4 step 1 / rate_hz
  /// Set state components below 1e-60 (physically zero in SI) to zero after each step, so a
  /// state decaying at rest never reaches denormal floats (each such operation is ~30x slower).
  bool flush_denormals = true;

  double dt_s() const { return 1.0 / rate_hz; }

  /// Empty when valid, otherwise "<field> = <value>: expected <range>".
  std::string Validate() const;
};

}  // namespace cbfnav::sim
