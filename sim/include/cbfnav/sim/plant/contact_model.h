#pragma once

#include <array>
#include <optional>

#include <Eigen/Core>

#include "cbfnav/sim/plant/quadrotor_params.h"
#include "cbfnav/sim/plant/world.h"

namespace cbfnav::sim {

/// What a foot can touch.
enum class Surface { kNone, kGround, kBasePlatform, kTargetPlatform };

const char* ToString(Surface surface);

/// The first contact after a flight: where and how fast the drone arrived.
struct Touchdown {
  double t_s = 0.0;
  Surface surface = Surface::kNone;
  Eigen::Vector3d p_W_D = Eigen::Vector3d::Zero();  ///< body origin at touchdown, in W
  Eigen::Vector3d p_T_D = Eigen::Vector3d::Zero();  ///< and in T
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();    ///< velocity just before contact
  double vertical_speed_mps = 0.0;                  ///< v_W.z: downward speed (z-down) > 0
};

/// Resultant of the contact forces on the body.
struct ContactWrench {
  Eigen::Vector3d force_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_D = Eigen::Vector3d::Zero();  ///< about the body origin
};

/// The landing gear's four feet against the ground half-space and the two platform boxes.
///
/// Normal force per foot N = max(0, k delta - c delta_dot) along the outward normal of the face
/// of least penetration (the top face when landing, a side face when flying into a robot).
/// Tangential force: a spring from the foot to its stick point plus damping, limited to mu N;
/// after each step (Update) a foot whose spring would exceed mu N slides: its stick point is
/// dragged along. Within one RK4 step the stick points are held, so Wrench() is a smooth
/// function of the state there. Nothing tunnels: the ground is a half-space and the platforms
/// are boxes reaching the ground, far deeper than the 3 cm a foot sinks at 3 m/s.
class ContactModel {
 public:
  ContactModel(const LandingGearParams& gear, const World& world);

  /// Contact force and torque for a rigid-body state (position in W, R_W^D, velocity in W,
  /// body rate in D), with the stick points of the last Update().
  ContactWrench Wrench(const Eigen::Vector3d& p_W_D, const Eigen::Matrix3d& R_W_D,
                       const Eigen::Vector3d& v_W, const Eigen::Vector3d& omega_D) const;

  /// Advances the stick points and contact flags to the state reached at t_s, and records a
  /// touchdown when a foot touches after a step with no foot in contact. v_before_W is the
  /// velocity at the start of the step (the arrival speed, before the contact acted).
  void Update(double t_s, const Eigen::Vector3d& p_W_D, const Eigen::Matrix3d& R_W_D,
              const Eigen::Vector3d& v_before_W);

  /// Forgets contacts, stick points and touchdowns. A drone starting with a foot on (or within
  /// 1 mm of) a surface is resting there, not touching down: its next touchdown comes only after
  /// a step without contact.
  void Reset(const Eigen::Vector3d& p_W_D, const Eigen::Matrix3d& R_W_D);

  int feet_in_contact() const;
  Surface foot_surface(int foot) const { return feet_[foot].surface; }
  const std::optional<Touchdown>& first_touchdown() const { return first_touchdown_; }
  const std::optional<Touchdown>& last_touchdown() const { return last_touchdown_; }
  int touchdown_count() const { return touchdown_count_; }

 private:
  struct Penetration {
    Surface surface = Surface::kNone;
    double depth_m = 0.0;
    Eigen::Vector3d normal_W = Eigen::Vector3d::Zero();  ///< outward, toward free space
  };
  struct FootState {
    Surface surface = Surface::kNone;
    bool has_stick_point = false;
    Eigen::Vector3d stick_point_W = Eigen::Vector3d::Zero();
  };

  Penetration Penetrate(const Eigen::Vector3d& foot_W) const;
  Penetration PenetrateBox(const Eigen::Vector3d& foot_S, const PlatformParams& platform,
                           double height_m, const Eigen::Matrix3d& R_W_S, Surface surface) const;

  /// True when every foot is certainly above every surface (most of a flight).
  bool GearAboveAllSurfaces(const Eigen::Vector3d& p_W_D) const {
    return p_W_D.z() + gear_reach_m_ <= highest_top_z_W_;
  }

  LandingGearParams gear_;
  const World* world_;
  double gear_reach_m_ = 0.0;     ///< the farthest foot from the body origin
  double highest_top_z_W_ = 0.0;  ///< the highest platform top (z-down: the smallest z)
  std::array<FootState, 4> feet_;
  bool was_in_contact_ = false;
  std::optional<Touchdown> first_touchdown_;
  std::optional<Touchdown> last_touchdown_;
  int touchdown_count_ = 0;
};

}  // namespace cbfnav::sim
