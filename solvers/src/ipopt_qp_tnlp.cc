#include "ipopt_qp_tnlp.h"

#include <algorithm>

namespace cbfnav::solvers::internal {

using Ipopt::Index;
using Ipopt::Number;

namespace {

// Ipopt reads bounds beyond +-nlp_upper_bound_inf (1e19 by default) as absent.
constexpr Number kNoUpperBound = 2e19;

void Store(Index size, const Number* values, Eigen::VectorXd* into) {
  if (into->size() != size) into->resize(size);
  std::copy(values, values + size, into->data());
}

}  // namespace

void IpoptQpTnlp::BeginSolve(const QpProblem* problem, double max_time_s) {
  problem_ = problem;
  finalized_ = false;
  stopped_for_time_ = false;
  deadline_ = std::chrono::steady_clock::now() +
              std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                  std::chrono::duration<double>(max_time_s));
}

bool IpoptQpTnlp::intermediate_callback(Ipopt::AlgorithmMode, Index, Number, Number, Number,
                                        Number, Number, Number, Number, Number, Index,
                                        const Ipopt::IpoptData*,
                                        Ipopt::IpoptCalculatedQuantities*) {
  stopped_for_time_ = std::chrono::steady_clock::now() >= deadline_;
  return !stopped_for_time_;
}

bool IpoptQpTnlp::get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                               IndexStyleEnum& index_style) {
  n = problem_->num_vars();
  m = problem_->num_rows();
  nnz_jac_g = n * m;  // dense A
  nnz_h_lag = n;      // 2 I: the rows are linear and add nothing
  index_style = C_STYLE;
  return true;
}

bool IpoptQpTnlp::get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                                  Number* g_u) {
  for (Index j = 0; j < n; ++j) {
    x_l[j] = problem_->lo[j];
    x_u[j] = problem_->hi[j];
  }
  for (Index i = 0; i < m; ++i) {
    g_l[i] = problem_->b[i];
    g_u[i] = kNoUpperBound;
  }
  return true;
}

bool IpoptQpTnlp::get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L,
                                     Number* z_U, Index m, bool init_lambda, Number* lambda) {
  const bool warm = HasWarmStart(n, m);
  if (init_x) {
    for (Index j = 0; j < n; ++j) {
      const Number start = warm ? warm_x_[j] : problem_->u_nom[j];
      x[j] = std::clamp(start, problem_->lo[j], problem_->hi[j]);
    }
  }
  if ((init_z || init_lambda) && !warm) return false;  // asked for multipliers we do not have
  if (init_z) {
    std::copy(z_lo_.data(), z_lo_.data() + n, z_L);
    std::copy(z_hi_.data(), z_hi_.data() + n, z_U);
  }
  if (init_lambda) std::copy(lambda_.data(), lambda_.data() + m, lambda);
  return true;
}

bool IpoptQpTnlp::eval_f(Index n, const Number* x, bool, Number& obj_value) {
  obj_value = 0.0;
  for (Index j = 0; j < n; ++j) {
    const Number d = x[j] - problem_->u_nom[j];
    obj_value += d * d;
  }
  return true;
}

bool IpoptQpTnlp::eval_grad_f(Index n, const Number* x, bool, Number* grad_f) {
  for (Index j = 0; j < n; ++j) grad_f[j] = 2.0 * (x[j] - problem_->u_nom[j]);
  return true;
}

bool IpoptQpTnlp::eval_g(Index n, const Number* x, bool, Index m, Number* g) {
  for (Index i = 0; i < m; ++i) {
    g[i] = 0.0;
    for (Index j = 0; j < n; ++j) g[i] += problem_->A(i, j) * x[j];
  }
  return true;
}

bool IpoptQpTnlp::eval_jac_g(Index n, const Number*, bool, Index m, Index, Index* iRow, Index* jCol,
                             Number* values) {
  Index k = 0;
  for (Index i = 0; i < m; ++i) {
    for (Index j = 0; j < n; ++j, ++k) {
      if (values == nullptr) {
        iRow[k] = i;
        jCol[k] = j;
      } else {
        values[k] = problem_->A(i, j);
      }
    }
  }
  return true;
}

bool IpoptQpTnlp::eval_h(Index n, const Number*, bool, Number obj_factor, Index, const Number*,
                         bool, Index, Index* iRow, Index* jCol, Number* values) {
  for (Index j = 0; j < n; ++j) {
    if (values == nullptr) {
      iRow[j] = j;
      jCol[j] = j;
    } else {
      values[j] = 2.0 * obj_factor;
    }
  }
  return true;
}

void IpoptQpTnlp::finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x,
                                    const Number* z_L, const Number* z_U, Index m, const Number*,
                                    const Number* lambda, Number, const Ipopt::IpoptData*,
                                    Ipopt::IpoptCalculatedQuantities*) {
  Store(n, x, &x_);
  finalized_ = true;
  // Only a converged point is a good next start; any other keeps the previous one.
  if (status != Ipopt::SUCCESS && status != Ipopt::STOP_AT_ACCEPTABLE_POINT) return;
  Store(n, x, &warm_x_);
  Store(n, z_L, &z_lo_);
  Store(n, z_U, &z_hi_);
  Store(m, lambda, &lambda_);
  has_solution_ = true;
}

}  // namespace cbfnav::solvers::internal
