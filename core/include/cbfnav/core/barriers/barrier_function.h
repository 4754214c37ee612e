#pragma once

#include <string_view>

#include <Eigen/Core>

namespace cbfnav::core {

struct DescendingCbfParams;  // descending_cbf.h

/// A barrier's value and gradient at one point of its argument p.
struct BarrierEvaluation {
  double h = 0.0;                                    ///< > 0 safe, 0 on the boundary
  Eigen::Vector3d dh_dp = Eigen::Vector3d::Zero();   ///< gradient with respect to p
};

/// A control barrier function h(p) of a 3-D position-like argument p, for the kinematics
/// p' = s u of the filtered velocity u (eq. as_pos_kin / de_pos_kin), s = kinematics_sign().
///
/// The argument and its frame are the barrier's to document: the visual-locking CBF takes the
/// base seen from the drone (p_D^W, which moves opposite to the drone: s = -1), the descending CBF
/// the drone in the target frame (p_T, s = +1). Implementations must not allocate and should not
/// throw; the safety filter treats an exception or a non-finite value as invalid input.
class BarrierFunction {
 public:
  virtual ~BarrierFunction() = default;

  /// A short name for logs ("visual_locking", "descending", ...).
  virtual std::string_view name() const = 0;

  /// h and dh/dp at p.
  virtual BarrierEvaluation Evaluate(const Eigen::Vector3d& p) const = 0;

  /// s in p' = s u: +1 when p is the drone's own position in a fixed frame, -1 when p is a fixed
  /// frame's origin seen from the drone.
  virtual double kinematics_sign() const { return 1.0; }

  /// The mission's switching rule (eq. K1_K2) hands the barrier of the descending phases the
  /// funnel's K1, K2 and K3 at every switch into approaching or landing, and K3 = the focus
  /// altitude at reset. A barrier without such gains keeps its shape: the default ignores them.
  /// Must not allocate; the gains are always finite and >= 0.
  virtual void SetSwitchingParams(const DescendingCbfParams& /*params*/) {}
};

}  // namespace cbfnav::core
