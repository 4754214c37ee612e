#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "cbfnav/sim/plant/contact_model.h"
#include "cbfnav/sim/plant/quadrotor_params.h"
#include "cbfnav/sim/plant/world.h"

namespace cbfnav::sim {

/// The plant's true state; only sensors may read it on the controller's behalf.
struct PlantState {
  Eigen::Vector3d p_W_D = Eigen::Vector3d::Zero();           ///< body origin (CoM) in W, m
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();             ///< its velocity in W, m/s
  Eigen::Quaterniond q_W_D = Eigen::Quaterniond::Identity();  ///< R_W^D
  Eigen::Vector3d omega_D = Eigen::Vector3d::Zero();         ///< body rate, rad/s
  Eigen::Vector4d rotor_speed_radps = Eigen::Vector4d::Zero();  ///< PX4 order (QuadXAllocation)
};

/// The 6-DoF quadrotor of eq. (p_tau), (q_tau), (force_map) in W (z-down):
///   m p'' = R_W^D F_D - m G + F_contact + F_ext,   F_D = [0, 0, -sum f_i] + drag
///   J w'  = tau_rotors + tau_contact + tau_ext - c_rot w - w x J w      (gyroscopic coupling)
///   q'    = 1/2 q (x) [0, w],   w_i' = (sat(w_i,cmd) - w_i) / T_up|down  (motor lag)
/// integrated with fixed-step RK4 (the quaternion renormalized after each step); the wind and the
/// commands are held over a step. Step() does not allocate and never throws; a non-finite rotor
/// command is replaced by 0 rad/s and counted.
class QuadrotorPlant {
 public:
  /// Throws std::invalid_argument when params.Validate() fails. `world` must outlive the plant.
  QuadrotorPlant(const QuadrotorParams& params, const World& world);

  /// Sets the state and time and forgets contacts and touchdowns.
  void Reset(const PlantState& state, double t_s = 0.0);

  /// Advances by dt_s() with rotor speed commands (rad/s, saturated to the rotors' range) and the
  /// wind velocity in W.
  void Step(const Eigen::Vector4d& rotor_speed_cmd_radps, const Eigen::Vector3d& wind_W);

  /// A disturbance wrench held until changed: force in W (N), torque about the CoM in D (N m).
  void SetExternalWrench(const Eigen::Vector3d& force_W, const Eigen::Vector3d& torque_D);

  /// The state of a drone at rest with its feet on the plane z_W = surface_z_W (no sag), body
  /// origin above (x, y), level at heading yaw, rotors stopped.
  PlantState RestingState(double x_W, double y_W, double surface_z_W, double yaw_rad = 0.0) const;
  /// How far the lowest foot is below the body's origin, m (z-down: the largest foot z).
  static double FootDepth_m(const QuadrotorParams& params);

  /// The rotor speeds that hold the true weight with no drag: sqrt(m g / (4 k_f)).
  double HoverRotorSpeed_radps() const;

  const PlantState& state() const { return state_; }
  /// The specific force of the last step in D (its mean acceleration less gravity, in mid-step
  /// body axes), m/s^2: what an ideal accelerometer reads; [0, 0, -9.81] at rest, level.
  const Eigen::Vector3d& specific_force_D() const { return specific_force_D_; }
  double time_s() const { return t_s_; }
  double dt_s() const { return dt_s_; }
  const QuadrotorParams& params() const { return params_; }
  const ContactModel& contact() const { return contact_; }
  int invalid_command_count() const { return invalid_commands_; }

 private:
  using StateVector = Eigen::Matrix<double, 17, 1>;

  StateVector Derivative(const StateVector& x, const Eigen::Vector4d& cmd,
                         const Eigen::Vector3d& wind_W) const;

  QuadrotorParams params_;
  const World* world_;
  ContactModel contact_;
  Eigen::Matrix4d allocation_;
  Eigen::Vector3d inertia_;
  Eigen::Vector3d inverse_inertia_;
  double inverse_mass_ = 0.5;  // reciprocals: a division costs ~15 multiplications here
  double inverse_lag_up_ = 80.0;
  double inverse_lag_down_ = 40.0;
  Eigen::Vector3d external_force_W_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d external_torque_D_ = Eigen::Vector3d::Zero();
  double dt_s_ = 0.001;
  double t_s_ = 0.0;
  PlantState state_;
  Eigen::Vector3d specific_force_D_{0.0, 0.0, -9.81};
  int invalid_commands_ = 0;
};

}  // namespace cbfnav::sim
