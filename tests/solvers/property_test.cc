// Seeded random problems: every backend's answer is a KKT point (checked independently, in
// qp_test_support.cc) and agrees with analytic's within 1e-6: paper-shaped (m = 1), general
// (n <= 5, m <= 3) and multi-row on the filter's n = 3 (m = 2..9).

#include <malloc.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "backend_configs.h"
#include "cbfnav/solvers/analytic_qp_solver.h"
#include "cbfnav/solvers/qp_solver_registry.h"
#include "qp_test_support.h"

namespace cbfnav::solvers::testing {
namespace {

constexpr double kAgreement = 1e-6;

// This binary keeps freed memory, as a real-time control process configures glibc (and as
// qp_backends_benchmark does): otherwise every MUMPS factorization inside Ipopt maps and faults
// in fresh pages, which doubles the time of Ipopt's 11,500 solves here.
[[maybe_unused]] const bool kRealTimeMalloc = [] {
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, -1);
  return true;
}();

// Ipopt takes about 2 ms per solve here, so it sees fewer one-row problems to keep the binary
// fast. The multi-row agreement (issue 13) is on 10,000 problems for every backend (Ipopt's
// property tests run in the Release build only: scripts/sanitize.sh skips them).
int PaperProblemCount(const std::string& id) { return id == "ipopt" ? 1000 : 10000; }
int GeneralProblemCount(const std::string& id) { return id == "ipopt" ? 500 : 10000; }
constexpr int kMultiRowProblemCount = 10000;

struct Tally {
  int solved = 0;
  int active = 0;   // clip(u_nom) broke the row, so the answer moved
  int relaxed = 0;  // b exactly at the box's sup
  int infeasible = 0;
  int declined = 0;  // a row at its sup, which this backend may decline (solves_without_interior)
  int failures = 0;
  double worst_gap = 0.0;
  std::ostringstream first_failures;

  void Fail(int index, const QpProblem& p, const std::string& what) {
    if (++failures > 5) return;
    first_failures.precision(17);
    first_failures << "problem " << index << ": " << what << "\n  u_nom = " << p.u_nom.transpose()
                   << "\n  A = " << p.A << "\n  b = " << p.b.transpose()
                   << "\n  lo = " << p.lo.transpose() << "\n  hi = " << p.hi.transpose() << "\n";
  }
};

class PropertyTest : public ::testing::TestWithParam<BackendConfig> {
 protected:
  // Solves `problem` with the backend under test and checks it against analytic and KKT.
  void Check(int index, const QpProblem& problem, Tally* tally, bool without_interior = false) {
    const QpResult& expected = reference_.Solve(problem);
    solver_->Solve(problem, &result_);
    if (expected.status == QpStatus::kInfeasible) {
      ++tally->infeasible;
      if (result_.status != QpStatus::kInfeasible) {
        tally->Fail(index, problem,
                    "expected infeasible, got " + std::string(ToString(result_.status)));
      }
      return;
    }
    if (expected.status != QpStatus::kSolved) {
      tally->Fail(index, problem, "analytic: " + expected.message);
      return;
    }
    if (result_.status != QpStatus::kSolved) {
      if (without_interior && !GetParam().solves_without_interior) {
        ++tally->declined;
        return;
      }
      tally->Fail(index, problem, std::string(ToString(result_.status)) + ": " + result_.message);
      return;
    }
    ++tally->solved;
    const Eigen::VectorXd clipped = problem.u_nom.cwiseMax(problem.lo).cwiseMin(problem.hi);
    tally->active += (expected.u - clipped).cwiseAbs().maxCoeff() > 1e-9;
    if (const std::string why = CheckKkt(problem, result_.u); !why.empty()) {
      tally->Fail(index, problem, "KKT: " + why);
    }
    const double gap = (result_.u - expected.u).cwiseAbs().maxCoeff();
    tally->worst_gap = std::max(tally->worst_gap, gap);
    if (gap > kAgreement) {
      std::ostringstream what;
      what << "differs from analytic by " << gap << ": " << result_.u.transpose() << " vs "
           << expected.u.transpose();
      tally->Fail(index, problem, what.str());
    }
  }

  AnalyticQpSolver reference_;
  std::unique_ptr<QpSolver> solver_ = MakeQpSolver(GetParam().id, GetParam().options);
  QpResult result_;
};

TEST_P(PropertyTest, PaperShapedProblems) {
  std::mt19937_64 rng(20240513);
  const int count = PaperProblemCount(GetParam().id);
  Tally tally;
  for (int k = 0; k < count; ++k) {
    const QpProblem problem = RandomPaperProblem(&rng);
    double sup = 0.0;
    for (int j = 0; j < 3; ++j) {
      const double a = problem.A(0, j);
      sup += a > 0.0 ? a * problem.hi[j] : a * problem.lo[j];
    }
    const bool relaxed = problem.b[0] == sup;
    tally.relaxed += relaxed;
    Check(k, problem, &tally, relaxed);
  }
  EXPECT_EQ(tally.failures, 0) << tally.first_failures.str();
  // A backend that may decline a feasible set without interior declines rarely (SLSQP: ~3 % of
  // them), and the filter never hands it one (it pins those rows first).
  EXPECT_LE(tally.declined, tally.relaxed / 10);
  // The mix the generator promises, so that the checks above are not vacuous.
  EXPECT_GT(tally.active, count / 5);
  EXPECT_GT(tally.solved - tally.active, count / 10);
  EXPECT_GT(tally.relaxed, count / 50);
  EXPECT_GT(tally.infeasible, count / 50);
  RecordProperty("problems", count);
}

TEST_P(PropertyTest, GeneralProblems) {
  std::mt19937_64 rng(77);
  const int count = GeneralProblemCount(GetParam().id);
  Tally tally;
  int multi_row = 0;
  for (int k = 0; k < count; ++k) {
    const QpProblem problem = RandomGeneralProblem(&rng);
    multi_row += problem.num_rows() > 1;
    Check(k, problem, &tally);
  }
  EXPECT_EQ(tally.failures, 0) << tally.first_failures.str();
  EXPECT_EQ(tally.infeasible, 0);  // feasible by construction
  EXPECT_GT(tally.active, count / 3);
  EXPECT_GT(multi_row, count / 3);
  RecordProperty("problems", count);
}

TEST_P(PropertyTest, MultiRowProblems) {
  // GIVEN 10,000 feasible problems with n = 3 and m = 2..9 rows (duplicates, scaled duplicates
  // and dependent rows among them) THEN every backend's answer is a KKT point and within 1e-6 of
  // analytic's (the dual active-set method).
  std::mt19937_64 rng(20240913);
  const int count = kMultiRowProblemCount;
  Tally tally;
  int rows = 0;
  for (int k = 0; k < count; ++k) {
    const QpProblem problem = RandomMultiRowProblem(&rng);
    rows += problem.num_rows();
    Check(k, problem, &tally);
  }
  EXPECT_EQ(tally.failures, 0) << tally.first_failures.str();
  EXPECT_EQ(tally.infeasible, 0);  // feasible by construction
  EXPECT_GT(tally.active, count / 2);
  EXPECT_GT(rows, 5 * count);
  std::printf("%s: %d multi-row problems, worst difference from analytic %.3g\n",
              GetParam().label.c_str(), count, tally.worst_gap);
  RecordProperty("worst_difference", std::to_string(tally.worst_gap));
}

INSTANTIATE_TEST_SUITE_P(EveryBackend, PropertyTest, ::testing::ValuesIn(DefaultBackends()),
                         [](const auto& info) { return info.param.label; });

}  // namespace
}  // namespace cbfnav::solvers::testing
