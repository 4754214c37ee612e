// What only the analytic backend promises: exactness for any n, in closed form for m <= 1 and by
// the dual active-set method for m > 1, on degenerate problems too, checked against exhaustive
// active-set enumeration (an oracle that shares no code with it) and an independent KKT test.
// Hand-checked degenerate cases are in the shared table (known_answers.cc), run on every backend.

#include <random>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cbfnav/solvers/analytic_qp_solver.h"
#include "qp_test_support.h"

namespace cbfnav::solvers::testing {
namespace {

using ::testing::HasSubstr;

// n variables in [-1, 1], m rows tight at a random point of the box, u_nom far outside.
QpProblem WideProblem(int n, int m, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  QpProblem p(n, m);
  p.lo.setConstant(-1.0);
  p.hi.setConstant(1.0);
  Eigen::VectorXd point(n);
  for (int j = 0; j < n; ++j) {
    point[j] = uniform(*rng);
    p.u_nom[j] = 3.0 * uniform(*rng);
  }
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j) p.A(i, j) = uniform(*rng);
    p.b[i] = p.A.row(i).dot(point);
  }
  return p;
}

std::string Describe(const QpProblem& p) {
  std::ostringstream out;
  out.precision(17);
  out << "u_nom = " << p.u_nom.transpose() << "\nA =\n"
      << p.A << "\nb = " << p.b.transpose() << "\nlo = " << p.lo.transpose()
      << "\nhi = " << p.hi.transpose();
  return out.str();
}

TEST(AnalyticQpSolver, OneRowIsClosedFormForManyVariables) {
  std::mt19937_64 rng(5);
  AnalyticQpSolver solver;
  for (int trial = 0; trial < 200; ++trial) {
    const QpProblem problem = WideProblem(12, 1, &rng);
    const QpResult result = solver.Solve(problem);
    ASSERT_EQ(result.status, QpStatus::kSolved) << result.message;
    EXPECT_EQ(result.iterations, 0);  // no active-set steps
    EXPECT_EQ(CheckKkt(problem, result.u), "") << "trial " << trial;
  }
}

TEST(AnalyticQpSolver, SeveralRowsMatchExhaustiveEnumeration) {
  // GIVEN degenerate multi-row problems (rows at their sup, duplicates, dependent rows, zero
  // rows, fixed coordinates, joint infeasibility) WHEN solved by the dual active-set method and by
  // enumerating all 3^n 2^m active sets THEN both agree on feasibility and on u within 1e-9.
  std::mt19937_64 rng(13);
  AnalyticQpSolver solver;
  int solved = 0;
  int infeasible = 0;
  int stepped = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const QpProblem problem = RandomDegenerateProblem(&rng);
    Eigen::VectorXd expected;
    const QpStatus expected_status = SolveByEnumeration(problem, &expected);
    const QpResult result = solver.Solve(problem);
    ASSERT_EQ(result.status, expected_status)
        << "trial " << trial << ": " << result.message << "\n" << Describe(problem);
    if (expected_status != QpStatus::kSolved) {
      ++infeasible;
      continue;
    }
    ++solved;
    stepped += result.iterations > 0;
    ASSERT_LE((result.u - expected).cwiseAbs().maxCoeff(), 1e-9)
        << "trial " << trial << ": u = " << result.u.transpose()
        << ", enumeration: " << expected.transpose() << "\n" << Describe(problem);
    EXPECT_EQ(CheckKkt(problem, result.u), "") << "trial " << trial;
  }
  // The mix the generator promises, so that neither branch is vacuous.
  EXPECT_GT(solved, 5000);
  EXPECT_GT(infeasible, 2000);
  EXPECT_GT(stepped, 2500);
  RecordProperty("solved", solved);
  RecordProperty("infeasible", infeasible);
}

TEST(AnalyticQpSolver, FilterShapedRowsMatchExhaustiveEnumeration) {
  std::mt19937_64 rng(14);
  AnalyticQpSolver solver;
  for (int trial = 0; trial < 5000; ++trial) {
    QpProblem problem = RandomMultiRowProblem(&rng);
    if (problem.num_rows() > 6) continue;  // 3^3 2^9 candidates would make this slow
    Eigen::VectorXd expected;
    ASSERT_EQ(SolveByEnumeration(problem, &expected), QpStatus::kSolved) << Describe(problem);
    const QpResult result = solver.Solve(problem);
    ASSERT_EQ(result.status, QpStatus::kSolved) << result.message << "\n" << Describe(problem);
    ASSERT_LE((result.u - expected).cwiseAbs().maxCoeff(), 1e-9) << Describe(problem);
  }
}

TEST(AnalyticQpSolver, ManyVariablesAndRowsUseTheDynamicWorkspace) {
  std::mt19937_64 rng(6);
  AnalyticQpSolver solver;
  for (int trial = 0; trial < 100; ++trial) {
    const QpProblem problem = WideProblem(10, 6, &rng);
    const QpResult result = solver.Solve(problem);
    ASSERT_EQ(result.status, QpStatus::kSolved) << result.message;
    EXPECT_GT(result.iterations, 0);  // active-set steps
    EXPECT_EQ(CheckKkt(problem, result.u), "") << "trial " << trial;
  }
}

TEST(AnalyticQpSolver, MoreRowsThanTheFixedWorkspaceHoldsAreSolvedToo) {
  // GIVEN a multi-row problem on n = 3 and the same rows repeated, each copy scaled by a
  // positive factor, to more than the 32 rows the fixed-size workspace holds (the same
  // feasible set, solved by the dynamic workspace) THEN both answers agree.
  std::mt19937_64 rng(9);
  AnalyticQpSolver solver;
  for (int trial = 0; trial < 200; ++trial) {
    const QpProblem problem = RandomMultiRowProblem(&rng);
    const int m = problem.num_rows();
    const int copies = 33 / m + 1;
    QpProblem repeated(3, m * copies);
    repeated.u_nom = problem.u_nom;
    repeated.lo = problem.lo;
    repeated.hi = problem.hi;
    for (int c = 0; c < copies; ++c) {
      const double scale = 1.0 + 0.5 * c;
      repeated.A.middleRows(c * m, m) = scale * problem.A;
      repeated.b.segment(c * m, m) = scale * problem.b;
    }
    const QpResult few = solver.Solve(problem);
    const QpResult many = solver.Solve(repeated);
    ASSERT_EQ(few.status, QpStatus::kSolved) << few.message;
    ASSERT_EQ(many.status, QpStatus::kSolved) << many.message;
    EXPECT_LE((few.u - many.u).cwiseAbs().maxCoeff(), 1e-9) << "trial " << trial;
  }
}

TEST(AnalyticQpSolver, MaxStepsEndsASolveThatNeedsMore) {
  std::mt19937_64 rng(7);
  const QpProblem problem = WideProblem(6, 4, &rng);
  AnalyticQpSolver::Options options;
  options.max_steps = 1;
  const QpResult result = AnalyticQpSolver(options).Solve(problem);
  EXPECT_EQ(result.status, QpStatus::kSolverError);
  EXPECT_THAT(result.message, HasSubstr("max_steps = 1"));
  ASSERT_EQ(AnalyticQpSolver().Solve(problem).status, QpStatus::kSolved);
}

TEST(AnalyticQpSolver, SolveValidatedIsWhatSolveWraps) {
  std::mt19937_64 rng(8);
  AnalyticQpSolver solver;
  for (int trial = 0; trial < 300; ++trial) {
    // Paper-shaped (the closed form) and multi-row (the dual active-set method).
    const QpProblem problem = trial % 3 == 0   ? RandomPaperProblem(&rng)
                              : trial % 3 == 1 ? RandomGeneralProblem(&rng)
                                               : RandomMultiRowProblem(&rng);
    const QpResult wrapped = solver.Solve(problem);
    Eigen::VectorXd u(problem.num_vars());
    const QpStatus status = solver.SolveValidated(problem, &u);  // no step count asked
    ASSERT_EQ(status, wrapped.status);
    if (status == QpStatus::kSolved) {
      EXPECT_LE((u - wrapped.u).cwiseAbs().maxCoeff(), 1e-15);
    }
  }
}

TEST(AnalyticQpSolver, InfeasibleMessageSaysWhy) {
  QpProblem p(1, 1);
  p.u_nom << 0.0;
  p.A << 1.0;
  p.b << 2.0;
  p.lo << -1.0;
  p.hi << 1.0;
  const QpResult result = AnalyticQpSolver().Solve(p);
  EXPECT_EQ(result.status, QpStatus::kInfeasible);
  EXPECT_EQ(result.message, "no u in the box satisfies A u >= b");
}

TEST(AnalyticQpSolver, IsExactSoItsOptimalityIsNotReChecked) {
  EXPECT_FALSE(AnalyticQpSolver().optimality_tolerance().has_value());
}

}  // namespace
}  // namespace cbfnav::solvers::testing
