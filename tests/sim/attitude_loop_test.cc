// The attitude loop alone (a fixed hover force, so the desired rotation stays level) flying the
// simulated X500 through the mixer: sign and convergence of the SO(3) error from tilted starts.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "cbfnav/core/control/attitude_controller.h"
#include "cbfnav/core/control/quad_x_mixer.h"
#include "cbfnav/sim/plant/quadrotor_plant.h"

namespace cbfnav::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

/// Plant + attitude PID + mixer on the true state, asked to hold level at heading yaw_des.
class AttitudeLoop {
 public:
  AttitudeLoop(const core::AttitudeParams& gains, const Eigen::Quaterniond& q0)
      : plant_(QuadrotorParams{}, world_), controller_(gains) {
    PlantState s;
    s.p_W_D = {5.0, 5.0, -50.0};  // high up: it may lose height while tilted
    s.q_W_D = q0;
    s.rotor_speed_radps.setConstant(plant_.HoverRotorSpeed_radps());
    plant_.Reset(s);
  }

  const core::AttitudeCommand& Step(double yaw_des_rad = 0.0) {
    core::AttitudeInput in;
    in.q_i_D = plant_.state().q_W_D;
    in.omega_D = plant_.state().omega_D;
    in.tau_p_i = {0.0, 0.0, -2.0 * 9.81};  // hold the weight, level
    in.yaw_des_rad = yaw_des_rad;
    in.dt_s = plant_.dt_s();
    command_ = controller_.Step(in);
    plant_.Step(mixer_.Mix(command_.thrust_N, command_.torque_D).speed_radps,
                Eigen::Vector3d::Zero());
    return command_;
  }

  /// Steps to t_end_s; returns the last time |e_R| was above `threshold` (the settling time)
  /// and the largest |e_R| seen.
  double SettlingTime(double t_end_s, double threshold, double* largest = nullptr) {
    double settled_at = 0.0;
    while (plant_.time_s() < t_end_s - 1e-9) {
      const double e = Step().e_R.norm();
      if (e > threshold) settled_at = plant_.time_s();
      if (largest) *largest = std::max(*largest, e);
    }
    return settled_at;
  }

 private:
  World world_;
  QuadrotorPlant plant_;
  core::AttitudeController controller_;
  core::QuadXMixer mixer_;
  core::AttitudeCommand command_;
};

struct TiltCase {
  double angle_deg;
  Eigen::Vector3d axis;
};

class TiltedStart : public ::testing::TestWithParam<TiltCase> {};

TEST_P(TiltedStart, TunedLoopTurnsBackAndConverges) {
  const TiltCase& c = GetParam();
  const Eigen::Vector3d axis = c.axis.normalized();
  AttitudeLoop loop(core::AttitudeParams::Tuned(), Eigen::Quaterniond(Eigen::AngleAxisd(
                                                       c.angle_deg * kDeg, axis)));
  // GIVEN a start tilted by angle about axis, desired level:
  // THEN e_R = -sin(angle) axis... of R_des^T R = Rot(angle, axis): e_R = +sin(angle) axis, and
  // the first torque points against the tilt.
  const core::AttitudeCommand& first = loop.Step();
  EXPECT_NEAR(first.e_R.dot(axis), std::sin(c.angle_deg * kDeg), 1e-9);
  EXPECT_LT(first.torque_D.dot(axis), 0.0);
  // AND the error never grows above the start and settles below 1% of it within 0.6 s: a
  // bandwidth of 15 rad/s at damping 0.7 decays as exp(-10.5 t), 1% at 0.44 s; the largest
  // tilts saturate the torque at first.
  double largest = 0.0;
  const double e0 = std::sin(c.angle_deg * kDeg);
  EXPECT_LT(loop.SettlingTime(2.0, 0.01 * e0, &largest), 0.6);
  EXPECT_LE(largest, e0 + 1e-9);
}

INSTANTIATE_TEST_SUITE_P(
    UpTo60Degrees, TiltedStart,
    ::testing::Values(TiltCase{15, {1, 0, 0}}, TiltCase{30, {0, 1, 0}}, TiltCase{45, {1, 1, 0}},
                      TiltCase{60, {1, 0, 0}}, TiltCase{60, {0, -1, 0}},
                      TiltCase{60, {-1, 1, 0}}));

TEST(AttitudeLoop, TurnsToTheDesiredHeading) {
  // Level but 90 degrees off the desired heading: yaw is the slow axis (5 rad/s).
  AttitudeLoop loop(core::AttitudeParams::Tuned(),
                    Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 2,
                                                         Eigen::Vector3d::UnitZ())));
  EXPECT_LT(loop.Step().torque_D.z(), 0.0);  // turns back toward psi = 0
  // The rotors' yaw authority (about 0.23 N m at hover) limits it to ~5.8 rad/s^2: a quarter
  // turn takes about 1 s even bang-bang.
  EXPECT_LT(loop.SettlingTime(4.0, 0.01), 2.5);
}

TEST(AttitudeLoop, PaperGainsConvergeAnOrderOfMagnitudeSlower) {
  // K_p = 0.1 N m/rad on J = 0.0217 kg m^2: sqrt(0.1 / 0.0217) = 2.1 rad/s at damping 0.32
  // (K_d = 0.03), decaying as exp(-0.69 t), 1% after 6.7 s; K_i = 0.01 adds a pole near
  // -K_i / K_p = -0.1 1/s that drags the tail out further (about 12 s measured).
  AttitudeLoop loop(core::AttitudeParams::Paper(),
                    Eigen::Quaterniond(Eigen::AngleAxisd(30 * kDeg, Eigen::Vector3d::UnitX())));
  const double settled = loop.SettlingTime(15.0, 0.01 * 0.5);
  EXPECT_GT(settled, 4.0);
  EXPECT_LT(settled, 20.0);
}

}  // namespace
}  // namespace cbfnav::sim
