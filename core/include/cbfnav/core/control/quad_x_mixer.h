#pragma once

#include <string>

#include <Eigen/Core>

namespace cbfnav::core {

/// The rotor layout of a quadrotor in X configuration, PX4 numbering, body axes FRD:
///   rotor 0 front-right CCW, 1 rear-left CCW, 2 front-left CW, 3 rear-right CW
/// (counter-clockwise seen from above), each at (+-r, +-r, 0) with r = arm / sqrt(2).
/// A rotor's thrust f pushes along -Z_D; a CCW rotor's drag reaction yaws the body clockwise seen
/// from above, i.e. +Z_D: tau_z = +c f for CCW, -c f for CW, with c = torque/thrust coefficient.
/// Returns A with [T; tau_x; tau_y; tau_z] = A f (collective thrust N, body torques N m).
Eigen::Matrix4d QuadXAllocation(double arm_m, double torque_per_thrust_m);

/// The rotor model the flight controller believes in (the airframe's datasheet, not the plant's
/// truth): f = k_f w^2 per rotor, yaw torque k_m w^2, speeds limited to [min, max].
struct QuadXMixerParams {
  double arm_m = 0.25;
  double thrust_coefficient_N_per_radps2 = 8.54858e-6;
  double torque_coefficient_Nm_per_radps2 = 8.54858e-6 * 0.016;
  double min_speed_radps = 0.0;
  double max_speed_radps = 1000.0;

  std::string Validate() const;
};

/// Rotor speed commands and what they produce.
struct RotorCommand {
  Eigen::Vector4d speed_radps = Eigen::Vector4d::Zero();  ///< per rotor, PX4 order
  Eigen::Vector4d wrench = Eigen::Vector4d::Zero();  ///< [T; tau_D] these speeds give (model)
  bool saturated = false;      ///< the requested wrench was cut to fit the rotors
  bool input_invalid = false;  ///< a non-finite request: zero torque and zero thrust were used
};

/// From (collective thrust, body torques) to rotor speeds, with priorities when a rotor would
/// leave [f_min, f_max] (as PX4's mixer): roll/pitch torque first (scaled down only if it alone
/// does not fit), then the collective thrust (shifted only as far as roll/pitch needs), then yaw
/// torque (scaled down until every rotor fits).
/// Mix() does not allocate and never throws.
class QuadXMixer {
 public:
  /// Throws std::invalid_argument when params.Validate() fails.
  explicit QuadXMixer(const QuadXMixerParams& params = {});

  RotorCommand Mix(double thrust_N, const Eigen::Vector3d& torque_D) const noexcept;

  /// The rotor thrust range, N.
  double min_rotor_thrust_N() const { return f_min_; }
  double max_rotor_thrust_N() const { return f_max_; }
  const Eigen::Matrix4d& allocation() const { return allocation_; }
  const QuadXMixerParams& params() const { return params_; }

 private:
  QuadXMixerParams params_;
  Eigen::Matrix4d allocation_;
  Eigen::Matrix4d inverse_;
  double f_min_ = 0.0;
  double f_max_ = 0.0;
};

}  // namespace cbfnav::core
