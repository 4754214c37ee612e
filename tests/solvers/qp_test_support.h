#pragma once

// Shared helpers of the solver tests: an independent KKT check and seeded random problems.

#include <random>
#include <string>

#include <Eigen/Core>

#include "cbfnav/solvers/qp_problem.h"
#include "cbfnav/solvers/qp_result.h"

namespace cbfnav::solvers::testing {

/// Builds a problem from initializer lists (A row by row).
QpProblem MakeProblem(const Eigen::VectorXd& u_nom, const Eigen::MatrixXd& A,
                      const Eigen::VectorXd& b, const Eigen::VectorXd& lo,
                      const Eigen::VectorXd& hi);

/// The paper's filter at the VCBF cone's edge (known_answers.cc, nominal_outside_box_active):
/// u_nom = (1, 0, 0), row -u_x - u_z >= -0.05, box +-0.1; the optimum is (0.1, 0, -0.05).
QpProblem ConeEdgeProblem();

/// Checks the KKT conditions of minimize ||u - u_nom||^2 s.t. A u >= b, lo <= u <= hi at u,
/// without any solver code: primal feasibility (relative tolerance 1e-7), then stationarity
/// 2 (u - u_nom) = A^T mu + nu_lo - nu_hi with mu, nu >= 0 supported only on constraints that
/// are active within 1e-6 (so complementarity holds by construction, and is checked), the
/// multipliers recovered by exhaustive non-negative least squares over the active gradients
/// (some non-negative solution, if one exists, has linearly independent support).
/// Returns an empty string when u is a KKT point, otherwise what fails.
std::string CheckKkt(const QpProblem& problem, const Eigen::VectorXd& u);

/// Paper-shaped: n = 3, m = 1, a velocity box around +-0.1 m/s, |u_nom| up to 1.5 m/s (the
/// paper's a-priori velocity is 1 m/s), a row like the VCBF's or DCBF's gradient (sometimes
/// with zero entries, e.g. the approach phase's [0, 0, -1]), b placed anywhere from trivially
/// inactive through active to exactly the box's sup (the relaxed case) and a little above it
/// (infeasible).
QpProblem RandomPaperProblem(std::mt19937_64* rng);

/// General: n in [1, 5], m in [0, 3], random boxes, rows and bounds chosen so that a random
/// point of the box is feasible (some rows tight there), u_nom anywhere.
QpProblem RandomGeneralProblem(std::mt19937_64* rng);

/// Several rows on the filter's n = 3: m in [2, 9], a box of +-0.1 m/s (sometimes uneven),
/// |u_nom| up to 1.5 m/s, rows of very different lengths (1e-2 to 10) through a random point of
/// the box, so every problem is feasible; some rows tight there, some slack, and now and then a
/// duplicate row, a scaled duplicate or a row that is a combination of two others.
QpProblem RandomMultiRowProblem(std::mt19937_64* rng);

/// The degenerate cases an active-set method must get right, n in [1, 4], m in [2, 6]: rows at
/// exactly their sup over the box, duplicate rows with other bounds, dependent rows, zero rows
/// (b = 0 or b > 0), fixed coordinates (lo = hi), rows that are only jointly infeasible.
/// Feasible or not: the exhaustive enumeration decides.
QpProblem RandomDegenerateProblem(std::mt19937_64* rng);

/// The exhaustive enumeration of active-set candidates (active_set_reference.h), an oracle that
/// shares no code with the backends: kSolved (u set) or kInfeasible.
QpStatus SolveByEnumeration(const QpProblem& problem, Eigen::VectorXd* u);

}  // namespace cbfnav::solvers::testing
