// The rectangular field-of-view CBF (docs/rect_fov.md): hand-checkable values and gradients per
// image edge, the edges themselves at h = 0, the camera's tilt and heading, the sign of the
// rotation term against a rotated camera, finite differences, and every backend solving the
// filter's sixteen rows with the robust margin.
#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Geometry>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cbfnav/core/barriers/barrier_registry.h"
#include "cbfnav/core/barriers/rect_fov_cbf.h"
#include "cbfnav/core/filters/cbf_qp_filter.h"
#include "cbfnav/solvers/qp_solver_registry.h"

namespace cbfnav::core {
namespace {

using ::testing::HasSubstr;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// Rows 4 k + e: corner k, edge e (+x, -x, +y, -y).
enum Edge { kPlusX = 0, kMinusX = 1, kPlusY = 2, kMinusY = 3 };

// The camera at the body's origin, one protected point at F's origin, half-angles a and b and
// no margin unless given: every number below can be checked on paper.
RectFovCbf PointCamera(double a_rad, double b_rad, double margin_rad = 0.0) {
  RectFovCbfParams p;
  p.p_D_C.setZero();
  p.half_angle_x_rad = a_rad;
  p.half_angle_y_rad = b_rad;
  p.angle_margin_rad = margin_rad;
  p.x_min_m = p.x_max_m = p.y_min_m = p.y_max_m = 0.0;
  return RectFovCbf(p);
}

BarrierRows RowsAt(const BarrierFunction& barrier, const Eigen::Vector3d& p,
                   const BarrierContext& context = {}) {
  BarrierRows rows;
  barrier.EvaluateRows(p, context, &rows);
  return rows;
}

Eigen::Matrix3d Pitch(double theta_rad) {
  return Eigen::AngleAxisd(theta_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
}

TEST(RectFovCbf, EachEdgeIsTheHandComputedDistanceInsideItsPlane) {
  // 45 degrees each way: the edges' planes are x = +-z and y = +-z, their unit normals
  // (-1, 0, 1)/sqrt2, (1, 0, 1)/sqrt2, (0, -1, 1)/sqrt2, (0, 1, 1)/sqrt2.
  const RectFovCbf fov = PointCamera(kPi / 4.0, kPi / 4.0);
  ASSERT_EQ(fov.num_rows(), 16);
  const Eigen::Vector3d p(0.5, 0.2, 2.0);
  const BarrierRows rows = RowsAt(fov, p);
  ASSERT_EQ(rows.size, 16);
  const double r2 = std::sqrt(2.0);
  EXPECT_NEAR(rows.rows[kPlusX].h, (2.0 - 0.5) / r2, 1e-12);
  EXPECT_NEAR(rows.rows[kMinusX].h, (2.0 + 0.5) / r2, 1e-12);
  EXPECT_NEAR(rows.rows[kPlusY].h, (2.0 - 0.2) / r2, 1e-12);
  EXPECT_NEAR(rows.rows[kMinusY].h, (2.0 + 0.2) / r2, 1e-12);
  EXPECT_TRUE(rows.rows[kPlusX].dh_dp.isApprox(Eigen::Vector3d(-1, 0, 1) / r2, 1e-12));
  EXPECT_TRUE(rows.rows[kMinusX].dh_dp.isApprox(Eigen::Vector3d(1, 0, 1) / r2, 1e-12));
  EXPECT_TRUE(rows.rows[kPlusY].dh_dp.isApprox(Eigen::Vector3d(0, -1, 1) / r2, 1e-12));
  EXPECT_TRUE(rows.rows[kMinusY].dh_dp.isApprox(Eigen::Vector3d(0, 1, 1) / r2, 1e-12));
  for (int i = 0; i < rows.size; ++i) {
    EXPECT_EQ(rows.rows[i].drift, 0.0) << "row " << i;  // no rotation
    EXPECT_NEAR(rows.rows[i].margin_scale, p.norm(), 1e-12) << "row " << i;
  }
  // Evaluate() is the smallest row: the +x edge, the nearest.
  EXPECT_NEAR(fov.Evaluate(p).h, 1.5 / r2, 1e-12);
  EXPECT_TRUE(fov.Evaluate(p).dh_dp.isApprox(rows.rows[kPlusX].dh_dp));
  EXPECT_EQ(fov.kinematics_sign(), -1.0);
}

TEST(RectFovCbf, APointOnEachEdgeIsOnItsBoundaryAndInsideTheOthers) {
  // 30 and 40 degrees less a 5 degree margin: the edges at x = +-z tan 25, y = +-z tan 35.
  const RectFovCbf fov = PointCamera(30.0 * kDeg, 40.0 * kDeg, 5.0 * kDeg);
  const double z = 1.7;
  const double xe = z * std::tan(25.0 * kDeg);
  const double ye = z * std::tan(35.0 * kDeg);
  const Eigen::Vector3d on_edge[4] = {{xe, 0.0, z}, {-xe, 0.0, z}, {0.0, ye, z}, {0.0, -ye, z}};
  for (int e = 0; e < 4; ++e) {
    const BarrierRows rows = RowsAt(fov, on_edge[e]);
    for (int other = 0; other < 4; ++other) {
      if (other == e) {
        EXPECT_NEAR(rows.rows[other].h, 0.0, 1e-12) << "edge " << e;
      } else {
        EXPECT_GT(rows.rows[other].h, 0.1) << "edge " << e << ", row " << other;
      }
    }
    // A centimetre further out is outside.
    const Eigen::Vector3d out = on_edge[e] + 0.01 * Eigen::Vector3d(on_edge[e].x(), on_edge[e].y(),
                                                                      0.0).normalized();
    EXPECT_LT(fov.Evaluate(out).h, 0.0) << "edge " << e;
  }
  // A point behind the camera is out, whatever its direction.
  EXPECT_LT(fov.Evaluate({0.0, 0.0, -1.0}).h, 0.0);
}

TEST(RectFovCbf, TheCornersOfTheRectangleEachGetFourRows) {
  RectFovCbfParams p;
  p.p_D_C.setZero();
  p.half_angle_x_rad = p.half_angle_y_rad = kPi / 4.0;
  p.angle_margin_rad = 0.0;
  p.x_min_m = -0.3;
  p.x_max_m = 0.1;
  p.y_min_m = -0.2;
  p.y_max_m = 0.25;
  const RectFovCbf fov(p);
  // F's origin 1 m below the camera: corner k is at (x_k, y_k, 1). The +x edge binds on the
  // corners with x_max (1 and 3): (1 - 0.1)/sqrt2; the -y edge on those with y_min (0, 1).
  const BarrierRows rows = RowsAt(fov, {0.0, 0.0, 1.0});
  const double r2 = std::sqrt(2.0);
  EXPECT_NEAR(rows.rows[4 * 0 + kMinusX].h, (1.0 - 0.3) / r2, 1e-12);
  EXPECT_NEAR(rows.rows[4 * 1 + kPlusX].h, (1.0 - 0.1) / r2, 1e-12);
  EXPECT_NEAR(rows.rows[4 * 2 + kPlusY].h, (1.0 - 0.25) / r2, 1e-12);
  EXPECT_NEAR(rows.rows[4 * 1 + kMinusY].h, (1.0 - 0.2) / r2, 1e-12);
  EXPECT_NEAR(rows.rows[4 * 3 + kMinusX].h, (1.0 + 0.1) / r2, 1e-12);
  EXPECT_NEAR(rows.rows[4 * 3 + kPlusY].h, (1.0 - 0.25) / r2, 1e-12);
  // The smallest: the -x edge of the corners at x_min.
  EXPECT_NEAR(fov.Evaluate({0.0, 0.0, 1.0}).h, 0.7 / r2, 1e-12);
  // F turned by 90 degrees about z (R_B^F): F's x is B's y, so corner (x_min, y_min) =
  // (-0.3, -0.2) in F is at (0.2, -0.3) in B.
  BarrierContext turned;
  turned.R_B_F = Eigen::AngleAxisd(kPi / 2.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const BarrierRows seen = RowsAt(fov, {0.0, 0.0, 1.0}, turned);
  EXPECT_NEAR(seen.rows[4 * 0 + kPlusX].h, (1.0 - 0.2) / r2, 1e-12);
  EXPECT_NEAR(seen.rows[4 * 0 + kMinusY].h, (1.0 - 0.3) / r2, 1e-12);
}

TEST(RectFovCbf, ATiltedCameraSeesThePointBelowMoveTowardAnEdge) {
  // The body pitched nose-up by theta against B (R_B^D = R_y(theta)): its camera's axis leans
  // forward, and the point straight below B appears aft, at (-2 sin theta, 0, 2 cos theta) in
  // D. With a 30 degree half-angle it is on the aft (-x) edge at theta = 30 degrees.
  const RectFovCbf fov = PointCamera(30.0 * kDeg, 40.0 * kDeg);
  BarrierContext tilted;
  tilted.R_D_B = Pitch(30.0 * kDeg).transpose();
  const Eigen::Vector3d p_B(0.0, 0.0, 2.0);
  const BarrierRows rows = RowsAt(fov, p_B, tilted);
  EXPECT_NEAR(rows.rows[kMinusX].h, 0.0, 1e-12);
  EXPECT_NEAR(rows.rows[kPlusX].h, 2.0 * std::sin(60.0 * kDeg), 1e-12);  // the plane 60 deg off
  // Half the tilt: halfway; none: the level camera's value.
  tilted.R_D_B = Pitch(15.0 * kDeg).transpose();
  EXPECT_NEAR(RowsAt(fov, p_B, tilted).rows[kMinusX].h, 2.0 * std::sin(15.0 * kDeg), 1e-12);
  EXPECT_NEAR(RowsAt(fov, p_B).rows[kMinusX].h, 2.0 * std::sin(30.0 * kDeg), 1e-12);
  // The gradient in B is the edge's normal turned into B: R_B^D n.
  tilted.R_D_B = Pitch(30.0 * kDeg).transpose();
  const Eigen::Vector3d n_C = fov.normals_C()[kMinusX];
  EXPECT_TRUE(rows.rows[kMinusX].dh_dp.isApprox(Pitch(30.0 * kDeg) * n_C, 1e-12));
  // A heading turn (about z) leaves the point on the axis where it was.
  BarrierContext yawed;
  yawed.R_D_B = Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_NEAR(RowsAt(fov, p_B, yawed).rows[kMinusX].h, RowsAt(fov, p_B).rows[kMinusX].h, 1e-12);
}

TEST(RectFovCbf, TheRotationTermIsWhatTurningTheCameraDoesToEachRow) {
  // Pitching nose-up (omega about +y) leans the camera forward: the point below moves aft, away
  // from the +x edge (its h grows) and toward the -x edge. drift = -n . (omega x p_D).
  RectFovCbfParams params;
  params.p_D_C = {-0.1, 0.0, 0.1};
  params.x_min_m = params.x_max_m = params.y_min_m = params.y_max_m = 0.0;  // one point
  const RectFovCbf fov(params);
  BarrierContext turning;
  turning.omega_D = {0.0, 0.5, 0.0};
  const BarrierRows below = RowsAt(fov, {0.0, 0.0, 2.0}, turning);
  // -omega x p_D = -(0, 0.5, 0) x (0, 0, 2) = (-1, 0, 0): the point moves aft at 1 m/s.
  const double ta = std::tan(params.half_angle_x_rad - params.angle_margin_rad);
  EXPECT_NEAR(below.rows[kPlusX].drift, 1.0 / std::sqrt(1.0 + ta * ta), 1e-12);
  EXPECT_NEAR(below.rows[kMinusX].drift, -1.0 / std::sqrt(1.0 + ta * ta), 1e-12);
  EXPECT_NEAR(below.rows[kPlusY].drift, 0.0, 1e-12);  // a pitch moves nothing sideways

  // Every row, in a random attitude and rate: the drift is the rate of h while the camera
  // turns by R_D^N' = -[omega]x R_D^N and nothing else moves (p fixed).
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    BarrierContext c;
    c.R_B_F = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
    c.R_D_B = Eigen::AngleAxisd(0.3 * unit(rng), Eigen::Vector3d(unit(rng), unit(rng), 1.0)
                                                      .normalized()).toRotationMatrix();
    c.omega_D = Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    const Eigen::Vector3d p(unit(rng), unit(rng), 2.0 + unit(rng));
    const double dt = 1e-6;
    BarrierContext later = c;
    later.R_D_B = Eigen::AngleAxisd(-c.omega_D.norm() * dt, c.omega_D.normalized()) * c.R_D_B;
    BarrierContext earlier = c;
    earlier.R_D_B = Eigen::AngleAxisd(c.omega_D.norm() * dt, c.omega_D.normalized()) * c.R_D_B;
    const BarrierRows now = RowsAt(fov, p, c);
    const BarrierRows next = RowsAt(fov, p, later);
    const BarrierRows before = RowsAt(fov, p, earlier);
    for (int i = 0; i < now.size; ++i) {
      const double rate = (next.rows[i].h - before.rows[i].h) / (2.0 * dt);
      ASSERT_NEAR(now.rows[i].drift, rate, 1e-6) << "trial " << trial << ", row " << i;
    }
  }
}

TEST(RectFovCbf, GradientsMatchFiniteDifferencesInAnyAttitude) {
  const RectFovCbf fov{RectFovCbfParams{}};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 500; ++trial) {
    BarrierContext c;
    c.R_B_F = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
    c.R_D_B = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
    const Eigen::Vector3d p(2.0 * unit(rng), 2.0 * unit(rng), 3.0 * unit(rng));
    const BarrierRows rows = RowsAt(fov, p, c);
    const double step = 1e-6;
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector3d dp = Eigen::Vector3d::Zero();
      dp[j] = step;
      const BarrierRows plus = RowsAt(fov, p + dp, c);
      const BarrierRows minus = RowsAt(fov, p - dp, c);
      for (int i = 0; i < rows.size; ++i) {
        ASSERT_NEAR(rows.rows[i].dh_dp[j], (plus.rows[i].h - minus.rows[i].h) / (2.0 * step),
                    1e-7)
            << "trial " << trial << ", row " << i << ", axis " << j;
      }
    }
    for (int i = 0; i < rows.size; ++i) ASSERT_NEAR(rows.rows[i].dh_dp.norm(), 1.0, 1e-12);
  }
}

TEST(RectFovCbf, TheComparisonSwitchesDropTheAttitudeAndTheRate) {
  // true_attitude: 0 evaluates in B (the smoothed body frame, as the cone); body_rate: 0 drops
  // the rotation term.
  BarrierContext c;
  c.R_D_B = Pitch(20.0 * kDeg).transpose();
  c.omega_D = {0.3, -0.2, 0.1};
  const Eigen::Vector3d p(0.2, -0.1, 2.0);
  const auto level = MakeBarrier("rect_fov", {{"true_attitude", {0.0}}});
  const auto still = MakeBarrier("rect_fov", {{"body_rate", {0.0}}});
  const auto both = MakeBarrier("rect_fov");
  BarrierContext only_rate;
  only_rate.omega_D = c.omega_D;
  const BarrierRows level_rows = RowsAt(*level, p, c);
  const BarrierRows level_reference = RowsAt(*both, p, only_rate);
  const BarrierRows still_rows = RowsAt(*still, p, c);
  const BarrierRows both_rows = RowsAt(*both, p, c);
  for (int i = 0; i < 16; ++i) {
    EXPECT_NEAR(level_rows.rows[i].h, level_reference.rows[i].h, 1e-12) << "row " << i;
    EXPECT_NEAR(level_rows.rows[i].drift, level_reference.rows[i].drift, 1e-12) << "row " << i;
    EXPECT_EQ(still_rows.rows[i].drift, 0.0) << "row " << i;
    EXPECT_NEAR(still_rows.rows[i].h, both_rows.rows[i].h, 1e-12) << "row " << i;
  }
  EXPECT_GT(std::abs(both_rows.rows[0].h - level_rows.rows[0].h), 0.1);  // the tilt counts
}

TEST(RectFovCbf, TheRegistryMakesItAndNamesEveryBadParameter) {
  const auto made = MakeBarrier("rect_fov", {{"x_min_m", {-0.5}}, {"angle_margin_rad", {0.0}}});
  EXPECT_EQ(made->name(), "rect_fov");
  EXPECT_EQ(made->num_rows(), 16);
  EXPECT_EQ(static_cast<const RectFovCbf&>(*made).params().x_min_m, -0.5);
  const auto message = [](const config::ParameterMap& params) {
    try {
      MakeBarrier("rect_fov", params);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message({{"half_angle_x_rad", {1.6}}}), HasSubstr("'half_angle_x_rad' = 1.6"));
  EXPECT_THAT(message({{"x_min_m", {0.5}}}), HasSubstr("x_min_m = 0.5 must be finite and <="));
  EXPECT_THAT(message({{"angle_margin_rad", {0.7}}}), HasSubstr("angle_margin_rad = 0.7"));
  EXPECT_THAT(message({{"corners", {0.7}}}), HasSubstr("unknown parameter 'corners'"));
}

// The filter's QP with the sixteen rows, on every backend.
class RectFovFilter : public ::testing::TestWithParam<std::string> {
 protected:
  CbfQpFilter filter_{solvers::MakeQpSolver(GetParam())};
};

TEST_P(RectFovFilter, EverySixteenRowsHoldWithTheRobustMarginAndTheRotation) {
  // The base's array 1.8 m below and ahead, near the forward edge of a camera pitched and
  // turning; the nominal velocity flies away from it (the base moves forward in the image), which
  // breaks some row. Every row's bound is recomputed here from its own row values.
  const RectFovCbf fov{RectFovCbfParams{}};
  FilterRequest request;
  request.barrier = &fov;
  request.alpha = 5.0;
  request.p = {0.41, 0.05, 1.8};
  request.context.R_B_F = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  request.context.R_D_B = Pitch(-4.0 * kDeg).transpose();
  request.context.omega_D = {0.02, -0.1, 0.05};
  request.u_nom = {-0.1, 0.05, 0.0};
  request.h_margin = 2.0 * kDeg;
  request.disturbance_mps = 0.02;
  const FilterResult result = filter_.Filter(request);
  ASSERT_TRUE(result.status == FilterStatus::kFiltered || result.status == FilterStatus::kRelaxed)
      << ToString(result.status) << ": " << result.message;
  EXPECT_EQ(result.status, FilterStatus::kFiltered) << result.message;
  ASSERT_EQ(result.rows.size(), 16);
  const BarrierRows rows = RowsAt(fov, request.p, request.context);
  double smallest = rows.rows[0].h;
  for (int i = 0; i < 16; ++i) {
    const BarrierRow& r = rows.rows[i];
    smallest = std::min(smallest, r.h);
    const double bound = -5.0 * (r.h - 2.0 * kDeg * r.margin_scale) + 0.02 - r.drift;
    EXPECT_NEAR(result.rows[i].bound, bound, 1e-12) << "row " << i;
    EXPECT_TRUE(result.rows[i].row.isApprox(-r.dh_dp, 1e-12)) << "row " << i;
    EXPECT_GE(-r.dh_dp.dot(result.u), bound - 1e-6) << "row " << i;
  }
  EXPECT_EQ(result.h, smallest);
  // The nominal velocity breaks some row (else the filter would have nothing to do), and the
  // answer stays in the box.
  bool nominal_breaks_one = false;
  for (int i = 0; i < 16; ++i) {
    nominal_breaks_one |= result.rows[i].row.dot(request.u_nom) < result.rows[i].bound;
  }
  EXPECT_TRUE(nominal_breaks_one);
  EXPECT_LE(result.u.cwiseAbs().maxCoeff(), 0.1 + 1e-9);
}

INSTANTIATE_TEST_SUITE_P(AllBackends, RectFovFilter,
                         ::testing::ValuesIn(solvers::KnownQpSolverIds()));

}  // namespace
}  // namespace cbfnav::core
