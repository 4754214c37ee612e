// Safety filters: the CBF-QP filter on hand-checkable states with every backend, its relaxation
// and failure policies, the passthrough comparison filter, a user's own barrier, and bad input.
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cbfnav/core/barriers/descending_cbf.h"
#include "cbfnav/core/barriers/visual_locking_cbf.h"
#include "cbfnav/core/filters/cbf_qp_filter.h"
#include "cbfnav/core/filters/passthrough_filter.h"
#include "cbfnav/core/filters/safety_filter_registry.h"
#include "cbfnav/solvers/qp_solver_registry.h"

namespace cbfnav::core {
namespace {

using ::testing::HasSubstr;
constexpr double kPi = std::numbers::pi;
// Backends solve to their own tolerances (interior point ~1e-8); hand answers are exact.
constexpr double kTol = 1e-6;

VisualLockingCbf RightAngleCone() {
  VisualLockingCbfParams params;
  params.p_D_C.setZero();
  params.theta_f_rad = kPi / 2.0;
  return VisualLockingCbf(params);
}

FilterRequest Request(const BarrierFunction& barrier, double alpha, const Eigen::Vector3d& p,
                      const Eigen::Vector3d& u_nom) {
  FilterRequest request;
  request.barrier = &barrier;
  request.alpha = alpha;
  request.p = p;
  request.u_nom = u_nom;
  request.u_lo = Eigen::Vector3d::Constant(-0.1);  // the paper's box, v_m = 0.1 m/s
  request.u_hi = Eigen::Vector3d::Constant(0.1);
  return request;
}

class CbfQpFilterWithBackend : public ::testing::TestWithParam<std::string> {
 protected:
  CbfQpFilter filter_{solvers::MakeQpSolver(GetParam())};
};

TEST_P(CbfQpFilterWithBackend, AtTheConeEdgeSlowsADroneFlyingAwayAndMakesItClimb) {
  // GIVEN the base 1 m behind and 1 m below the camera: on the edge of a 90 degree cone (h = 0)
  // with dh/dp = [0.5, 0, 0.5] (barriers_test). Since p_D^W' = -u, the condition reads
  //   -0.5 u_x - 0.5 u_z >= -alpha * 0  <=>  u_x + u_z <= 0.
  // WHEN the drone wants to fly forward, away from the base, at u_nom = [0.1, 0, 0]
  // THEN the projection onto that half-plane is u_nom - (0.1 / 2) [1, 0, 1] = [0.05, 0, -0.05]:
  // half the forward speed, and a climb of 0.05 m/s (z-down: u_z < 0 is up).
  const VisualLockingCbf cone = RightAngleCone();
  const FilterResult r = filter_.Filter(Request(cone, 5.0, {-1.0, 0.0, 1.0}, {0.1, 0.0, 0.0}));
  ASSERT_EQ(r.status, FilterStatus::kFiltered) << r.message;
  EXPECT_NEAR(r.u.x(), 0.05, kTol);
  EXPECT_NEAR(r.u.y(), 0.0, kTol);
  EXPECT_NEAR(r.u.z(), -0.05, kTol);
  EXPECT_NEAR(r.h, 0.0, 1e-15);
  EXPECT_NEAR(r.margin, 0.0, kTol);  // the condition is active
  EXPECT_EQ(r.solver_id, GetParam());
}

TEST_P(CbfQpFilterWithBackend, TheRobustConditionKeepsAMarginAndBeatsTheTrackingError) {
  // Same state (h = 0, dh/dp = [0.5, 0, 0.5], |dh/dp| = 1/sqrt(2)), alpha = 5, with a margin of
  // 0.004 rad and a tracking error bound of 0.01 m/s: the condition
  //   -0.5 (u_x + u_z) >= -5 (0 - 0.004) + 0.01 / sqrt(2) = 0.02 + 0.0070711
  // reads u_x + u_z <= -0.0541421, and the projection of [0.1, 0, 0] onto it moves both
  // components by (0.1 + 0.0541421) / 2 = 0.0770711.
  const VisualLockingCbf cone = RightAngleCone();
  FilterRequest request = Request(cone, 5.0, {-1.0, 0.0, 1.0}, {0.1, 0.0, 0.0});
  request.h_margin = 0.004;
  request.disturbance_mps = 0.01;
  const FilterResult r = filter_.Filter(request);
  ASSERT_EQ(r.status, FilterStatus::kFiltered) << r.message;
  EXPECT_NEAR(r.bound, 0.02 + 0.01 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(r.u.x(), 0.1 - 0.0770711, kTol);
  EXPECT_NEAR(r.u.y(), 0.0, kTol);
  EXPECT_NEAR(r.u.z(), -0.0770711, kTol);
  EXPECT_NEAR(r.margin, 0.0, kTol);
}

TEST_P(CbfQpFilterWithBackend, FlyingTowardTheBaseIsLeftAlone) {
  // Same state, u_nom = [-0.1, 0, 0]: u_x + u_z = -0.1 <= 0 already, so u = u_nom.
  const VisualLockingCbf cone = RightAngleCone();
  const FilterResult r = filter_.Filter(Request(cone, 5.0, {-1.0, 0.0, 1.0}, {-0.1, 0.0, 0.0}));
  ASSERT_EQ(r.status, FilterStatus::kFiltered) << r.message;
  EXPECT_NEAR((r.u - Eigen::Vector3d(-0.1, 0.0, 0.0)).norm(), 0.0, kTol);
  EXPECT_NEAR(r.margin, 0.05, kTol);
}

TEST_P(CbfQpFilterWithBackend, InsideTheConeThePapersParametersAllowHorizontalFlight) {
  // Paper parameters, base 0.2 m behind and 1 m below the camera: about 11 degrees off the axis,
  // well inside the 25 degree half-angle. h > 0, so forward flight at the box limit is allowed.
  const VisualLockingCbf vcbf;
  const Eigen::Vector3d p_D_W(-0.3, 0.0, 1.1);
  const FilterResult r = filter_.Filter(Request(vcbf, 5.0, p_D_W, {1.0, 0.0, 0.0}));
  ASSERT_EQ(r.status, FilterStatus::kFiltered) << r.message;
  EXPECT_GT(r.h, 0.0);
  EXPECT_NEAR((r.u - Eigen::Vector3d(0.1, 0.0, 0.0)).norm(), 0.0, kTol);
}

TEST_P(CbfQpFilterWithBackend, DescendingPlaneStopsTheDescentButNotTheTraverse) {
  // K2 = 0: the barrier is the plane z_T = -K3. At z_T = -1.75 (h = 0, dh/dp = [0, 0, -1]) the
  // condition is -u_z >= 0: the drone may not descend (u_z > 0), but may move sideways.
  const DescendingCbf plane({.K1 = 2.38, .K2 = 0.0, .K3 = 1.75});
  const FilterResult r =
      filter_.Filter(Request(plane, 3.5, {0.4, 0.2, -1.75}, {0.1, -0.05, 0.1}));
  ASSERT_EQ(r.status, FilterStatus::kFiltered) << r.message;
  EXPECT_NEAR((r.u - Eigen::Vector3d(0.1, -0.05, 0.0)).norm(), 0.0, kTol);
}

TEST_P(CbfQpFilterWithBackend, DeepInsideTheUnsafeSetRelaxesToTheBestAdmissibleClimb) {
  // z_T = -0.5 with K3 = 1.75: h = -1.25, bound = -alpha h = 4.375 m/s, but the fastest climb
  // in the box gives -u_z <= 0.1. The filter lowers the bound to 0.1: the least-violating u
  // climb at 0.1 m/s; among those, the closest to u_nom keeps its horizontal part.
  const DescendingCbf plane({.K1 = 1.0, .K2 = 0.0, .K3 = 1.75});
  const FilterResult r =
      filter_.Filter(Request(plane, 3.5, {0.0, 0.0, -0.5}, {0.05, 0.3, 0.1}));
  ASSERT_EQ(r.status, FilterStatus::kRelaxed) << r.message;
  EXPECT_TRUE(r.relaxed());
  EXPECT_NEAR(r.bound, 4.375, 1e-12);
  EXPECT_NEAR(r.enforced_bound, 0.1, 1e-12);
  EXPECT_NEAR((r.u - Eigen::Vector3d(0.05, 0.1, -0.1)).norm(), 0.0, kTol);
  EXPECT_NEAR(r.margin, 0.1 - 4.375, kTol);
}

TEST_P(CbfQpFilterWithBackend, EnforcesExtraRowsBesideTheBarrier) {
  // GIVEN the descending plane (row 0: -u_z >= 0 at h = 0) and two extra walls, -u_x >= -0.02
  // and -u_y >= -0.03 (u_x <= 0.02, u_y <= 0.03), all in the target frame
  // WHEN the drone asks for u_nom = (0.1, 0.1, 0.1)
  // THEN each row clips its own coordinate: u = (0.02, 0.03, 0), every row active.
  const DescendingCbf plane({.K1 = 2.38, .K2 = 0.0, .K3 = 1.75});
  FilterRequest request = Request(plane, 3.5, {0.4, 0.2, -1.75}, {0.1, 0.1, 0.1});
  request.extra_rows.push_back({Eigen::Vector3d(-1.0, 0.0, 0.0), -0.02});
  request.extra_rows.push_back({Eigen::Vector3d(0.0, -1.0, 0.0), -0.03});
  const FilterResult r = filter_.Filter(request);
  ASSERT_EQ(r.status, FilterStatus::kFiltered) << r.message;
  EXPECT_NEAR((r.u - Eigen::Vector3d(0.02, 0.03, 0.0)).norm(), 0.0, kTol);
  ASSERT_EQ(r.rows.size(), 3);
  for (const FilterRow& row : r.rows) EXPECT_NEAR(row.margin, 0.0, kTol);
  EXPECT_EQ(r.rows[1].bound, -0.02);
  EXPECT_EQ(r.rows[1].enforced_bound, -0.02);
  // The single-barrier view is row 0's.
  EXPECT_EQ(r.constraint_row, r.rows[0].row);
  EXPECT_EQ(r.margin, r.rows[0].margin);
}

TEST_P(CbfQpFilterWithBackend, RelaxesAnExtraRowToItsSupAndPinsItsFace) {
  // An extra row u_x + u_y >= 0.5 cannot hold in the +-0.1 box (sup 0.2): it is relaxed to
  // 0.2, which only u_x = u_y = 0.1 meets; u_z is free there and follows the plane's row,
  // -u_z >= 0 with u_nom_z = 0.05 (so u_z = 0). Every backend gets the face pinned, so even the
  // iterative ones solve it.
  const DescendingCbf plane({.K1 = 2.38, .K2 = 0.0, .K3 = 1.75});
  FilterRequest request = Request(plane, 3.5, {0.4, 0.2, -1.75}, {-0.05, 0.02, 0.05});
  request.extra_rows.push_back({Eigen::Vector3d(1.0, 1.0, 0.0), 0.5});
  const FilterResult r = filter_.Filter(request);
  ASSERT_EQ(r.status, FilterStatus::kRelaxed) << r.message;
  EXPECT_EQ(r.u.x(), 0.1);
  EXPECT_EQ(r.u.y(), 0.1);
  EXPECT_NEAR(r.u.z(), 0.0, kTol);
  EXPECT_EQ(r.rows[1].bound, 0.5);
  EXPECT_NEAR(r.rows[1].enforced_bound, 0.2, 1e-15);
  EXPECT_NEAR(r.rows[1].margin, 0.2 - 0.5, 1e-15);
  EXPECT_EQ(r.rows[0].enforced_bound, r.rows[0].bound);  // row 0 was not relaxed
}

INSTANTIATE_TEST_SUITE_P(AllBackends, CbfQpFilterWithBackend,
                         ::testing::ValuesIn(solvers::KnownQpSolverIds()),
                         [](const auto& info) { return info.param; });

// A backend that always fails, to exercise the filter's failure policy.
class FailingSolver final : public solvers::QpSolver {
 public:
  std::string_view id() const override { return "failing"; }

 private:
  void DoSolve(const solvers::QpProblem&, solvers::QpResult* result) override {
    result->status = solvers::QpStatus::kSolverError;
    result->message = "always fails";
  }
};

TEST(CbfQpFilter, AFailedBackendHoldsInsteadOfPassingTheNominalCommand) {
  CbfQpFilter filter(std::make_unique<FailingSolver>());
  const VisualLockingCbf cone = RightAngleCone();
  const FilterResult r = filter.Filter(Request(cone, 5.0, {-1.0, 0.0, 1.0}, {0.1, 0.0, 0.0}));
  EXPECT_EQ(r.status, FilterStatus::kFilterFailed);
  EXPECT_EQ(r.u, Eigen::Vector3d::Zero());
  EXPECT_EQ(r.qp_status, solvers::QpStatus::kSolverError);
  EXPECT_THAT(r.message, HasSubstr("failing: always fails"));
}

// A backend that calls a feasible but non-optimal point solved: Solve()'s KKT re-check turns it
// into kInaccurate, which the filter treats as a failed solve.
class SloppySolver final : public solvers::QpSolver {
 public:
  std::string_view id() const override { return "sloppy"; }

 private:
  void DoSolve(const solvers::QpProblem& problem, solvers::QpResult* result) override {
    result->u = Eigen::Vector3d::Zero().cwiseMax(problem.lo).cwiseMin(problem.hi);  // hold
    result->status = solvers::QpStatus::kSolved;
  }
};

TEST(CbfQpFilter, AnInaccurateAnswerIsAFailedSolve) {
  // At the cone's edge, hold (0, 0, 0) meets u_x + u_z <= 0 but is not the projection of
  // (0.1, 0, 0): the re-check says kInaccurate, and the fallback's exact answer is used.
  CbfQpFilter filter(std::make_unique<SloppySolver>(), solvers::MakeQpSolver("analytic"));
  const VisualLockingCbf cone = RightAngleCone();
  const FilterResult r = filter.Filter(Request(cone, 5.0, {-1.0, 0.0, 1.0}, {0.1, 0.0, 0.0}));
  EXPECT_EQ(r.status, FilterStatus::kFallback) << r.message;
  EXPECT_TRUE(r.fallback_used);
  EXPECT_THAT(r.message, HasSubstr("sloppy: sloppy reported solved, but the optimality re-check"));
  EXPECT_NEAR((r.u - Eigen::Vector3d(0.05, 0.0, -0.05)).norm(), 0.0, 1e-12);
}

TEST(CbfQpFilter, AFailedBackendFallsBackWhenOneIsGiven) {
  CbfQpFilter filter(std::make_unique<FailingSolver>(), solvers::MakeQpSolver("analytic"));
  const VisualLockingCbf cone = RightAngleCone();
  const FilterResult r = filter.Filter(Request(cone, 5.0, {-1.0, 0.0, 1.0}, {0.1, 0.0, 0.0}));
  EXPECT_EQ(r.status, FilterStatus::kFallback);
  EXPECT_EQ(r.solver_id, "analytic");
  EXPECT_NEAR((r.u - Eigen::Vector3d(0.05, 0.0, -0.05)).norm(), 0.0, 1e-12);
  EXPECT_THAT(r.message, HasSubstr("used analytic"));
}

// Plug-ins that break the base class's promise in the ways it must catch.
class LyingFilter final : public SafetyFilter {
 public:
  enum class Lie { kPassesTheNominal, kRelaxesBelowTheSup, kLooseTolerance, kHonest };
  explicit LyingFilter(Lie lie) : lie_(lie) {}
  std::string_view name() const override { return "lying"; }

 private:
  void DoFilter(const FilterRequest& request, FilterResult* result) override {
    result->row_tolerance = 1e-7;
    const Eigen::Vector3d clipped = request.u_nom.cwiseMax(request.u_lo).cwiseMin(request.u_hi);
    switch (lie_) {
      case Lie::kPassesTheNominal:  // the unfiltered command, marked filtered
        result->u = clipped;
        result->status = FilterStatus::kFiltered;
        return;
      case Lie::kRelaxesBelowTheSup:  // "relaxed" a row that the box could meet
        result->rows[0].enforced_bound = -1e9;
        result->u = clipped;
        result->status = FilterStatus::kRelaxed;
        return;
      case Lie::kLooseTolerance:  // a tolerance that would excuse anything
        result->row_tolerance = 10.0;
        result->u = clipped;
        result->status = FilterStatus::kFiltered;
        return;
      case Lie::kHonest:  // the answer of AtTheConeEdge..., computed by hand
        result->u = Eigen::Vector3d(0.05, 0.0, -0.05);
        result->status = FilterStatus::kFiltered;
        return;
    }
  }

  Lie lie_;
};

TEST(SafetyFilter, APlugInThatBreaksItsRowsIsRejectedAndHolds) {
  // GIVEN the cone's edge, where u_nom = (0.1, 0, 0) breaks u_x + u_z <= 0
  const VisualLockingCbf cone = RightAngleCone();
  const FilterRequest request = Request(cone, 5.0, {-1.0, 0.0, 1.0}, {0.1, 0.0, 0.0});
  struct Case {
    LyingFilter::Lie lie;
    const char* message;
  };
  for (const Case& c : {Case{LyingFilter::Lie::kPassesTheNominal, "row 0: row . u = -0.05 < enforced bound"},
                        Case{LyingFilter::Lie::kRelaxesBelowTheSup, "row 0: enforced bound -1e+09 is below"},
                        Case{LyingFilter::Lie::kLooseTolerance, "reported row_tolerance = 10"}}) {
    // WHEN a plug-in returns a command that breaks its row, marked as enforcing it
    LyingFilter filter(c.lie);
    const FilterResult r = filter.Filter(request);
    // THEN the base class holds instead, says why, and counts it
    EXPECT_EQ(r.status, FilterStatus::kRejected) << r.message;
    EXPECT_EQ(r.u, Eigen::Vector3d::Zero());
    EXPECT_THAT(r.message, HasSubstr(c.message));
    EXPECT_THAT(r.message, HasSubstr("filter 'lying' returned u = [0.1, 0, 0] marked"));
    EXPECT_EQ(filter.rejected_count(), 1);
    EXPECT_EQ(r.rows[0].enforced_bound, r.rows[0].bound);
    EXPECT_EQ(r.margin, 0.0);  // hold keeps h: -0.5 * 0 - 0.5 * 0 - 0
  }
  LyingFilter honest(LyingFilter::Lie::kHonest);
  const FilterResult r = honest.Filter(request);
  EXPECT_EQ(r.status, FilterStatus::kFiltered) << r.message;
  EXPECT_EQ(honest.rejected_count(), 0);
  EXPECT_EQ(ToString(FilterStatus::kRejected), "rejected");
}

TEST(SafetyFilter, ChecksEveryRowOfAMultiRowRequest) {
  // The barrier's row is met by u_nom but an extra row, -u_y >= 0 (u_y <= 0), is not: the
  // nominal command marked filtered is rejected on row 1.
  const VisualLockingCbf cone = RightAngleCone();
  FilterRequest request = Request(cone, 5.0, {-1.0, 0.0, 1.0}, {-0.1, 0.05, 0.0});
  request.extra_rows.push_back({Eigen::Vector3d(0.0, -1.0, 0.0), 0.0});
  LyingFilter filter(LyingFilter::Lie::kPassesTheNominal);
  const FilterResult r = filter.Filter(request);
  EXPECT_EQ(r.status, FilterStatus::kRejected);
  EXPECT_THAT(r.message, HasSubstr("row 1: row . u = -0.05 < enforced bound 0"));
}

TEST(SafetyFilter, RowsWithoutABarrierAreFilteredToo) {
  // No barrier, one wall u_x <= 0.02 as an extra row: h stays 0, row 0 is the wall.
  CbfQpFilter filter(solvers::MakeQpSolver("analytic"));
  FilterRequest request;
  request.u_nom = Eigen::Vector3d(0.1, 0.0, 0.0);
  request.extra_rows.push_back({Eigen::Vector3d(-1.0, 0.0, 0.0), -0.02});
  const FilterResult r = filter.Filter(request);
  ASSERT_EQ(r.status, FilterStatus::kFiltered) << r.message;
  EXPECT_NEAR(r.u.x(), 0.02, 1e-15);
  EXPECT_EQ(r.h, 0.0);
  EXPECT_EQ(r.bound, -0.02);
}

TEST(FilterRows, HoldsAtMostKMaxFilterRows) {
  FilterRows<CbfRow> rows;
  for (int i = 0; i < kMaxFilterRows; ++i) EXPECT_TRUE(rows.push_back({}));
  EXPECT_TRUE(rows.full());
  EXPECT_FALSE(rows.push_back({}));
  EXPECT_EQ(rows.size(), kMaxFilterRows);
  rows.clear();
  EXPECT_TRUE(rows.empty());
}

// A barrier the filter has never heard of: stay on the near side of the wall x = 1 (in the
// drone's own position, p' = u). h = 1 - x, dh/dp = [-1, 0, 0].
class WallBarrier final : public BarrierFunction {
 public:
  std::string_view name() const override { return "wall"; }
  BarrierEvaluation Evaluate(const Eigen::Vector3d& p) const override {
    return {1.0 - p.x(), Eigen::Vector3d(-1.0, 0.0, 0.0)};
  }
};

TEST(CbfQpFilter, EnforcesAUsersOwnBarrier) {
  // 0.01 m before the wall with alpha = 2: -u_x >= -0.02, so u_x <= 0.02.
  CbfQpFilter filter(solvers::MakeQpSolver("analytic"));
  const WallBarrier wall;
  const FilterResult r = filter.Filter(Request(wall, 2.0, {0.99, 0.0, 0.0}, {0.1, 0.1, 0.0}));
  ASSERT_EQ(r.status, FilterStatus::kFiltered);
  EXPECT_NEAR((r.u - Eigen::Vector3d(0.02, 0.1, 0.0)).norm(), 0.0, 1e-12);
}

class NanBarrier final : public BarrierFunction {
 public:
  std::string_view name() const override { return "nan"; }
  BarrierEvaluation Evaluate(const Eigen::Vector3d&) const override {
    return {NAN, Eigen::Vector3d::Zero()};
  }
};

class ThrowingBarrier final : public BarrierFunction {
 public:
  std::string_view name() const override { return "throwing"; }
  BarrierEvaluation Evaluate(const Eigen::Vector3d&) const override {
    throw std::runtime_error("boom");
  }
};

TEST(SafetyFilter, BadInputGivesTheHoldCommandAndSaysWhy) {
  CbfQpFilter filter(solvers::MakeQpSolver("analytic"));
  const VisualLockingCbf cone = RightAngleCone();
  const Eigen::Vector3d u_nom(0.1, 0.0, 0.0);
  struct Case {
    FilterRequest request;
    FilterStatus status;
    std::string message;
  };
  std::vector<Case> cases;
  FilterRequest r = Request(cone, 5.0, {NAN, 0.0, 1.0}, u_nom);
  cases.push_back({r, FilterStatus::kInvalidInput, "p = [nan, 0, 1] is not finite"});
  r = Request(cone, 5.0, {-1.0, 0.0, 1.0}, {INFINITY, 0.0, 0.0});
  cases.push_back({r, FilterStatus::kInvalidInput, "u_nom = [inf, 0, 0] is not finite"});
  r = Request(cone, -1.0, {-1.0, 0.0, 1.0}, u_nom);
  cases.push_back({r, FilterStatus::kInvalidInput, "alpha = -1 must be finite and >= 0"});
  r = Request(cone, 5.0, {-1.0, 0.0, 1.0}, u_nom);
  r.h_margin = -0.1;
  cases.push_back({r, FilterStatus::kInvalidInput, "h_margin = -0.1 must be finite and >= 0"});
  r.h_margin = 0.0;
  r.disturbance_mps = NAN;
  cases.push_back(
      {r, FilterStatus::kInvalidInput, "disturbance_mps = nan must be finite and >= 0"});
  r = Request(cone, 5.0, {-1.0, 0.0, 1.0}, u_nom);
  r.u_lo.y() = 0.2;
  cases.push_back({r, FilterStatus::kInvalidInput, "u_lo[1] = 0.2 > u_hi[1] = 0.1"});
  r.u_lo.y() = -0.1;
  r.extra_rows.push_back({Eigen::Vector3d(NAN, 0.0, 0.0), 0.0});
  cases.push_back({r, FilterStatus::kInvalidInput, "extra row 0: [nan, 0, 0] . u >= 0 is not finite"});
  r.extra_rows.clear();
  for (int i = 0; i < kMaxFilterRows; ++i) r.extra_rows.push_back({Eigen::Vector3d::UnitX(), -1.0});
  cases.push_back({r, FilterStatus::kInvalidInput,
                   "the barrier's 1 rows (at most " + std::to_string(kMaxBarrierRows) + ") and " +
                       std::to_string(kMaxFilterRows) + " extra rows exceed kMaxFilterRows = " +
                       std::to_string(kMaxFilterRows)});
  r.extra_rows.clear();
  r.barrier = nullptr;
  cases.push_back({r, FilterStatus::kInvalidInput, "no barrier function given (and no extra rows)"});
  const NanBarrier nan_barrier;
  r.barrier = &nan_barrier;
  cases.push_back({r, FilterStatus::kInvalidInput, "barrier 'nan' row 0 gave h = nan"});
  const ThrowingBarrier throwing;
  r.barrier = &throwing;
  cases.push_back({r, FilterStatus::kFilterFailed, "threw: boom"});

  for (const Case& c : cases) {
    const FilterResult result = filter.Filter(c.request);
    EXPECT_EQ(result.status, c.status) << c.message;
    EXPECT_THAT(result.message, HasSubstr(c.message));
    EXPECT_TRUE(result.u.allFinite());
    EXPECT_NE(result.u, u_nom) << "never pass the nominal command through: " << c.message;
  }
}

TEST(SafetyFilter, HoldIsClippedIntoABoxThatExcludesZero) {
  // A box that forces a climb (u_z in [-0.1, -0.05]): hold is the admissible point nearest zero.
  EXPECT_EQ(HoldVelocity({-0.1, -0.1, -0.1}, {0.1, 0.1, -0.05}), Eigen::Vector3d(0, 0, -0.05));
}

TEST(PassthroughFilter, FliesTheNominalCommandAndReportsTheViolation) {
  PassthroughFilter filter;
  const VisualLockingCbf cone = RightAngleCone();
  const FilterResult r = filter.Filter(Request(cone, 5.0, {-1.0, 0.0, 1.0}, {0.3, 0.0, 0.0}));
  EXPECT_EQ(r.status, FilterStatus::kUnfiltered);
  EXPECT_EQ(r.u, Eigen::Vector3d(0.1, 0.0, 0.0));  // clipped to the box, not filtered
  EXPECT_NEAR(r.margin, -0.05, 1e-15);               // -0.5 * 0.1: the CBF condition is broken
}

TEST(SafetyFilterRegistry, MakesFiltersByName) {
  EXPECT_THAT(KnownSafetyFilterNames(), ::testing::ElementsAre("cbf_qp", "passthrough"));
  EXPECT_EQ(MakeSafetyFilter("passthrough")->name(), "passthrough");
  SafetyFilterOptions options;
  options.backend = "nlopt";
  options.fallback_backend = "analytic";
  const auto cbf = MakeSafetyFilter("cbf_qp", options);
  const auto& qp = dynamic_cast<const CbfQpFilter&>(*cbf);
  EXPECT_EQ(qp.solver().id(), "nlopt");
  ASSERT_NE(qp.fallback(), nullptr);
  EXPECT_EQ(qp.fallback()->id(), "analytic");
  try {
    MakeSafetyFilter("mpc");
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown safety filter 'mpc'; known: cbf_qp, passthrough"));
  }
  options.backend = "gurobi";
  EXPECT_THROW(MakeSafetyFilter("cbf_qp", options), std::invalid_argument);
}

}  // namespace
}  // namespace cbfnav::core
