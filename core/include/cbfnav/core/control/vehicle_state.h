#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace cbfnav::core {

/// |G| of eq. (p_tau), m/s^2. The frames are z-down, so gravity pushes +z and G = [0, 0, -9.81]:
/// a hovering drone's force tau_p = m G points up (-z).
inline constexpr double kGravity_mps2 = 9.81;

/// G of eq. (p_tau) in any z-down level frame (W or T).
inline Eigen::Vector3d GravityVector() { return {0.0, 0.0, -kGravity_mps2}; }

/// What the inner loops know of the vehicle (in the paper: from the flight controller's IMU),
/// expressed in a z-down level frame i, i in {W, T}.
struct InertialState {
  double stamp_s = 0.0;                                      ///< time the sample was taken
  Eigen::Vector3d v_i = Eigen::Vector3d::Zero();             ///< velocity of O_D in i, m/s
  Eigen::Quaterniond q_i_D = Eigen::Quaterniond::Identity();  ///< attitude R_i^D (D's axes in i)
  Eigen::Vector3d omega_D = Eigen::Vector3d::Zero();         ///< body rate in D, rad/s

  Eigen::Matrix3d R_i_D() const { return q_i_D.toRotationMatrix(); }
};

/// The same state seen from another level frame j, given R_j^i: v_j = R_j^i v_i,
/// R_j^D = R_j^i R_i^D; the body rate is unchanged (frames i and j do not move relative to each
/// other: the robots are stationary, assumption as:stationary).
InertialState ExpressIn(const InertialState& state_i, const Eigen::Quaterniond& q_j_i);

}  // namespace cbfnav::core
