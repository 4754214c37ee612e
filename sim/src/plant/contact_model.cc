#include "cbfnav/sim/plant/contact_model.h"

#include <algorithm>
#include <cmath>

namespace cbfnav::sim {

const char* ToString(Surface surface) {
  switch (surface) {
    case Surface::kNone: return "none";
    case Surface::kGround: return "ground";
    case Surface::kBasePlatform: return "base_platform";
    case Surface::kTargetPlatform: return "target_platform";
  }
  return "?";
}

ContactModel::ContactModel(const LandingGearParams& gear, const World& world)
    : gear_(gear), world_(&world) {
  for (const Eigen::Vector3d& foot : gear_.feet_D) gear_reach_m_ = std::max(gear_reach_m_, foot.norm());
  highest_top_z_W_ = std::min(0.0, world.p_W_T().z());
  Reset(Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity());
}

void ContactModel::Reset(const Eigen::Vector3d& p_W_D, const Eigen::Matrix3d& R_W_D) {
  feet_ = {};
  was_in_contact_ = false;
  for (const Eigen::Vector3d& foot_D : gear_.feet_D) {
    const Eigen::Vector3d lowered_W = p_W_D + R_W_D * foot_D + Eigen::Vector3d(0.0, 0.0, 1e-3);
    was_in_contact_ = was_in_contact_ || Penetrate(lowered_W).surface != Surface::kNone;
  }
  first_touchdown_.reset();
  last_touchdown_.reset();
  touchdown_count_ = 0;
}

int ContactModel::feet_in_contact() const {
  int n = 0;
  for (const FootState& foot : feet_) n += foot.surface != Surface::kNone;
  return n;
}

ContactModel::Penetration ContactModel::PenetrateBox(const Eigen::Vector3d& foot_S,
                                                     const PlatformParams& platform,
                                                     double height_m, const Eigen::Matrix3d& R_W_S,
                                                     Surface surface) const {
  const double dx = foot_S.x() - platform.center_xy_m.x();
  const double dy = foot_S.y() - platform.center_xy_m.y();
  const double hx = 0.5 * platform.size_xy_m.x();
  const double hy = 0.5 * platform.size_xy_m.y();
  const double z = foot_S.z();  // depth below the top face (z-down)
  Penetration pen;
  if (std::abs(dx) >= hx || std::abs(dy) >= hy || z <= 0.0 || z >= height_m) return pen;
  // The face of least penetration: the top when landing, a side when flying into the robot.
  pen.surface = surface;
  pen.depth_m = z;
  Eigen::Vector3d normal_S(0.0, 0.0, -1.0);
  const double faces[4] = {hx - dx, hx + dx, hy - dy, hy + dy};
  const Eigen::Vector3d normals[4] = {Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitX(),
                                      Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitY()};
  for (int i = 0; i < 4; ++i) {
    if (faces[i] < pen.depth_m) {
      pen.depth_m = faces[i];
      normal_S = normals[i];
    }
  }
  pen.normal_W = R_W_S * normal_S;
  return pen;
}

ContactModel::Penetration ContactModel::Penetrate(const Eigen::Vector3d& foot_W) const {
  const WorldParams& w = world_->params();
  // Everything lies between the highest top face and the ground.
  if (foot_W.z() <= highest_top_z_W_) return {};
  if (Penetration pen = PenetrateBox(world_->ToTarget(foot_W), w.target_platform,
                                     w.ground_depth_m - w.p_W_T_m.z(), world_->R_W_T(),
                                     Surface::kTargetPlatform);
      pen.surface != Surface::kNone) {
    return pen;
  }
  if (Penetration pen = PenetrateBox(foot_W, w.base_platform, w.ground_depth_m,
                                     Eigen::Matrix3d::Identity(), Surface::kBasePlatform);
      pen.surface != Surface::kNone) {
    return pen;
  }
  Penetration pen;
  if (foot_W.z() > w.ground_depth_m) {
    pen.surface = Surface::kGround;
    pen.depth_m = foot_W.z() - w.ground_depth_m;
    pen.normal_W = -Eigen::Vector3d::UnitZ();
  }
  return pen;
}

ContactWrench ContactModel::Wrench(const Eigen::Vector3d& p_W_D, const Eigen::Matrix3d& R_W_D,
                                   const Eigen::Vector3d& v_W,
                                   const Eigen::Vector3d& omega_D) const {
  ContactWrench out;
  if (GearAboveAllSurfaces(p_W_D)) return out;
  Eigen::Vector3d torque_W = Eigen::Vector3d::Zero();
  const Eigen::Vector3d omega_W = R_W_D * omega_D;
  for (int j = 0; j < 4; ++j) {
    const Eigen::Vector3d r_W = R_W_D * gear_.feet_D[j];
    const Eigen::Vector3d foot_W = p_W_D + r_W;
    const Penetration pen = Penetrate(foot_W);
    if (pen.surface == Surface::kNone) continue;
    const Eigen::Vector3d& n = pen.normal_W;
    const Eigen::Vector3d v_foot = v_W + omega_W.cross(r_W);
    const double v_n = v_foot.dot(n);  // < 0 while sinking in
    const double normal = gear_.stiffness_N_per_m * pen.depth_m - gear_.damping_Ns_per_m * v_n;
    if (normal <= 0.0) continue;  // a contact pushes, never pulls
    Eigen::Vector3d tangential = -gear_.tangential_damping_Ns_per_m * (v_foot - v_n * n);
    const FootState& foot = feet_[j];
    if (foot.has_stick_point && foot.surface == pen.surface) {
      const Eigen::Vector3d d = foot_W - foot.stick_point_W;
      tangential -= gear_.tangential_stiffness_N_per_m * (d - d.dot(n) * n);
    }
    const double max_tangential = gear_.friction_coefficient * normal;
    if (const double t = tangential.norm(); t > max_tangential) {
      tangential *= max_tangential / t;
    }
    const Eigen::Vector3d force = normal * n + tangential;
    out.force_W += force;
    torque_W += r_W.cross(force);
  }
  out.torque_D = R_W_D.transpose() * torque_W;
  return out;
}

void ContactModel::Update(double t_s, const Eigen::Vector3d& p_W_D, const Eigen::Matrix3d& R_W_D,
                          const Eigen::Vector3d& v_before_W) {
  Surface touched = Surface::kNone;
  const bool clear = GearAboveAllSurfaces(p_W_D);
  if (clear) feet_ = {};
  for (int j = 0; j < 4 && !clear; ++j) {
    const Eigen::Vector3d foot_W = p_W_D + R_W_D * gear_.feet_D[j];
    const Penetration pen = Penetrate(foot_W);
    FootState& foot = feet_[j];
    if (pen.surface == Surface::kNone) {
      foot = {};
      continue;
    }
    if (touched == Surface::kNone) touched = pen.surface;
    if (!foot.has_stick_point || foot.surface != pen.surface) {
      foot.surface = pen.surface;
      foot.has_stick_point = true;
      foot.stick_point_W = foot_W;
      continue;
    }
    // Slip: drag the stick point along until the spring holds exactly mu N.
    const Eigen::Vector3d& n = pen.normal_W;
    const Eigen::Vector3d d = foot_W - foot.stick_point_W;
    const Eigen::Vector3d d_t = d - d.dot(n) * n;
    const double max_stretch = gear_.friction_coefficient * gear_.stiffness_N_per_m *
                               pen.depth_m / gear_.tangential_stiffness_N_per_m;
    if (const double stretch = d_t.norm(); stretch > max_stretch) {
      foot.stick_point_W += d_t * (1.0 - max_stretch / stretch);
    }
  }
  const bool in_contact = touched != Surface::kNone;
  if (in_contact && !was_in_contact_) {
    Touchdown td;
    td.t_s = t_s;
    td.surface = touched;
    td.p_W_D = p_W_D;
    td.p_T_D = world_->ToTarget(p_W_D);
    td.v_W = v_before_W;
    td.vertical_speed_mps = v_before_W.z();
    if (!first_touchdown_) first_touchdown_ = td;
    last_touchdown_ = td;
    ++touchdown_count_;
  }
  was_in_contact_ = in_contact;
}

}  // namespace cbfnav::sim
