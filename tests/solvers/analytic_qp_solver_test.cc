// What only the analytic backend promises: exactness in closed form for any n with m <= 1,
// enumeration for small m > 1, and a clear kUnsupported beyond it.

#include <random>

#include <gtest/gtest.h>

#include "cbfnav/solvers/analytic_qp_solver.h"
#include "qp_test_support.h"

namespace cbfnav::solvers::testing {
namespace {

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

TEST(AnalyticQpSolver, OneRowIsClosedFormForManyVariables) {
  std::mt19937_64 rng(5);
  AnalyticQpSolver solver;
  for (int trial = 0; trial < 200; ++trial) {
    const QpProblem problem = WideProblem(12, 1, &rng);
    const QpResult result = solver.Solve(problem);
    ASSERT_EQ(result.status, QpStatus::kSolved) << result.message;
    EXPECT_EQ(result.iterations, 0);  // no enumeration
    EXPECT_EQ(CheckKkt(problem, result.u), "") << "trial " << trial;
  }
}

TEST(AnalyticQpSolver, EnumeratesSmallMultiRowProblems) {
  std::mt19937_64 rng(6);
  AnalyticQpSolver solver;
  const QpProblem problem = WideProblem(8, 2, &rng);  // 3^8 * 2^2 = 26244 candidates
  const QpResult result = solver.Solve(problem);
  ASSERT_EQ(result.status, QpStatus::kSolved) << result.message;
  EXPECT_GT(result.iterations, 0);  // candidates examined
  EXPECT_EQ(CheckKkt(problem, result.u), "");
}

TEST(AnalyticQpSolver, AnswersUnsupportedBeyondTheEnumerationLimit) {
  std::mt19937_64 rng(7);
  const QpProblem problem = WideProblem(10, 2, &rng);  // 3^10 * 2^2 = 236196 > 100000
  AnalyticQpSolver solver;
  const QpResult result = solver.Solve(problem);
  EXPECT_EQ(result.status, QpStatus::kUnsupported);
  EXPECT_NE(result.message.find("max_active_sets = 100000"), std::string::npos) << result.message;

  AnalyticQpSolver::Options options;
  options.max_active_sets = 300000;
  AnalyticQpSolver patient(options);
  const QpResult solved = patient.Solve(problem);
  ASSERT_EQ(solved.status, QpStatus::kSolved) << solved.message;
  EXPECT_EQ(CheckKkt(problem, solved.u), "");
}

TEST(AnalyticQpSolver, SolveValidatedIsWhatSolveWraps) {
  std::mt19937_64 rng(8);
  AnalyticQpSolver solver;
  for (int trial = 0; trial < 200; ++trial) {
    // Paper-shaped (the closed form) and general (m > 1: the enumeration).
    const QpProblem problem =
        trial % 2 == 0 ? RandomPaperProblem(&rng) : RandomGeneralProblem(&rng);
    const QpResult wrapped = solver.Solve(problem);
    Eigen::VectorXd u(problem.num_vars());
    const QpStatus status = solver.SolveValidated(problem, &u);  // no candidate count asked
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

}  // namespace
}  // namespace cbfnav::solvers::testing
