// Every backend against the one table of hand-derived optima (known_answers.cc).

#include <memory>
#include <tuple>

#include <gtest/gtest.h>

#include "backend_configs.h"
#include "cbfnav/solvers/qp_solver_registry.h"
#include "known_answers.h"
#include "qp_test_support.h"

namespace cbfnav::solvers::testing {
namespace {

using Param = std::tuple<BackendConfig, size_t>;

class KnownAnswerTest : public ::testing::TestWithParam<Param> {};

TEST_P(KnownAnswerTest, MatchesTheHandDerivedOptimum) {
  const BackendConfig& config = std::get<0>(GetParam());
  const KnownAnswer& known = KnownAnswers()[std::get<1>(GetParam())];
  const std::unique_ptr<QpSolver> solver = MakeQpSolver(config.id, config.options);

  const QpResult result = solver->Solve(known.problem);

  EXPECT_EQ(result.solver_id, config.id);
  if (!config.handles_multiple_rows && known.problem.num_rows() > 1) {
    // A single unreachable row is certified before the shape is looked at.
    const bool certified = known.status == QpStatus::kInfeasible && known.single_row_certificate;
    EXPECT_EQ(result.status, certified ? QpStatus::kInfeasible : QpStatus::kUnsupported)
        << result.message;
    EXPECT_FALSE(result.message.empty());
    return;
  }
  if (known.status == QpStatus::kInfeasible) {
    EXPECT_NE(result.status, QpStatus::kSolved) << "u = " << result.u.transpose();
    if (known.single_row_certificate || config.certifies_joint_infeasibility) {
      EXPECT_EQ(result.status, QpStatus::kInfeasible) << result.message;
    }
    EXPECT_FALSE(result.message.empty());
    return;
  }
  if (known.without_interior && !config.solves_without_interior &&
      result.status != QpStatus::kSolved) {
    // Allowed to decline (CbfQpFilter pins such rows first), with a reason, never to be wrong.
    EXPECT_FALSE(result.message.empty());
    return;
  }
  ASSERT_EQ(result.status, QpStatus::kSolved) << ToString(result.status) << ": " << result.message;
  EXPECT_LE((result.u - known.u).cwiseAbs().maxCoeff(), config.tolerance)
      << "u = " << result.u.transpose() << ", expected " << known.u.transpose();
  EXPECT_NEAR(result.objective, (result.u - known.problem.u_nom).squaredNorm(), 1e-12);
  EXPECT_NEAR(result.objective, (known.u - known.problem.u_nom).squaredNorm(),
              4.0 * config.tolerance * (1.0 + known.problem.u_nom.cwiseAbs().sum()));
  EXPECT_TRUE(result.message.empty()) << result.message;
  // A solved u never leaves the box, not even by the re-check's tolerance.
  EXPECT_TRUE((result.u.array() >= known.problem.lo.array()).all());
  EXPECT_TRUE((result.u.array() <= known.problem.hi.array()).all());
  if (config.tolerance <= 1e-6) {
    EXPECT_EQ(CheckKkt(known.problem, result.u), "");
  }
}

std::string Name(const ::testing::TestParamInfo<Param>& info) {
  return std::get<0>(info.param).label + "_" + KnownAnswers()[std::get<1>(info.param)].name;
}

INSTANTIATE_TEST_SUITE_P(EveryBackend, KnownAnswerTest,
                         ::testing::Combine(::testing::ValuesIn(DefaultBackends()),
                                            ::testing::Range(size_t{0}, KnownAnswers().size())),
                         Name);

INSTANTIATE_TEST_SUITE_P(NloptAlgorithms, KnownAnswerTest,
                         ::testing::Combine(::testing::ValuesIn(NloptAlgorithmVariants()),
                                            ::testing::Range(size_t{0}, KnownAnswers().size())),
                         Name);

// The table itself: every hand-derived optimum is a KKT point of its problem, checked without
// any solver, so a wrong derivation cannot pass as a backend bug (or hide one).
TEST(KnownAnswerTable, EveryOptimumSatisfiesKkt) {
  for (const KnownAnswer& known : KnownAnswers()) {
    if (known.status != QpStatus::kSolved) continue;
    EXPECT_EQ(CheckKkt(known.problem, known.u), "") << known.name;
  }
}

}  // namespace
}  // namespace cbfnav::solvers::testing
