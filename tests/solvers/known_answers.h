#pragma once

// THE table of known-answer QPs, shared by every backend's test.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "cbfnav/solvers/qp_problem.h"
#include "cbfnav/solvers/qp_result.h"

namespace cbfnav::solvers::testing {

struct KnownAnswer {
  std::string name;
  QpProblem problem;
  QpStatus status;    ///< kSolved or kInfeasible
  Eigen::VectorXd u;  ///< the optimum, derived by hand in known_answers.cc (when kSolved)
  /// For kInfeasible: whether a single row is unreachable over the box (a certificate every
  /// backend checks), rather than the rows being only jointly infeasible.
  bool single_row_certificate = false;
  /// A row at exactly its sup over the box: the feasible set has no interior.
  bool without_interior = false;
};

const std::vector<KnownAnswer>& KnownAnswers();

}  // namespace cbfnav::solvers::testing
