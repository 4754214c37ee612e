// The tilt a command causes (tilt_prediction.h, docs/rect_fov.md): the turn per change of
// command by hand, the turn still to come from the last force, each rect_fov row's gradient
// against a turned camera, and the predicted row against the rows evaluated at the attitude
// the new force asks for.
#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Geometry>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cbfnav/core/barriers/rect_fov_cbf.h"
#include "cbfnav/core/mission/tilt_prediction.h"

namespace cbfnav::core {
namespace {

constexpr double kG = 9.81;
const Eigen::Vector3d kGain(12.0, 12.0, 20.0);  // the tuned tracker's K_v, N s/m

// Hovering level, 2 kg: the force is straight up (z-down: -z), 19.62 N.
Eigen::Vector3d HoverForce() { return Eigen::Vector3d(0.0, 0.0, -2.0 * kG); }

// The smallest rotation (as a matrix) that turns unit vector a onto unit vector b.
Eigen::Matrix3d TurnOnto(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return Eigen::Quaterniond::FromTwoVectors(a, b).toRotationMatrix();
}

TEST(TiltPrediction, AForwardCommandPitchesTheNoseDownByKvDuOverThrust) {
  // Level, hovering: +0.1 m/s along x asks 1.2 N forward, so the body's z axis turns to
  // (-1.2, 0, 19.62)/|.|: a rotation of -1.2 / 19.62 = -0.0612 rad about y (nose down).
  const TiltResponse r = PredictTiltResponse(Eigen::Vector3d::UnitZ(), HoverForce(),
                                             Eigen::Vector3d::Zero(), kGain);
  ASSERT_TRUE(r.valid);
  EXPECT_NEAR(r.psi.norm(), 0.0, 1e-12);  // hovering: nothing still to come
  const Eigen::Vector3d phi = r.dphi_du * Eigen::Vector3d(0.1, 0.0, 0.0);
  EXPECT_NEAR(phi.x(), 0.0, 1e-12);
  EXPECT_NEAR(phi.y(), -1.2 / (2.0 * kG), 1e-12);
  EXPECT_NEAR(phi.z(), 0.0, 1e-12);
  // Sideways to the right (+y): roll right, +1.2 / 19.62 about x; a climb does not tilt.
  EXPECT_NEAR((r.dphi_du * Eigen::Vector3d(0.0, 0.1, 0.0)).x(), 1.2 / (2.0 * kG), 1e-12);
  EXPECT_NEAR((r.dphi_du * Eigen::Vector3d(0.0, 0.0, -0.1)).norm(), 0.0, 1e-12);
}

TEST(TiltPrediction, TheTurnStillToComeTakesTheBodyToTheLastForcesSetpoint) {
  // Level, but the last force already leans 1.2 N forward: the attitude loop has still to
  // pitch the nose down by atan(1.2 / 19.62).
  const TiltResponse r = PredictTiltResponse(Eigen::Vector3d::UnitZ(),
                                             Eigen::Vector3d(1.2, 0.0, -2.0 * kG),
                                             Eigen::Vector3d(0.3, 0.0, 0.0), kGain);
  ASSERT_TRUE(r.valid);
  EXPECT_NEAR(r.psi.y(), -std::sin(std::atan(1.2 / (2.0 * kG))), 1e-12);
  EXPECT_NEAR(r.psi.x(), 0.0, 1e-12);
  EXPECT_EQ(r.u_prev, Eigen::Vector3d(0.3, 0.0, 0.0));
}

TEST(TiltPrediction, NoForceOrANonFiniteInputGivesNoPrediction) {
  EXPECT_FALSE(PredictTiltResponse(Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero(),
                                   Eigen::Vector3d::Zero(), kGain)
                   .valid);
  EXPECT_FALSE(PredictTiltResponse(Eigen::Vector3d::UnitZ(), HoverForce(),
                                   Eigen::Vector3d(std::nan(""), 0.0, 0.0), kGain)
                   .valid);
}

TEST(TiltPrediction, ParamsOutOfRangeAreNamed) {
  TiltPredictionParams p;
  EXPECT_EQ(p.Validate(), "");
  p.margin_rad = 0.6;
  EXPECT_THAT(p.Validate(), ::testing::HasSubstr("margin_rad = 0.6"));
}

// The default camera's rect_fov over a 0.13 m marker, the body 1.7 m above it and 0.9 m short.
RectFovCbf MarkerCamera() {
  RectFovCbfParams p;
  p.p_D_C = Eigen::Vector3d(-0.1, 0.0, 0.1);
  p.x_min_m = -0.135;
  p.x_max_m = -0.005;
  p.y_min_m = -0.125;
  p.y_max_m = 0.005;
  return RectFovCbf(p);
}

TEST(TiltPrediction, EachRowsTiltGradientIsItsChangeUnderASmallTurn) {
  const RectFovCbf fov = MarkerCamera();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-0.3, 0.3);
  for (int trial = 0; trial < 100; ++trial) {
    BarrierContext context;
    context.R_D_B = (Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitX()) *
                     Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(3.0 * angle(rng), Eigen::Vector3d::UnitZ()))
                        .toRotationMatrix();
    const Eigen::Vector3d p_B(0.9 + angle(rng), angle(rng), 1.7);
    BarrierRows rows;
    fov.EvaluateRows(p_B, context, &rows);
    const Eigen::Vector3d phi = 1e-6 * Eigen::Vector3d(angle(rng), angle(rng), angle(rng));
    // Turning the body by phi in B: its axes in B become Rot(phi) R_B^D.
    BarrierContext turned = context;
    turned.R_D_B = context.R_D_B * Eigen::AngleAxisd(phi.norm(), phi.normalized())
                                       .toRotationMatrix()
                                       .transpose();
    BarrierRows turned_rows;
    fov.EvaluateRows(p_B, turned, &turned_rows);
    for (int i = 0; i < rows.size; ++i) {
      EXPECT_NEAR(turned_rows.rows[i].h - rows.rows[i].h, rows.rows[i].dh_dtilt.dot(phi), 1e-11)
          << "trial " << trial << " row " << i;
    }
  }
}

TEST(TiltPrediction, ThePredictedRowIsTheRowAtTheAttitudeTheNewForceAsksFor) {
  // Hovering level (the heading 30 degrees off B's x), the last command 0.05 m/s forward; for
  // new commands the drone settles with its z axis along -tau(u) / |tau(u)|, tau(u) = tau_prev +
  // K_v (u - u_prev). The predicted row's value matches the row evaluated there, to first order
  // in the turn (1.2 degrees at most here: within 1 mm at 2 m; a wrong sign is off by 4 cm).
  const RectFovCbf fov = MarkerCamera();
  BarrierContext context;
  context.R_D_B = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d z_D = context.R_D_B.row(2).transpose();
  const Eigen::Vector3d u_prev(0.05, 0.0, 0.0);
  const TiltResponse response = PredictTiltResponse(z_D, HoverForce(), u_prev, kGain);
  ASSERT_TRUE(response.valid);
  const Eigen::Vector3d p_B(0.9, 0.1, 1.7);
  BarrierRows rows;
  fov.EvaluateRows(p_B, context, &rows);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> change(-0.02, 0.02);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d u = u_prev + Eigen::Vector3d(change(rng), change(rng), change(rng));
    const Eigen::Vector3d tau = HoverForce() + kGain.cwiseProduct(u - u_prev);
    BarrierContext settled = context;
    // R_B^D' = Turn(z_D -> z_sp) R_B^D, so R_D^B' = R_D^B Turn^T.
    settled.R_D_B = context.R_D_B * TurnOnto(z_D, -tau.normalized()).transpose();
    BarrierRows settled_rows;
    fov.EvaluateRows(p_B, settled, &settled_rows);
    for (int i = 0; i < rows.size; ++i) {
      const CbfRow row = TiltPredictedRow(rows.rows[i], response, 0.0);
      EXPECT_NEAR(row.row.dot(u) - row.bound, settled_rows.rows[i].h, 1e-3)
          << "trial " << trial << " row " << i;
    }
  }
  // The margin raises the bound by margin times the row's margin_scale (the corner's range).
  const CbfRow without = TiltPredictedRow(rows.rows[0], response, 0.0);
  const CbfRow with = TiltPredictedRow(rows.rows[0], response, 0.05);
  EXPECT_NEAR(with.bound - without.bound, 0.05 * rows.rows[0].margin_scale, 1e-12);
}

}  // namespace
}  // namespace cbfnav::core
