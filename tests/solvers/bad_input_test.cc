// Invalid problems give kInvalidInput with a message naming the field, on every backend; and
// Solve()'s own guarantees (reset, re-check, no exception escapes).

#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>

#include <gtest/gtest.h>

#include "backend_configs.h"
#include "cbfnav/solvers/qp_solver.h"
#include "cbfnav/solvers/qp_solver_registry.h"
#include "qp_test_support.h"

namespace cbfnav::solvers::testing {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// A valid paper-shaped problem for the mutations to break.
QpProblem ValidProblem() { return ConeEdgeProblem(); }

struct Mutation {
  const char* name;
  std::function<void(QpProblem*)> apply;
  const char* expected_message;  // the message names the field, the index and the value
};

const std::vector<Mutation>& Mutations() {
  static const std::vector<Mutation> mutations = {
      {"nan_in_u_nom", [](QpProblem* p) { p->u_nom[1] = kNaN; }, "u_nom[1] = nan is not finite"},
      {"inf_in_A", [](QpProblem* p) { p->A(0, 2) = kInf; }, "A[0][2] = inf is not finite"},
      {"nan_in_b", [](QpProblem* p) { p->b[0] = kNaN; }, "b[0] = nan is not finite"},
      {"inf_in_lo", [](QpProblem* p) { p->lo[0] = -kInf; }, "lo[0] = -inf is not finite"},
      {"nan_in_hi", [](QpProblem* p) { p->hi[2] = kNaN; }, "hi[2] = nan is not finite"},
      {"lo_above_hi",
       [](QpProblem* p) {
         p->lo[2] = 1.0;
         p->hi[2] = 0.0;
       },
       "lo[2] = 1 > hi[2] = 0"},
      {"lo_too_short", [](QpProblem* p) { p->lo.resize(2); }, "lo has 2 entries, expected 3"},
      {"hi_too_long",
       [](QpProblem* p) {
         p->hi.resize(4);
         p->hi.setConstant(0.1);
       },
       "hi has 4 entries, expected 3"},
      {"A_columns",
       [](QpProblem* p) {
         p->A.resize(1, 2);
         p->A.setOnes();
       },
       "A has 2 columns, expected 3"},
      {"A_rows_vs_b",
       [](QpProblem* p) {
         p->b.resize(2);
         p->b.setZero();
       },
       "A has 1 rows but b has 2 entries"},
      {"no_variables", [](QpProblem* p) { *p = QpProblem(0, 0); }, "u_nom is empty"},
  };
  return mutations;
}

using Param = std::tuple<BackendConfig, size_t>;
class BadInputTest : public ::testing::TestWithParam<Param> {};

TEST_P(BadInputTest, ReportsInvalidInputNamingTheField) {
  const BackendConfig& config = std::get<0>(GetParam());
  const Mutation& mutation = Mutations()[std::get<1>(GetParam())];
  const std::unique_ptr<QpSolver> solver = MakeQpSolver(config.id, config.options);
  QpProblem problem = ValidProblem();
  QpResult result;
  solver->Solve(problem, &result);  // a solved result first: the bad solve must reset it
  ASSERT_EQ(result.status, QpStatus::kSolved) << result.message;

  mutation.apply(&problem);
  solver->Solve(problem, &result);

  EXPECT_EQ(result.status, QpStatus::kInvalidInput);
  EXPECT_NE(result.message.find(mutation.expected_message), std::string::npos) << result.message;
  EXPECT_EQ(result.u.size(), problem.num_vars());
  EXPECT_EQ(result.objective, 0.0);
  EXPECT_EQ(result.iterations, 0);
  EXPECT_EQ(result.solver_id, config.id);
  EXPECT_EQ(ValidateQpProblem(problem), result.message);
}

INSTANTIATE_TEST_SUITE_P(EveryBackend, BadInputTest,
                         ::testing::Combine(::testing::ValuesIn(DefaultBackends()),
                                            ::testing::Range(size_t{0}, Mutations().size())),
                         [](const ::testing::TestParamInfo<Param>& info) {
                           return std::get<0>(info.param).label + "_" +
                                  Mutations()[std::get<1>(info.param)].name;
                         });

TEST(ValidateQpProblem, AcceptsAValidProblemAndAnEmptyRowSet) {
  EXPECT_EQ(ValidateQpProblem(ValidProblem()), "");
  QpProblem box_only = ValidProblem();
  box_only.A.resize(0, 3);
  box_only.b.resize(0);
  EXPECT_EQ(ValidateQpProblem(box_only), "");
}

// Test-only backends that misbehave in the ways Solve() must absorb.
class ScriptedSolver final : public QpSolver {
 public:
  explicit ScriptedSolver(std::function<void(const QpProblem&, QpResult*)> script)
      : script_(std::move(script)) {}
  std::string_view id() const override { return "scripted"; }

 protected:
  void DoSolve(const QpProblem& problem, QpResult* result) override { script_(problem, result); }

 private:
  std::function<void(const QpProblem&, QpResult*)> script_;
};

TEST(QpSolverSolve, MapsAnExceptionToSolverError) {
  ScriptedSolver solver([](const QpProblem&, QpResult*) { throw std::runtime_error("boom"); });
  const QpResult result = solver.Solve(ValidProblem());
  EXPECT_EQ(result.status, QpStatus::kSolverError);
  EXPECT_EQ(result.message, "scripted threw: boom");
}

TEST(QpSolverSolve, MapsANonStandardExceptionToSolverError) {
  ScriptedSolver solver([](const QpProblem&, QpResult*) { throw 42; });
  EXPECT_EQ(solver.Solve(ValidProblem()).status, QpStatus::kSolverError);
}

TEST(QpSolverSolve, RejectsASolvedAnswerThatBreaksARow) {
  // (0.1, 0, 0) gives A u = -0.1 < b = -0.05.
  ScriptedSolver solver([](const QpProblem&, QpResult* r) {
    r->u << 0.1, 0.0, 0.0;
    r->status = QpStatus::kSolved;
  });
  const QpResult result = solver.Solve(ValidProblem());
  EXPECT_EQ(result.status, QpStatus::kSolverError);
  EXPECT_NE(result.message.find("re-check failed: row 0"), std::string::npos) << result.message;
}

TEST(QpSolverSolve, RejectsASolvedAnswerOutsideTheBox) {
  ScriptedSolver solver([](const QpProblem&, QpResult* r) {
    r->u << 0.1, 0.0, -0.2;
    r->status = QpStatus::kSolved;
  });
  const QpResult result = solver.Solve(ValidProblem());
  EXPECT_EQ(result.status, QpStatus::kSolverError);
  EXPECT_NE(result.message.find("u[2] = -0.2 is outside [-0.1, 0.1]"), std::string::npos)
      << result.message;
}

TEST(QpSolverSolve, RejectsANonFiniteSolvedAnswer) {
  ScriptedSolver solver([](const QpProblem&, QpResult* r) {
    r->u << 0.1, kNaN, -0.05;
    r->status = QpStatus::kSolved;
  });
  EXPECT_EQ(solver.Solve(ValidProblem()).status, QpStatus::kSolverError);
}

TEST(QpSolverSolve, ClampsAnAnswerWithinToleranceOntoTheBox) {
  // The optimum (0.1, 0, -0.05), reported 1e-9 outside the box as interior-point codes do.
  ScriptedSolver solver([](const QpProblem&, QpResult* r) {
    r->u << 0.1 + 1e-9, 0.0, -0.05 - 1e-9;
    r->status = QpStatus::kSolved;
  });
  const QpResult result = solver.Solve(ValidProblem());
  ASSERT_EQ(result.status, QpStatus::kSolved) << result.message;
  EXPECT_EQ(result.u[0], 0.1);
  EXPECT_NEAR(result.objective, 0.9 * 0.9 + (0.05 + 1e-9) * (0.05 + 1e-9), 1e-15);
}

TEST(QpSolverSolve, PassesOtherStatusesThroughWithoutARecheck) {
  ScriptedSolver solver([](const QpProblem&, QpResult* r) {
    r->status = QpStatus::kIterationLimit;
    r->message = "ran out";
  });
  const QpResult result = solver.Solve(ValidProblem());
  EXPECT_EQ(result.status, QpStatus::kIterationLimit);
  EXPECT_EQ(result.message, "ran out");
  EXPECT_EQ(result.objective, 0.0);
}

TEST(QpStatusToString, NamesEveryStatus) {
  EXPECT_EQ(ToString(QpStatus::kNotSolved), "not_solved");
  EXPECT_EQ(ToString(QpStatus::kSolved), "solved");
  EXPECT_EQ(ToString(QpStatus::kInfeasible), "infeasible");
  EXPECT_EQ(ToString(QpStatus::kIterationLimit), "iteration_limit");
  EXPECT_EQ(ToString(QpStatus::kInvalidInput), "invalid_input");
  EXPECT_EQ(ToString(QpStatus::kUnsupported), "unsupported");
  EXPECT_EQ(ToString(QpStatus::kSolverError), "solver_error");
}

}  // namespace
}  // namespace cbfnav::solvers::testing
