#pragma once

// The QP as an Ipopt TNLP (internal header: the only place besides ipopt_qp_solver.cc that sees
// Ipopt's headers).

#include <chrono>

#include <Eigen/Core>
#include <IpTNLP.hpp>

#include "cbfnav/solvers/qp_problem.h"

namespace cbfnav::solvers::internal {

/// minimize ||x - u_nom||^2 s.t. b <= A x (g_u = +inf), lo <= x <= hi, in Ipopt's TNLP form.
/// Remembers the last solution and multipliers, and offers them as the next starting point.
class IpoptQpTnlp final : public Ipopt::TNLP {
 public:
  /// Sets the problem of the next solve (it must outlive that solve) and its wall-time limit.
  void BeginSolve(const QpProblem* problem, double max_time_s);
  /// Drops the problem pointer once the solve is over.
  void EndSolve() { problem_ = nullptr; }
  /// Whether the last solve was stopped (User_Requested_Stop) because its wall time ran out.
  bool stopped_for_time() const { return stopped_for_time_; }
  /// Whether Ipopt has handed back a point (finalize_solution) since BeginSolve.
  bool finalized() const { return finalized_; }
  /// Whether a converged solution and its multipliers of the same shape (n, m) are stored.
  bool HasWarmStart(int n, int m) const {
    return has_solution_ && warm_x_.size() == n && lambda_.size() == m;
  }
  /// The point of the last finalize_solution, converged or not.
  const Eigen::VectorXd& x() const { return x_; }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override;
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override;
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number* z_L, Ipopt::Number* z_U, Ipopt::Index m, bool init_lambda,
                          Ipopt::Number* lambda) override;
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x,
              Ipopt::Number& obj_value) override;
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x,
                   Ipopt::Number* grad_f) override;
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m,
              Ipopt::Number* g) override;
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m,
                  Ipopt::Index nele_jac, Ipopt::Index* iRow, Ipopt::Index* jCol,
                  Ipopt::Number* values) override;
  bool eval_h(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number obj_factor,
              Ipopt::Index m, const Ipopt::Number* lambda, bool new_lambda, Ipopt::Index nele_hess,
              Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override;
  /// Stops the solve (Ipopt then returns User_Requested_Stop) once max_time_s of wall time has
  /// passed since BeginSolve.
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Ipopt::Index iter, Ipopt::Number obj_value,
                             Ipopt::Number inf_pr, Ipopt::Number inf_du, Ipopt::Number mu,
                             Ipopt::Number d_norm, Ipopt::Number regularization_size,
                             Ipopt::Number alpha_du, Ipopt::Number alpha_pr, Ipopt::Index ls_trials,
                             const Ipopt::IpoptData* ip_data,
                             Ipopt::IpoptCalculatedQuantities* ip_cq) override;
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index m,
                         const Ipopt::Number* g, const Ipopt::Number* lambda,
                         Ipopt::Number obj_value, const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities* ip_cq) override;

 private:
  const QpProblem* problem_ = nullptr;
  bool has_solution_ = false;
  bool finalized_ = false;
  bool stopped_for_time_ = false;
  std::chrono::steady_clock::time_point deadline_;
  Eigen::VectorXd x_;                              // the last point Ipopt returned
  Eigen::VectorXd warm_x_, z_lo_, z_hi_, lambda_;  // the last converged one, with multipliers
};

}  // namespace cbfnav::solvers::internal
