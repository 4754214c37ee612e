// Solve()'s re-checks of an iterative backend's "solved" (the KKT test, issue 10) and the two
// iterative backends' wall-time limits (max_time_s means wall time for both).

#include <chrono>
#include <cstdio>
#include <functional>
#include <memory>
#include <ostream>
#include <random>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cbfnav/solvers/analytic_qp_solver.h"
#include "cbfnav/solvers/qp_solver.h"
#include "cbfnav/solvers/qp_solver_registry.h"
#include "qp_test_support.h"

namespace cbfnav::solvers::testing {
namespace {

using ::testing::HasSubstr;

// At the VCBF cone's edge the optimum is (0.1, 0, -0.05), with the row and u_x's upper bound
// active.
QpProblem ConeEdge() { return ConeEdgeProblem(); }

// A backend that answers whatever its script says, called iterative (re-checked for optimality).
class ScriptedSolver final : public QpSolver {
 public:
  explicit ScriptedSolver(Eigen::Vector3d answer) : answer_(std::move(answer)) {}
  std::string_view id() const override { return "scripted"; }

 protected:
  void DoSolve(const QpProblem&, QpResult* result) override {
    result->u = answer_;
    result->status = QpStatus::kSolved;
  }

 private:
  Eigen::Vector3d answer_;
};

TEST(OptimalityRecheck, AcceptsTheOptimumWithinRounding) {
  // 1e-9 off the optimum, as an interior point leaves it: a KKT point within the tolerance.
  const QpResult r = ScriptedSolver({0.1 - 1e-9, 0.0, -0.05 + 1e-9}).Solve(ConeEdge());
  EXPECT_EQ(r.status, QpStatus::kSolved) << r.message;
}

TEST(OptimalityRecheck, RejectsAFeasiblePointThatIsNotOptimal) {
  // (0.05, 0, -0.05) meets the row with slack 0.05 and sits on no bound: feasible, but
  // 2 (u - u_nom) = (-1.9, 0, -0.1) != 0 with no constraint active to balance it.
  const QpResult r = ScriptedSolver({0.05, 0.0, -0.05}).Solve(ConeEdge());
  EXPECT_EQ(r.status, QpStatus::kInaccurate);
  EXPECT_THAT(r.message, HasSubstr("scripted reported solved, but the optimality re-check failed: "
                                   "stationarity residual"));
  EXPECT_EQ(r.u, Eigen::Vector3d::Zero());  // no answer is handed out
  EXPECT_EQ(ToString(r.status), "inaccurate");
}

TEST(OptimalityRecheck, RejectsAPointOnTheRightConstraintsButAtTheWrongPlace) {
  // On the row and u_x's upper bound, like the optimum, but slid along them to u_y = 0.05: the
  // multipliers of those two constraints cannot explain 2 (u - u_nom)_y = 0.1.
  const QpResult r = ScriptedSolver({0.1, 0.05, -0.05}).Solve(ConeEdge());
  EXPECT_EQ(r.status, QpStatus::kInaccurate);
  EXPECT_THAT(r.message, HasSubstr("within"));
}

TEST(OptimalityRecheck, AMultiplierNeedsItsConstraintActive) {
  // A row with a tiny normal, -0.001 u_x >= -5e-5 (u_x <= 0.05), and u_nom = (1, 0, 0). At
  // u_x = 0.049 the row's slack is only 1e-6 (near-active by value), but u is 1e-3 from its
  // plane: complementarity forbids the multiplier 1902 that would make 2 (u - u_nom) stationary.
  QpProblem p(3, 1);
  p.u_nom << 1.0, 0.0, 0.0;
  p.A << -0.001, 0.0, 0.0;
  p.b << -5e-5;
  p.lo.setConstant(-0.1);
  p.hi.setConstant(0.1);
  const QpResult wrong = ScriptedSolver({0.049, 0.0, 0.0}).Solve(p);
  EXPECT_EQ(wrong.status, QpStatus::kInaccurate) << wrong.message;
  const QpResult right = ScriptedSolver({0.05, 0.0, 0.0}).Solve(p);
  EXPECT_EQ(right.status, QpStatus::kSolved) << right.message;
}

// Iterative backends asked to stop early, on problems where they then stop away from the optimum
// while reporting convergence (XTOL_REACHED, FTOL_REACHED, Solve_Succeeded at a loose tol).
struct EarlyStop {
  std::string label;
  std::string id;
  SolverOptionMap options;
  int problems;
};

void PrintTo(const EarlyStop& param, std::ostream* os) { *os << param.label; }

class EarlyStopTest : public ::testing::TestWithParam<EarlyStop> {};

TEST_P(EarlyStopTest, IsCaughtAndNeverPassesAsSolved) {
  // GIVEN a backend with loose stopping rules, once with Solve()'s optimality re-check at its
  // default tolerance and once with it disabled in effect (tolerance 1)
  // WHEN both solve the same random multi-row and paper-shaped problems
  // THEN every answer the unchecked one stops with 1e-4 or more from the exact optimum is
  // reported kInaccurate by the checked one, and every answer the checked one calls solved is
  // within 1e-4 of the optimum (the KKT residual bounds the distance only up to the conditioning
  // of the active normals; the default backends agree within 1e-6, property_test.cc).
  const EarlyStop& param = GetParam();
  SolverOptionMap unchecked_options = param.options;
  unchecked_options.insert_or_assign("optimality_tolerance", std::string("1.0"));
  const std::unique_ptr<QpSolver> checked = MakeQpSolver(param.id, param.options);
  const std::unique_ptr<QpSolver> unchecked = MakeQpSolver(param.id, unchecked_options);
  AnalyticQpSolver exact;
  std::mt19937_64 rng(99);
  int caught = 0;
  int early_stops = 0;
  for (int k = 0; k < param.problems; ++k) {
    const QpProblem problem = k % 2 == 0 ? RandomMultiRowProblem(&rng) : RandomPaperProblem(&rng);
    const QpResult expected = exact.Solve(problem);
    if (!expected.ok()) continue;
    const QpResult loose = unchecked->Solve(problem);
    const QpResult result = checked->Solve(problem);
    if (result.ok()) {
      EXPECT_LE((result.u - expected.u).cwiseAbs().maxCoeff(), 1e-4) << "problem " << k;
    }
    if (loose.ok() && (loose.u - expected.u).cwiseAbs().maxCoeff() > 1e-4) {
      ++early_stops;
      caught += result.status == QpStatus::kInaccurate;
    }
  }
  // The loose rules did stop early, so the check had something to catch.
  EXPECT_GE(early_stops, param.problems / 100) << param.label;
  EXPECT_EQ(caught, early_stops);
  RecordProperty("early_stops", early_stops);
  std::printf("%s: %d of %d problems stopped 1e-4 or more from the optimum, %d caught\n",
              param.label.c_str(), early_stops, param.problems, caught);
}

INSTANTIATE_TEST_SUITE_P(
    IterativeBackends, EarlyStopTest,
    ::testing::Values(
        // SLSQP stopping once a step moves every u_j by less than 1e-2 (XTOL_REACHED).
        EarlyStop{"nlopt_loose_xtol", "nlopt", {{"tolerance", "1e-2"}, {"max_time_s", "30"}}, 2000},
        // ... or once the objective changes by less than 1e-3 relatively (FTOL_REACHED).
        EarlyStop{"nlopt_loose_ftol", "nlopt",
                  {{"relative_objective_tolerance", "1e-3"}, {"max_time_s", "30"}}, 2000},
        // Ipopt declaring success at a KKT error of 1e-2 (Solve_Succeeded).
        EarlyStop{"ipopt_loose_tol", "ipopt", {{"tolerance", "1e-2"}, {"max_time_s", "30"}}, 150}),
    [](const auto& info) { return info.param.label; });

// A problem that takes an iterative backend many iterations of real work: n = 200 variables, 150
// dense rows through a point of the box, u_nom far outside.
QpProblem LargeProblem() {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const int n = 200;
  const int m = 150;
  QpProblem p(n, m);
  p.lo.setConstant(-1.0);
  p.hi.setConstant(1.0);
  Eigen::VectorXd point(n);
  for (int j = 0; j < n; ++j) {
    point[j] = 0.5 * uniform(rng);
    p.u_nom[j] = 5.0 * uniform(rng);
  }
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j) p.A(i, j) = uniform(rng);
    p.b[i] = p.A.row(i).dot(point);
  }
  return p;
}

double WallSeconds(const std::function<void()>& run) {
  const auto start = std::chrono::steady_clock::now();
  run();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

class WallTimeLimit : public ::testing::TestWithParam<std::string> {};

TEST_P(WallTimeLimit, StopsTheSolveWithinAnIterationOfTheLimit) {
  // GIVEN a problem whose unlimited solve takes many iterations
  // WHEN the same backend solves it with max_time_s a fraction of that time
  // THEN it stops with kIterationLimit, saying it ran out of wall time, after about max_time_s
  // (plus the iteration that was running, and the re-check's work that is not the backend's).
  const QpProblem problem = LargeProblem();
  QpResult unlimited;
  const double unlimited_s =
      WallSeconds([&] { MakeQpSolver(GetParam(), {{"max_time_s", "100"}})->Solve(problem, &unlimited); });
  ASSERT_NE(unlimited.status, QpStatus::kIterationLimit) << unlimited.message;
  ASSERT_GT(unlimited.iterations, 5);
  const double per_iteration_s = unlimited.solve_time_s / unlimited.iterations;
  const double limit_s = unlimited.solve_time_s / 4.0;

  const std::unique_ptr<QpSolver> limited =
      MakeQpSolver(GetParam(), {{"max_time_s", std::to_string(limit_s)}});
  QpResult result;
  const double limited_s = WallSeconds([&] { limited->Solve(problem, &result); });
  EXPECT_EQ(result.status, QpStatus::kIterationLimit) << result.message;
  EXPECT_THAT(result.message, HasSubstr("s of wall time"));
  EXPECT_LT(result.iterations, unlimited.iterations);
  EXPECT_GE(result.solve_time_s, limit_s);
  EXPECT_LE(result.solve_time_s, limit_s + 3.0 * per_iteration_s + 0.05)
      << "limit " << limit_s << " s, one iteration " << per_iteration_s << " s";
  EXPECT_LT(limited_s, unlimited_s);
}

INSTANTIATE_TEST_SUITE_P(IterativeBackends, WallTimeLimit, ::testing::Values("ipopt", "nlopt"));

}  // namespace
}  // namespace cbfnav::solvers::testing
