#include "known_answers.h"

#include <initializer_list>

namespace cbfnav::solvers::testing {
namespace {

Eigen::VectorXd V(std::initializer_list<double> values) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

// Rows of A, each given as a list.
Eigen::MatrixXd Rows(int n, std::initializer_list<std::initializer_list<double>> rows) {
  Eigen::MatrixXd a(static_cast<Eigen::Index>(rows.size()), n);
  Eigen::Index i = 0;
  for (const auto& row : rows) a.row(i++) = V(row).transpose();
  return a;
}

QpProblem Problem(const Eigen::VectorXd& u_nom, const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                  double box) {
  QpProblem p;
  p.u_nom = u_nom;
  p.A = a;
  p.b = b;
  p.lo = Eigen::VectorXd::Constant(u_nom.size(), -box);
  p.hi = Eigen::VectorXd::Constant(u_nom.size(), box);
  return p;
}

KnownAnswer Solved(std::string name, QpProblem problem, Eigen::VectorXd u) {
  return {std::move(name), std::move(problem), QpStatus::kSolved, std::move(u)};
}

KnownAnswer WithoutInterior(std::string name, QpProblem problem, Eigen::VectorXd u) {
  KnownAnswer known = Solved(std::move(name), std::move(problem), std::move(u));
  known.without_interior = true;
  return known;
}

KnownAnswer Infeasible(std::string name, QpProblem problem, bool single_row_certificate) {
  return {std::move(name), std::move(problem), QpStatus::kInfeasible, Eigen::VectorXd(),
          single_row_certificate};
}

std::vector<KnownAnswer> Build() {
  constexpr double kBox = 0.1;  // the paper's v_m = 0.1 m/s
  std::vector<KnownAnswer> cases;

  // u_nom is inside the box and a . u_nom = 0.05 >= -1: u = u_nom.
  cases.push_back(Solved("constraint_inactive",
                         Problem(V({0.05, -0.02, 0.03}), Rows(3, {{1, 0, 0}}), V({-1}), kBox),
                         V({0.05, -0.02, 0.03})));

  // a . 0 = 0 < 0.1. Projection onto the plane: u = t a with a . a t = 2 t = 0.1, t = 0.05:
  // u = (0.05, 0.05, 0), inside the box; mu = 2 t = 0.1 >= 0.
  cases.push_back(Solved("constraint_active",
                         Problem(V({0, 0, 0}), Rows(3, {{1, 1, 0}}), V({0.1}), kBox),
                         V({0.05, 0.05, 0})));

  // u(t) = clip(t (1, 2, 0)): a . u = 5 t until u_y = 2 t reaches 0.1 at t = 0.05 (a . u =
  // 0.25 < 0.27); then only u_x moves, a . u = t + 0.2 = 0.27 at t = 0.07: u = (0.07, 0.1, 0).
  // KKT: 2 u = (0.14, 0.2, 0) = 0.14 a - nu_hi e_y with nu_hi = 0.08 >= 0.
  cases.push_back(Solved("active_with_box_clipping",
                         Problem(V({0, 0, 0}), Rows(3, {{1, 2, 0}}), V({0.27}), kBox),
                         V({0.07, 0.1, 0})));

  // The paper's a-priori 1 m/s: clip gives (0.1, 0, 0), where a . u = 0 >= -0.5.
  cases.push_back(Solved("nominal_outside_box_inactive",
                         Problem(V({1, 0, 0}), Rows(3, {{0, 0, 1}}), V({-0.5}), kBox),
                         V({0.1, 0, 0})));

  // At the VCBF cone's edge (z down): u(t) = clip(1 - t, 0, -t). u_x stays at 0.1 until
  // t = 0.9; a . u = -0.1 + t = -0.05 at t = 0.05: full speed ahead and a 0.05 m/s climb.
  // KKT: 2 (u - u_nom) = (-1.8, 0, -0.1) = 0.1 a - nu_hi e_x with nu_hi = 1.7 >= 0.
  cases.push_back(Solved("nominal_outside_box_active",
                         Problem(V({1, 0, 0}), Rows(3, {{-1, 0, -1}}), V({-0.05}), kBox),
                         V({0.1, 0, -0.05})));

  // The approach phase's DCBF (K2 = 0) has gradient (0, 0, -1): only z moves, z <= -0.05.
  cases.push_back(Solved("row_with_zero_entries",
                         Problem(V({0.05, 0.08, -0.02}), Rows(3, {{0, 0, -1}}), V({0.05}), kBox),
                         V({0.05, 0.08, -0.05})));

  // The filter's relaxed bound: b = sup over the box = 0.1 + 0.1 = 0.2 leaves only the face
  // u_x = 0.1, u_y = -0.1; u_z is free there and keeps its nominal 0.03.
  cases.push_back(WithoutInterior("relaxed_bound_at_box_sup",
                         Problem(V({0.05, -0.02, 0.03}), Rows(3, {{1, -1, 0}}), V({0.2}), kBox),
                         V({0.1, -0.1, 0.03})));

  // Same with coefficients whose sup 0.5 * 0.1 + 0.25 * 0.1 = 0.075 need not round to the
  // literal 0.075: the face u_x = 0.1, u_y = -0.1 with u_z = -0.04 free.
  cases.push_back(
      WithoutInterior("relaxed_bound_rounded",
             Problem(V({0.3, 0.2, -0.04}), Rows(3, {{0.5, -0.25, 0}}), V({0.075}), kBox),
             V({0.1, -0.1, -0.04})));

  // sup over the box is 0.2 < 0.25.
  cases.push_back(
      Infeasible("infeasible_above_box_sup",
                 Problem(V({0.05, -0.02, 0.03}), Rows(3, {{1, -1, 0}}), V({0.25}), kBox),
                 /*single_row_certificate=*/true));

  // A zero row reads 0 >= b: with b = 0 it always holds, so u = clip(u_nom).
  cases.push_back(Solved("zero_row_feasible",
                         Problem(V({0.3, -0.05, 0}), Rows(3, {{0, 0, 0}}), V({0}), kBox),
                         V({0.1, -0.05, 0})));

  // ... with b = 0.01 it never holds.
  cases.push_back(Infeasible("zero_row_infeasible",
                             Problem(V({0.3, -0.05, 0}), Rows(3, {{0, 0, 0}}), V({0.01}), kBox),
                             /*single_row_certificate=*/true));

  // u_y is fixed at 0 (lo = hi). u_x = u_z = 0.05 + t with 2 (0.05 + t) = 0.15: t = 0.025.
  {
    QpProblem p = Problem(V({0.05, 0.05, 0.05}), Rows(3, {{1, 1, 1}}), V({0.15}), kBox);
    p.lo[1] = 0.0;
    p.hi[1] = 0.0;
    cases.push_back(Solved("fixed_coordinate", p, V({0.075, 0, 0.075})));
  }

  // m = 0: the box projection.
  cases.push_back(Solved(
      "box_only", Problem(V({0.3, -0.05, -2}), Eigen::MatrixXd(0, 3), Eigen::VectorXd(0), kBox),
      V({0.1, -0.05, -0.1})));

  // m = 2, both active: x + y = 0.1 and x - y = 0.1 give (0.1, 0, 0), inside the +-0.2 box;
  // 2 u = (0.2, 0, 0) = 0.1 (1, 1, 0) + 0.1 (1, -1, 0), both multipliers 0.1 >= 0.
  cases.push_back(Solved(
      "two_rows_both_active",
      Problem(V({0, 0, 0}), Rows(3, {{1, 1, 0}, {1, -1, 0}}), V({0.1, 0.1}), 0.2), V({0.1, 0, 0})));

  // m = 2, one active: x >= 0.05 moves x; y >= -1 holds at u_nom.
  cases.push_back(
      Solved("two_rows_one_active",
             Problem(V({0, 0.02, 0}), Rows(3, {{1, 0, 0}, {0, 1, 0}}), V({0.05, -1}), kBox),
             V({0.05, 0.02, 0})));

  // m = 2, decoupled: row 0 is active_with_box_clipping's (0.07, 0.1) in (x, y), row 1 moves z
  // to 0.05.
  cases.push_back(
      Solved("two_rows_with_box_clipping",
             Problem(V({0, 0, 0}), Rows(3, {{1, 2, 0}, {0, 0, 1}}), V({0.27, 0.05}), kBox),
             V({0.07, 0.1, 0.05})));

  // m = 3: clip(u_nom) = (0.1, 0.1, 0.1) breaks x <= 0.05 and y + z <= 0.1. With both active,
  // x = 0.5 - mu_0 / 2 = 0.05 (mu_0 = 0.9) and y = z = 0.5 - mu_1 / 2 with y + z = 0.1
  // (mu_1 = 0.9): u = (0.05, 0.05, 0.05); row 2, x + y = 0.1 >= 0, is inactive.
  cases.push_back(Solved("three_rows",
                         Problem(V({0.5, 0.5, 0.5}), Rows(3, {{-1, 0, 0}, {0, -1, -1}, {1, 1, 0}}),
                                 V({-0.05, -0.1, 0}), kBox),
                         V({0.05, 0.05, 0.05})));

  // x >= 0.05, y >= 0.05 and x + y <= 0.05 cannot hold together, though each row alone can.
  cases.push_back(Infeasible("three_rows_jointly_infeasible",
                             Problem(V({0, 0, 0}), Rows(3, {{1, 0, 0}, {0, 1, 0}, {-1, -1, 0}}),
                                     V({0.05, 0.05, -0.05}), kBox),
                             /*single_row_certificate=*/false));

  // n = 5, m = 2, box [-1, 1]: with u_0 at hi and both rows active, u = (1, t, t, t, 0) where
  // the sum 1 + 3 t = 1.3 gives t = mu_0 / 2 = 0.1, and u_4 = -0.5 + t + mu_1 / 2 = 0 gives
  // mu_1 = 0.8 >= 0; at u_0: 2 (1 - 2) = mu_0 - nu_hi, nu_hi = 2.2 >= 0.
  cases.push_back(Solved(
      "five_variables_two_rows",
      Problem(V({2, 0, 0, 0, -0.5}), Rows(5, {{1, 1, 1, 1, 1}, {0, 0, 0, 0, 1}}), V({1.3, 0}), 1.0),
      V({1, 0.1, 0.1, 0.1, 0})));

  // Degenerate several-row cases (issue 13), n = 2 on [-1, 1]^2 unless said otherwise.
  // x >= 0.5 twice, then 2 x >= 1.6 (the same normal, scaled): the projection of 0 is (0.8, 0).
  cases.push_back(Solved("duplicate_rows_tighter_bound",
                         Problem(V({0, 0}), Rows(2, {{1, 0}, {1, 0}, {2, 0}}), V({0.5, 0.5, 1.6}), 1),
                         V({0.8, 0})));

  // x >= 0.5, y >= 0.5 and their sum x + y >= 1: the corner (0.5, 0.5), where all three rows are
  // active but only two normals are independent (2 u = (1, 1) = 1 (1, 0) + 1 (0, 1)).
  cases.push_back(Solved("dependent_row_implied",
                         Problem(V({0, 0}), Rows(2, {{1, 0}, {0, 1}, {1, 1}}), V({0.5, 0.5, 1}), 1),
                         V({0.5, 0.5})));

  // x >= 0.5, y >= 0.5, but -x - y >= -0.9: each row holds somewhere in the box, together they
  // ask x + y >= 1 and x + y <= 0.9 (Farkas: the third normal is -1 times the sum of the others).
  cases.push_back(Infeasible(
      "dependent_row_contradicts",
      Problem(V({0, 0}), Rows(2, {{1, 0}, {0, 1}, {-1, -1}}), V({0.5, 0.5, -0.9}), 1),
      /*single_row_certificate=*/false));

  // x + y >= 2 is the sup over the box: only the corner (1, 1); x - y >= -5 is slack there.
  cases.push_back(WithoutInterior(
      "row_at_sup_beside_another",
      Problem(V({-0.3, 0.2}), Rows(2, {{1, 1}, {1, -1}}), V({2, -5}), 1), V({1, 1})));

  // 0 . u >= 0 always holds: the answer is the other row's, x >= 0.4.
  cases.push_back(Solved("zero_row_beside_another",
                         Problem(V({0, 0.3}), Rows(2, {{0, 0}, {1, 0}}), V({0, 0.4}), 1),
                         V({0.4, 0.3})));

  // ... 0 . u >= 0.1 never does.
  cases.push_back(Infeasible("zero_row_infeasible_beside_another",
                             Problem(V({0, 0.3}), Rows(2, {{0, 0}, {1, 0}}), V({0.1, 0.4}), 1),
                             /*single_row_certificate=*/true));

  // y fixed at 0.25 (lo = hi): x + y >= 1 needs x = 0.75; x - y >= -2 is slack.
  {
    QpProblem p = Problem(V({0, 0}), Rows(2, {{1, 1}, {1, -1}}), V({1, -2}), 1);
    p.lo[1] = p.hi[1] = 0.25;
    cases.push_back(Solved("fixed_coordinate_two_rows", p, V({0.75, 0.25})));
  }

  // Five rows like a rectangular field of view's four edges and a descent limit, n = 3 in the
  // paper's box: u_x <= 0.02, u_x >= -0.05, u_y <= 0.03, u_y >= -0.1, u_z <= 0. From
  // u_nom = (1, 0.5, 0.2) each upper row clips its coordinate: (0.02, 0.03, 0).
  cases.push_back(Solved("five_rows_like_a_field_of_view",
                         Problem(V({1, 0.5, 0.2}),
                                 Rows(3, {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}}),
                                 V({-0.02, -0.05, -0.03, -0.1, 0}), kBox),
                         V({0.02, 0.03, 0})));
  return cases;
}

}  // namespace

const std::vector<KnownAnswer>& KnownAnswers() {
  static const std::vector<KnownAnswer> cases = Build();
  return cases;
}

}  // namespace cbfnav::solvers::testing
