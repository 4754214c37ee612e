#pragma once

#include <string>

#include <Eigen/Core>

namespace cbfnav::core {

/// What the inertial filter believes of its sensors and the world: its process noise and the
/// initial uncertainty (docs/navigation.md).
struct InertialFilterParams {
  /// White noise on the specific force, m/s^2/sqrt(Hz) (the accelerometer's noise density).
  double accel_noise_density = 1.7e-3;
  /// Random walk of the accelerometer bias, m/s^2/sqrt(s). It also stands for the slow part of
  /// the flight controller's tilt error, which a body-fixed bias absorbs while the heading holds.
  double accel_bias_random_walk = 0.01;
  /// Random walk of each robot frame's heading against N (the flight controller's heading drift),
  /// rad/sqrt(s).
  double heading_random_walk = 1e-3;
  /// Random walk of the barometer's reading against the truth, m/sqrt(s) (its states are
  /// updated only when barometer samples come).
  double baro_bias_random_walk = 0.01;
  /// Random walk of the bias's level part per radian of heading turned, m/s^2/sqrt(rad). The
  /// flight controller's tilt error is fixed in N while the bias is fixed in D, so a turn parts
  /// them; and the gyroscope's cross-axis error turns a yaw turn into a tilt. Both grow with the
  /// angle turned, not with time (docs/navigation.md, "The turns").
  double accel_bias_turn_walk = 0.15;
  /// Over how long after a turn that variance is added, s: the flight controller's levelling
  /// moves the tilt for about its time constant after the turn ends (0: at once).
  double turn_spread_time_s = 5.0;
  /// How often the covariance is propagated, s: the mean moves at every IMU step, the
  /// covariance's transition is accumulated (exactly: Phi keeps its form over many steps) and
  /// applied every period, or before any update or read (0: at every step). The process noise of
  /// a period is propagated as if it came at the period's middle (second order in the period).
  double covariance_period_s = 0.01;
  double initial_velocity_sigma_mps = 0.1;   ///< at the first IMU sample
  double initial_accel_bias_sigma = 0.05;    ///< m/s^2, per axis

  std::string Validate() const;
};

/// The error-state Kalman filter of the relative navigation. Its state is
///   x = [v (3), b (3), y_W (3), psi_W, y_T (3), psi_T, h, b_h]
/// with v the drone's velocity in N, b the accelerometer bias in D, y_F = p_N^D - p_N^F the drone
/// relative to robot frame F's origin in N's axes, psi_F the heading of R_F^N, h the drone's
/// height above its boot point and b_h the barometer's offset from it. With the specific force
/// f_D and the flight controller's attitude R_N^D it propagates as
///   v' = R_N^D (f_D - b) + g_N,   y_F' = v,   b' = w_b,   psi_F' = w_psi,
///   h' = -v_z (z-down),   b_h' = w_h,
/// a marker pose of F measures y_F = -R_N^D p_D^F and psi_F, and the barometer h + b_h, all
/// directly: the model is linear
/// once R_N^D is given, and the filter is a linear Kalman filter on it. Fixed-size, no allocation.
class InertialFilter {
 public:
  static constexpr int kStates = 16;
  static constexpr int kFrames = 2;  ///< 0: the base W, 1: the target T
  using State = Eigen::Matrix<double, kStates, 1>;
  using Covariance = Eigen::Matrix<double, kStates, kStates>;

  /// Throws std::invalid_argument when params.Validate() fails.
  explicit InertialFilter(const InertialFilterParams& params = {});

  /// Zero velocity and bias with their initial uncertainty; no frame seen.
  void Reset();

  /// One IMU step of length dt_s with specific force f_D at attitude R_N_D.
  void Predict(const Eigen::Vector3d& f_D, const Eigen::Matrix3d& R_N_D, double dt_s);

  /// Fuses a velocity measurement in N with per-axis standard deviation sigma_mps.
  void UpdateVelocity(const Eigen::Vector3d& v_N, double sigma_mps);

  /// Fuses a barometer reading of the height above the boot point, m, with standard deviation
  /// sigma_m.
  void UpdateBarometer(double altitude_m, double sigma_m);

  /// Starts frame `f` at y_F = y_N, psi_F = psi with the measurement's uncertainty and no
  /// correlation with the rest (its first sighting, or a restart of its track).
  void StartFrame(int f, const Eigen::Vector3d& y_N, double psi_rad, const Eigen::Matrix3d& R_y,
                  double var_psi);

  /// The normalized innovation squared of measuring (y_N, psi) of frame f with noise (R_y,
  /// var_psi), before any update: chi-square with 4 degrees of freedom when all is consistent.
  double InnovationNis(int f, const Eigen::Vector3d& y_N, double psi_rad, const Eigen::Matrix3d& R_y,
                       double var_psi) const;

  /// Fuses that measurement (the heading residual wrapped to [-pi, pi]).
  void UpdateFrame(int f, const Eigen::Vector3d& y_N, double psi_rad, const Eigen::Matrix3d& R_y,
                   double var_psi);

  Eigen::Vector3d v_N() const { return x_.segment<3>(kVelocity); }
  Eigen::Vector3d accel_bias_D() const { return x_.segment<3>(kBias); }
  double height_m() const { return x_(kHeight); }
  Eigen::Vector3d y_N(int f) const { return x_.segment<3>(FrameIndex(f)); }
  double heading_rad(int f) const { return x_(FrameIndex(f) + 3); }
  Eigen::Matrix3d velocity_covariance() const {
    return covariance().block<3, 3>(kVelocity, kVelocity);
  }
  Eigen::Matrix3d position_covariance(int f) const {
    return covariance().block<3, 3>(FrameIndex(f), FrameIndex(f));
  }
  double heading_variance(int f) const {
    return covariance()(FrameIndex(f) + 3, FrameIndex(f) + 3);
  }
  const State& state() const { return x_; }
  /// P now: any propagation still pending is applied first.
  const Covariance& covariance() const {
    PropagateCovariance();
    return P_;
  }
  const InertialFilterParams& params() const { return params_; }

 private:
  static constexpr int kVelocity = 0;
  static constexpr int kBias = 3;
  static constexpr int kHeight = 14;
  static constexpr int kBaroOffset = 15;
  static constexpr int FrameIndex(int f) { return 6 + 4 * f; }
  void AddTurnNoise(const Eigen::Matrix3d& R_N_D, double dt_s);
  void PropagateCovariance() const;
  void AddProcessNoise(double share) const;  // share of the pending noise, into P

  // The covariance's transition since it was last propagated, Phi = I + E over the steps k:
  // d(v)/d(b) = -A with A = sum R_k dt, d(y_F)/d(v) = T I with T = sum dt, d(y_F)/d(b) = -C
  // with C = sum dt A_(k-1) (A before step k), d(h)/d(v) = -T e_z^T, d(h)/d(b) = e_z^T C; and
  // the process noise of those steps.
  struct PendingPropagation {
    double T = 0.0;
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    double q_velocity = 0.0, q_heading = 0.0, q_baro = 0.0;
    Eigen::Matrix3d Q_bias = Eigen::Matrix3d::Zero();
  };

  InertialFilterParams params_;
  Eigen::Vector2d last_heading_ = Eigen::Vector2d::Zero();  // the body x axis, level part
  double turn_rate_radps_ = 0.0;  // |heading rate|, low-passed over turn_spread_time_s
  State x_;
  // Mutable: a const read of P applies the pending propagation first, which changes no
  // observable state (the filter is used from one thread, as the navigator is).
  mutable Covariance P_;
  mutable PendingPropagation pending_;
};

}  // namespace cbfnav::core
