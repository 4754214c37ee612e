#pragma once

// The types every module shares: a robot frame seen from the drone, and one relative-pose
// sample. Target cbfnav::frames (Eigen only), so that a module that needs them needs nothing
// else of cbfnav (cbfnav-estimate links no QP solver).

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace cbfnav::frames {

/// A robot's frame F (the base W or the target T) as seen from the drone's body frame D:
/// what the controller knows of the world. Both the ideal relative-pose sensor (sim) and the
/// marker-based estimator (estimation) produce it.
struct FramePose {
  bool valid = false;                          ///< false: no pose this sample (reason elsewhere)
  Eigen::Vector3d p_D_F = Eigen::Vector3d::Zero();        ///< origin of F in D, m
  Eigen::Quaterniond q_D_F = Eigen::Quaterniond::Identity();  ///< rotation R_D^F (F's axes in D)
  /// Covariance of [position (m); rotation vector (rad)], both in D; zero when unknown.
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();

  Eigen::Matrix3d R_D_F() const { return q_D_F.toRotationMatrix(); }
  /// The drone's position in F (p_F^D = -R_F^D p_D^F), the state of eq. (de_pos_kin).
  Eigen::Vector3d p_F_D() const { return -(q_D_F.conjugate() * p_D_F); }
};

/// One relative-pose sample: both robots' frames in D, stamped with the time the measurement was
/// taken (the image's exposure time for the camera), not the time it arrived.
struct RelativePoseMeasurement {
  double stamp_s = 0.0;
  FramePose base;    ///< W in D
  FramePose target;  ///< T in D
};

}  // namespace cbfnav::frames
