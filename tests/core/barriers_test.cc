// Barrier functions: hand-checkable values, gradients against finite differences, the switching
// rule of eq. (K1_K2) against the paper's reported gains, and parameter validation.
#include <cmath>
#include <numbers>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cbfnav/core/barriers/barrier_registry.h"
#include "cbfnav/core/barriers/descending_cbf.h"
#include "cbfnav/core/barriers/visual_locking_cbf.h"

namespace cbfnav::core {
namespace {

using ::testing::HasSubstr;
constexpr double kPi = std::numbers::pi;
constexpr double kE = std::numbers::e;

// A 90 degree cone (45 degrees each side of the camera's axis) with the camera at the body's
// origin, so every number below can be checked on paper.
VisualLockingCbf RightAngleCone() {
  VisualLockingCbfParams params;
  params.p_D_C.setZero();
  params.theta_f_rad = kPi / 2.0;
  return VisualLockingCbf(params);
}

Eigen::Vector3d CentralDifference(const BarrierFunction& barrier, const Eigen::Vector3d& p,
                                  double step) {
  Eigen::Vector3d grad;
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d dp = Eigen::Vector3d::Zero();
    dp[i] = step;
    grad[i] = (barrier.Evaluate(p + dp).h - barrier.Evaluate(p - dp).h) / (2.0 * step);
  }
  return grad;
}

TEST(VisualLockingCbf, OnTheConeEdgeByHand) {
  // The base 1 m behind and 1 m below: 45 degrees off the axis, on the edge of a 90 degree cone.
  // h = atan(1/1) - pi/2 + pi/4 = 0; with dz = 1, l = 1: dh/dx = -(-1)(1)/((1+1)*1) = 0.5,
  // dh/dy = 0, dh/dz = 1/(1+1) = 0.5.
  const BarrierEvaluation e = RightAngleCone().Evaluate({-1.0, 0.0, 1.0});
  EXPECT_NEAR(e.h, 0.0, 1e-15);
  EXPECT_NEAR(e.dh_dp.x(), 0.5, 1e-15);
  EXPECT_NEAR(e.dh_dp.y(), 0.0, 1e-15);
  EXPECT_NEAR(e.dh_dp.z(), 0.5, 1e-15);
}

TEST(VisualLockingCbf, BaseRightBelowTheCameraWithThePapersParameters) {
  // Paper: p_D^C = [-0.1, 0, 0.1], theta_f = 50 deg. The base 1 m straight below the camera
  // (p_D^W = p_D^C + [0, 0, 1]) is on the axis: h = pi/2 - pi/2 + 25 deg.
  const VisualLockingCbf vcbf;
  const BarrierEvaluation e = vcbf.Evaluate({-0.1, 0.0, 1.1});
  EXPECT_NEAR(e.h, 25.0 * kPi / 180.0, 1e-12);
  // On the axis the horizontal gradient is zero (its limit there), never NaN; and dh/dz = 0.
  EXPECT_TRUE(e.dh_dp.allFinite());
  EXPECT_NEAR(e.dh_dp.norm(), 0.0, 1e-12);
}

TEST(VisualLockingCbf, BaseOutsideTheConeIsUnsafeAndBelowIsSafe) {
  const VisualLockingCbf cone = RightAngleCone();
  EXPECT_LT(cone.Evaluate({-2.0, 0.0, 1.0}).h, 0.0);  // 63 degrees off the axis
  EXPECT_GT(cone.Evaluate({-0.5, 0.0, 1.0}).h, 0.0);  // 27 degrees off the axis
  // z-down: a base *above* the camera (z < 0) is far outside any downward cone.
  EXPECT_LT(cone.Evaluate({0.1, 0.0, -1.0}).h, -kPi / 4.0);
}

TEST(VisualLockingCbf, KinematicsSignIsFlipped) {
  // p_D^W is the base seen from the drone: it moves opposite to the drone's velocity.
  EXPECT_EQ(VisualLockingCbf().kinematics_sign(), -1.0);
  EXPECT_EQ(DescendingCbf().kinematics_sign(), 1.0);
}

TEST(VisualLockingCbf, GradientMatchesFiniteDifferences) {
  std::mt19937 rng(20240513);
  std::uniform_real_distribution<double> horizontal(-3.0, 3.0), depth(0.2, 3.0),
      theta(0.2, 2.8), offset(-0.2, 0.2);
  int checked = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    VisualLockingCbfParams params;
    params.p_D_C = {offset(rng), offset(rng), offset(rng)};
    params.theta_f_rad = theta(rng);
    const VisualLockingCbf vcbf(params);
    const Eigen::Vector3d p(horizontal(rng), horizontal(rng), depth(rng));
    const Eigen::Vector3d d = p - params.p_D_C;
    if (d.head<2>().norm() < 1e-2) continue;  // the finite-difference stencil would cross the axis
    const Eigen::Vector3d fd = CentralDifference(vcbf, p, 1e-6);
    const Eigen::Vector3d analytic = vcbf.Evaluate(p).dh_dp;
    ASSERT_LT((fd - analytic).norm(), 1e-7 * (1.0 + analytic.norm()))
        << "p = " << p.transpose() << ", fd = " << fd.transpose()
        << ", analytic = " << analytic.transpose();
    ++checked;
  }
  EXPECT_GT(checked, 4900);
}

TEST(VisualLockingCbf, SingularPointsStayFinite) {
  const VisualLockingCbf vcbf;
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(-0.1, 0.0, 0.1),   // base at the camera
                                   Eigen::Vector3d(-0.1, 1e-9, 0.5),  // within the floor
                                   Eigen::Vector3d(-0.1, 0.0, 0.1 + 1e-300)}) {
    const BarrierEvaluation e = vcbf.Evaluate(p);
    EXPECT_TRUE(std::isfinite(e.h)) << p.transpose();
    EXPECT_TRUE(e.dh_dp.allFinite()) << p.transpose();
  }
}

TEST(VisualLockingCbf, RejectsBadParameters) {
  VisualLockingCbfParams params;
  params.theta_f_rad = 4.0;
  EXPECT_THAT(params.Validate(), HasSubstr("theta_f_rad = 4"));
  EXPECT_THROW(VisualLockingCbf{params}, std::invalid_argument);
  params = {};
  params.p_D_C.x() = NAN;
  EXPECT_THAT(params.Validate(), HasSubstr("p_D_C"));
}

TEST(DescendingCbf, FunnelByHand) {
  // K1 = 1, K2 = e, K3 = 1: the bump K1 K2 l exp(-K1 l) peaks at l = 1 with height e/e = 1, so
  // the boundary there is z = -2; on the axis it is z = -K3 = -1.
  const DescendingCbf dcbf({.K1 = 1.0, .K2 = kE, .K3 = 1.0});
  const BarrierEvaluation peak = dcbf.Evaluate({1.0, 0.0, -2.0});
  EXPECT_NEAR(peak.h, 0.0, 1e-15);
  EXPECT_NEAR(peak.dh_dp.x(), 0.0, 1e-15);  // the boundary is level at its peak
  EXPECT_EQ(peak.dh_dp.z(), -1.0);
  EXPECT_NEAR(dcbf.Evaluate({0.0, 0.0, -1.0}).h, 0.0, 1e-15);
  EXPECT_NEAR(dcbf.Evaluate({0.0, 0.0, -1.5}).h, 0.5, 1e-15);   // 0.5 m above the boundary
  EXPECT_NEAR(dcbf.Evaluate({0.0, 0.0, -0.5}).h, -0.5, 1e-15);  // 0.5 m below it: unsafe
  // Half-way in, l = 0.25: bump = e * 0.25 * exp(-0.25); dh/dx = 2 e x (0.25 - 1) exp(-0.25).
  const BarrierEvaluation inner = dcbf.Evaluate({0.5, 0.0, -2.0});
  EXPECT_NEAR(inner.h, 2.0 - kE * 0.25 * std::exp(-0.25) - 1.0, 1e-15);
  EXPECT_NEAR(inner.dh_dp.x(), 2.0 * kE * 0.5 * (0.25 - 1.0) * std::exp(-0.25), 1e-15);
}

TEST(DescendingCbf, GradientMatchesFiniteDifferences) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> horizontal(-1.5, 1.5), altitude(-3.0, 0.0),
      k1(0.1, 200.0), k2(0.0, 6.0), k3(0.2, 2.0);
  for (int trial = 0; trial < 5000; ++trial) {
    const DescendingCbf dcbf({.K1 = k1(rng), .K2 = k2(rng), .K3 = k3(rng)});
    const Eigen::Vector3d p(horizontal(rng), horizontal(rng), altitude(rng));
    const Eigen::Vector3d fd = CentralDifference(dcbf, p, 1e-7);
    const Eigen::Vector3d analytic = dcbf.Evaluate(p).dh_dp;
    ASSERT_LT((fd - analytic).norm(), 1e-6 * (1.0 + analytic.norm()))
        << "p = " << p.transpose() << ", K1 = " << dcbf.params().K1;
  }
}

// The next two check that our reading of eq. (K1_K2) is consistent with the gains the paper
// reports: the switching states those gains imply give them back. A round trip, not evidence
// that our flights switch at the paper's states: docs/deviations.md ("The switching gains")
// compares the gains flown here with the paper's.
TEST(SwitchDescendingParams, RoundTripsThePapersApproachingGains) {
  // Paper, run 1 / run 2: the target was seen below the 1.75 m focus altitude, so K2 = 0, and
  // K1 = 2.38 / 2.94, i.e. the drone was sqrt(1/2.38) = 0.648 m / sqrt(1/2.94) = 0.583 m from
  // the target horizontally when it switched. Any altitude below 1.75 m gives K2 = 0.
  for (const auto& [k1, z] : {std::pair{2.38, -1.2}, std::pair{2.94, -1.6}}) {
    const double r = std::sqrt(1.0 / k1);
    const DescendingCbfParams params = SwitchDescendingParams({r * 0.6, -r * 0.8, z}, 1.75);
    EXPECT_NEAR(params.K1, k1, 1e-12);
    EXPECT_EQ(params.K2, 0.0);
    EXPECT_EQ(params.K3, 1.75);
  }
}

TEST(SwitchDescendingParams, RoundTripsThePapersLandingGains) {
  // Paper: landing switch with K3 = 0.35 gave K1 = 120.6, K2 = 4.2 (run 1) and K1 = 156.1,
  // K2 = 4.0 (run 2). Inverting eq. (K1_K2): l* = 1/K1 (r* = 9.1 cm / 8.0 cm) and
  // z* = -K3 - K2/e = -1.895 m / -1.822 m.
  for (const auto& [k1, k2] : {std::pair{120.6, 4.2}, std::pair{156.1, 4.0}}) {
    const double r = std::sqrt(1.0 / k1);
    const double z = -0.35 - k2 / kE;
    const DescendingCbfParams params = SwitchDescendingParams({0.0, r, z}, 0.35);
    EXPECT_NEAR(params.K1, k1, 1e-9);
    EXPECT_NEAR(params.K2, k2, 1e-12);
  }
}

TEST(SwitchDescendingParams, PutsTheFunnelPeakAtTheSwitchingState) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> horizontal(-1.0, 1.0), altitude(-3.0, -0.4);
  for (int trial = 0; trial < 1000; ++trial) {
    const Eigen::Vector3d p(horizontal(rng), horizontal(rng), altitude(rng));
    if (p.head<2>().squaredNorm() < kMinSwitchingSquaredDistance_m2) continue;
    const BarrierEvaluation e = DescendingCbf(SwitchDescendingParams(p, 0.35)).Evaluate(p);
    // The drone is exactly on the boundary's peak: h = 0 and no radial slope.
    EXPECT_NEAR(e.h, 0.0, 1e-12);
    EXPECT_NEAR(e.dh_dp.head<2>().norm(), 0.0, 1e-9);
  }
}

TEST(SwitchDescendingParams, StraightAboveTheTargetStaysFiniteAndSafe) {
  // l = 0 would give K1 = 1/0: the floor caps K1 at 1/1e-4 = 1e4 and the drone, inside the
  // peak's ring, is strictly on the safe side.
  const Eigen::Vector3d p(0.0, 0.0, -1.9);
  const DescendingCbfParams params = SwitchDescendingParams(p, 0.35);
  EXPECT_EQ(params.K1, 1.0 / kMinSwitchingSquaredDistance_m2);
  EXPECT_NEAR(params.K2, kE * 1.55, 1e-12);
  const BarrierEvaluation e = DescendingCbf(params).Evaluate(p);
  EXPECT_NEAR(e.h, 1.55, 1e-12);
  EXPECT_TRUE(e.dh_dp.allFinite());
}

TEST(DescendingCbf, RejectsBadParameters) {
  EXPECT_THAT(DescendingCbfParams({.K1 = -1.0}).Validate(), HasSubstr("K1 = -1"));
  EXPECT_THAT(DescendingCbfParams({.K2 = NAN}).Validate(), HasSubstr("K2"));
  DescendingCbf dcbf;
  EXPECT_THROW(dcbf.set_params({.K3 = INFINITY}), std::invalid_argument);
}

TEST(BarrierRegistry, MakesBarriersByNameAndRejectsBadInput) {
  EXPECT_THAT(KnownBarrierNames(),
              ::testing::ElementsAre("visual_locking", "descending", "rect_fov"));
  const auto vcbf = MakeBarrier("visual_locking", {{"theta_f_rad", {kPi / 2.0}},
                                                   {"p_D_C", {0.0, 0.0, 0.0}}});
  EXPECT_NEAR(vcbf->Evaluate({-1.0, 0.0, 1.0}).h, 0.0, 1e-15);
  const auto dcbf = MakeBarrier("descending", {{"K3", {0.35}}});
  EXPECT_NEAR(dcbf->Evaluate({0.0, 0.0, -1.0}).h, 0.65, 1e-15);

  const auto message = [](auto&& make) -> std::string {
    try {
      make();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no exception";
  };
  EXPECT_THAT(message([] { MakeBarrier("cone"); }),
              HasSubstr("unknown barrier 'cone'; known: visual_locking, descending"));
  EXPECT_THAT(message([] { MakeBarrier("descending", {{"K4", {1.0}}}); }),
              HasSubstr("unknown parameter 'K4'"));
  EXPECT_THAT(message([] { MakeBarrier("descending", {{"K1", {-2.0}}}); }),
              HasSubstr("'K1' = -2 is outside [0"));
  EXPECT_THAT(message([] { MakeBarrier("visual_locking", {{"p_D_C", {1.0}}}); }),
              HasSubstr("'p_D_C' has 1 values, expected 3"));
}

TEST(BarrierRegistry, RegistersAProgramsOwnBarrierOnceByItsName) {
  // GIVEN a barrier the table does not hold: the plane z >= 1 below the argument's origin
  class Plane final : public BarrierFunction {
   public:
    explicit Plane(double depth_m) : depth_m_(depth_m) {}
    std::string_view name() const override { return "plane"; }
    BarrierEvaluation Evaluate(const Eigen::Vector3d& p) const override {
      return {p.z() - depth_m_, Eigen::Vector3d::UnitZ()};
    }

   private:
    double depth_m_;
  };
  // WHEN it is registered with a factory that reads its parameter
  RegisterBarrier("plane", [](config::ParameterReader& reader) {
    double depth_m = 1.0;
    reader.Scalar("depth_m", &depth_m, 0.0, 10.0);
    reader.RejectUnknownKeys();
    return std::make_unique<Plane>(depth_m);
  });
  // THEN it is known after the table's, made by name with its parameters, and checked like them
  EXPECT_THAT(KnownBarrierNames(),
              ::testing::ElementsAre("visual_locking", "descending", "rect_fov", "plane"));
  EXPECT_EQ(MakeBarrier("plane", {{"depth_m", {2.0}}})->Evaluate({0.0, 0.0, 3.0}).h, 1.0);
  EXPECT_THROW(MakeBarrier("plane", {{"depth_m", {-1.0}}}), std::invalid_argument);
  // and a name cannot be taken twice, nor a table's name, nor an empty one
  const auto make = [](config::ParameterReader&) { return std::make_unique<Plane>(1.0); };
  EXPECT_THROW(RegisterBarrier("plane", make), std::invalid_argument);
  EXPECT_THROW(RegisterBarrier("descending", make), std::invalid_argument);
  EXPECT_THROW(RegisterBarrier("", make), std::invalid_argument);
  EXPECT_THROW(RegisterBarrier("empty", BarrierFactory()), std::invalid_argument);
}

}  // namespace
}  // namespace cbfnav::core
