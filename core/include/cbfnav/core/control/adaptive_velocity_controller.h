#pragma once

#include <numbers>
#include <string>

#include <Eigen/Core>

namespace cbfnav::core {

/// Gains and limits of the adaptive velocity tracker (eq. pos_control, kappa, hatM). Forces in N,
/// in a z-down level frame i (W or T). See docs/deviations.md, "Plant and controllers".
/// The rule for every controller's params: the struct's defaults are the paper's values (Paper()
/// returns them), Tuned() is the set cbfnav flies, and a controller takes its params explicitly,
/// so that neither set is picked silently (AutopilotParams and the mission file's
/// controller.preset name Tuned()).
struct AdaptiveVelocityParams {
  /// K_v of eq. (pos_control), diagonal, N s/m. Not given by the paper: a horizontal velocity
  /// bandwidth K_v/m of 6 rad/s on the 2 kg X500 (with fixed gains 8.6 rad/s 30% lighter, still
  /// below the 15 rad/s attitude loop; gain_reference_mass_kg keeps it at 6 within +-20 % of the
  /// mass), and a vertical loop that, closed through the m_hat law (natural frequency
  /// 9.81 / sqrt(m)), has a damping ratio of about 0.7. See docs/deviations.md.
  Eigen::Vector3d K_v_Ns_per_m{12.0, 12.0, 20.0};
  double eta_kappa_per_s = 2.5;  ///< leakage eta_kappa of eq. (kappa)
  double eta_m_per_s = 0.5;      ///< leakage eta_m of eq. (hatM)
  /// Adaptation gains in front of ||e|| and -e^T G; the paper's laws have 1 (implicit).
  double gamma_kappa = 1.0;  ///< N per (m/s) per s
  double gamma_m = 1.0;      ///< kg per (m/s * m/s^2) per s
  double kappa0_N = 0.01;    ///< kappa_hat(0) > 0
  double m0_kg = 0.1;        ///< m_hat(0) > 0
  /// Projection bounds of the estimates (the laws' leakage already bounds them; these keep them
  /// physical through transients and sensor faults).
  double kappa_max_N = 10.0;
  double m_min_kg = 0.05;
  double m_max_kg = 5.0;
  /// Boundary layer delta of the smoothed unit error e / sqrt(||e||^2 + delta^2), m/s: the
  /// discontinuous e/||e|| of eq. (pos_control) equals it for ||e|| >> delta and is a gain
  /// kappa_hat/delta near e = 0.
  double boundary_layer_mps = 0.02;
  /// Horizontal disturbance estimate d_hat (not in the paper; 0 switches it off):
  /// d_hat' = -gamma_d e_xy - eta_d d_hat, ||d_hat|| <= d_max_N, added to tau_xy.
  double gamma_d = 0.0;  ///< N per (m/s) per s
  double eta_d_per_s = 0.0;
  double d_max_N = 5.0;
  /// The horizontal K_v and gamma_d are a vehicle's of this mass, kg: they are scaled by m_hat /
  /// it, within [gain_scale_min, gain_scale_max], so that the loop's bandwidth K_v / m and its
  /// damping stay as tuned on a lighter or heavier vehicle. A light drone with fixed gains flies
  /// a faster velocity loop above the same attitude loop, and under the rect_fov rows, which read
  /// the camera's tilt, it oscillated (docs/deviations.md, "Velocity gains scaled with the mass
  /// estimate"). The clamp is the design envelope, +-20 %: while the thrust spins up before
  /// lift-off, m_hat is the thrust's integrator, not yet a mass. 0: fixed gains (the paper's).
  double gain_reference_mass_kg = 0.0;
  double gain_scale_min = 0.8;
  double gain_scale_max = 1.2;
  /// What the rotors can give: |tau| <= max_thrust_N, its upward part >= min_thrust_N, and the
  /// tilt of tau from the vertical <= max_tilt_rad (the horizontal part is cut first).
  double max_thrust_N = 30.0;
  double min_thrust_N = 1.0;
  double max_tilt_rad = 35.0 * std::numbers::pi / 180.0;
  /// Steps longer than this (s) are treated as invalid input.
  double max_dt_s = 0.1;

  /// The paper's values (eta_kappa 2.5, eta_m 0.5, kappa(0) 0.01, m(0) 0.1, unit adaptation
  /// gains) with the K_v chosen here.
  static AdaptiveVelocityParams Paper();
  /// The paper's laws with a 50x smaller eta_m (in SI units the paper's eta_m = 0.5 leaves a
  /// steady sink rate of about eta_m m / 9.81 = 0.1 m/s on a 2 kg drone) and the horizontal
  /// disturbance estimate on (gamma_d 30: with K_v a PI loop at 3.9 rad/s, damping ratio 0.77
  /// for 2 kg), which rejects the steady wind drag that the paper's laws leave as an error and
  /// the slow part of the gusts (docs/deviations.md, issue 6).
  static AdaptiveVelocityParams Tuned();

  /// Empty when valid, otherwise the first field out of range, its value and the range.
  std::string Validate() const;
};

/// One step's output of the velocity tracker, all in frame i.
struct VelocityCommand {
  Eigen::Vector3d tau_p_i = Eigen::Vector3d::Zero();  ///< force of eq. (pos_control), limited, N
  Eigen::Vector3d e_i = Eigen::Vector3d::Zero();      ///< velocity error of eq. (error), m/s
  double kappa_hat_N = 0.0;                           ///< estimates after this step
  double m_hat_kg = 0.0;
  Eigen::Vector2d d_hat_N = Eigen::Vector2d::Zero();
  bool saturated = false;  ///< tau was changed to what the rotors give (see LimitThrustVector)
  bool input_invalid = false;  ///< a non-finite input or a bad dt: tau is the hold force
};

/// The adaptive velocity tracker of eq. (error), (pos_control), (kappa), (hatM):
///   e = v - v_des,  tau = -K_v e - kappa_hat e/||e|| + m_hat G,
///   kappa_hat' = ||e|| - eta_kappa kappa_hat,  m_hat' = -e^T G - eta_m m_hat.
/// With G = [0, 0, -9.81] (z-down) a drone that sinks has e_z > 0, so -e^T G = 9.81 e_z > 0 and
/// m_hat grows: the law drives m_hat toward the mass in this convention (up to the leakage bias).
/// The adaptive laws are integrated with forward Euler over dt. While tau saturates, an estimate
/// may only move the way that leaves the saturation (anti-windup): at the thrust or tilt limit
/// m_hat, kappa_hat and ||d_hat|| may not grow; at the minimum thrust m_hat may not shrink.
/// Step() does not allocate, never throws and never returns a non-finite force: on invalid input
/// it returns the hold force m_hat G (level, at the current mass estimate) and flags it.
class AdaptiveVelocityController {
 public:
  /// Throws std::invalid_argument when params.Validate() fails.
  /// No default: the gains flown are named (Paper() or Tuned(); see AdaptiveVelocityParams).
  explicit AdaptiveVelocityController(const AdaptiveVelocityParams& params);

  /// v_i: measured velocity in frame i, v_des_i: desired velocity (eq. des_vel), m/s; dt_s: time
  /// since the previous step, s.
  VelocityCommand Step(const Eigen::Vector3d& v_i, const Eigen::Vector3d& v_des_i,
                       double dt_s) noexcept;

  /// Back to kappa(0), m(0), d = 0.
  void Reset();

  /// A switch of frame i (W to T, or back): the horizontal disturbance estimate is a force in
  /// frame i's axes, so it turns with them (R_new_old: the new frame's axes from the old's); the
  /// scalars carry over as they are. Without it a wind learned in W pushes 90 degrees off in T.
  void ChangeFrame(const Eigen::Matrix3d& R_new_old) noexcept;

  double kappa_hat_N() const { return kappa_hat_; }
  double m_hat_kg() const { return m_hat_; }
  /// The factor on the horizontal K_v and gamma_d now (AdaptiveVelocityParams::
  /// gain_reference_mass_kg); 1 with fixed gains.
  double HorizontalGainScale() const;
  const Eigen::Vector2d& d_hat_N() const { return d_hat_; }
  const AdaptiveVelocityParams& params() const { return params_; }

 private:
  AdaptiveVelocityParams params_;
  double tan_max_tilt_ = 0.0;
  double kappa_hat_ = 0.0;
  double m_hat_ = 0.0;
  Eigen::Vector2d d_hat_ = Eigen::Vector2d::Zero();
};

/// e / sqrt(||e||^2 + delta^2): the boundary-layer form of e/||e||, 0 at e = 0.
Eigen::Vector3d SmoothedUnit(const Eigen::Vector3d& e, double delta);

/// Which limit LimitThrustVector applied.
struct ThrustSaturation {
  bool raised = false;  ///< the upward part was raised to min_thrust
  bool cut = false;     ///< the upward part, the horizontal part or both were cut down
  bool any() const { return raised || cut; }
};

/// Makes a force the rotors can give: upward part in [min_thrust, max_thrust], tilt from the
/// vertical <= max_tilt, magnitude <= max_thrust (the horizontal part is cut first, so altitude
/// is kept before horizontal tracking).
Eigen::Vector3d LimitThrustVector(const Eigen::Vector3d& tau_i, double min_thrust_N,
                                  double max_thrust_N, double max_tilt_rad,
                                  ThrustSaturation* saturation);

}  // namespace cbfnav::core
