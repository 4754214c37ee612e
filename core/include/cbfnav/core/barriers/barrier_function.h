#pragma once

#include <array>
#include <string_view>

#include <Eigen/Core>

namespace cbfnav::core {

struct DescendingCbfParams;  // descending_cbf.h

/// A barrier's value and gradient at one point of its argument p.
struct BarrierEvaluation {
  double h = 0.0;                                    ///< > 0 safe, 0 on the boundary
  Eigen::Vector3d dh_dp = Eigen::Vector3d::Zero();   ///< gradient with respect to p
};

/// What a barrier of the camera's view needs beyond its argument p, which is given in the
/// mission's velocity frame B (the smoothed body frame Dbar while ascending). The defaults make
/// the camera's axes B's and F's axes B's, with no rotation: what the paper assumes.
struct BarrierContext {
  /// The argument frame F's axes seen from B (R_B^F): places points fixed in F, e.g. a layout's
  /// corners, around the argument p = p_B^F.
  Eigen::Matrix3d R_B_F = Eigen::Matrix3d::Identity();
  /// The body's (and the camera's: camera axes are body axes) actual attitude seen from B, R_D^B.
  Eigen::Matrix3d R_D_B = Eigen::Matrix3d::Identity();
  /// The measured body rate in D, rad/s: the camera turns, and what it sees moves by -omega x p.
  Eigen::Vector3d omega_D = Eigen::Vector3d::Zero();
};

/// One condition of a barrier: h_i' = dh_dp . p' + drift, with p' = s u the argument's
/// kinematics and drift the part of h_i' that does not depend on u (the camera's rotation).
struct BarrierRow {
  double h = 0.0;
  Eigen::Vector3d dh_dp = Eigen::Vector3d::Zero();
  double drift = 0.0;
  /// What a robust margin of 1 rad of attitude is in h_i's units (FilterRequest::h_margin is an
  /// angle): 1 for an angular barrier, the point's range in m for a metric one.
  double margin_scale = 1.0;
  /// dh_i / dphi: how h_i changes when the body (and the camera with it) turns by a small
  /// rotation vector phi given in B's axes. Zero for a barrier the camera's attitude does not
  /// move; what lets the mission predict the tilt a command causes (tilt_prediction.h).
  Eigen::Vector3d dh_dtilt = Eigen::Vector3d::Zero();
};

/// The most rows one barrier gives (four image edges for each of four layout corners).
inline constexpr int kMaxBarrierRows = 16;

/// A barrier's rows, in fixed storage (no allocation in a control step).
struct BarrierRows {
  std::array<BarrierRow, kMaxBarrierRows> rows{};
  int size = 0;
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

  /// How many rows EvaluateRows gives: 1 for a barrier of one condition (the default).
  virtual int num_rows() const { return 1; }

  /// Every condition of the barrier at p in `context`, into rows->rows[0 .. num_rows()). The
  /// default is Evaluate(p) as one row, without drift: the context is the paper's. A barrier of
  /// several rows is safe while every row is >= 0; Evaluate() then gives the smallest.
  virtual void EvaluateRows(const Eigen::Vector3d& p, const BarrierContext& /*context*/,
                            BarrierRows* rows) const {
    const BarrierEvaluation eval = Evaluate(p);
    rows->rows[0] = {eval.h, eval.dh_dp, 0.0, 1.0};
    rows->size = 1;
  }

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
