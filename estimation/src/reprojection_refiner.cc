// Ceres refinement of a layout pose over all detected corners, and its covariance.

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <memory>

#include "pose_solvers.h"
#include "reprojection_residual.h"

namespace cbfnav::estimation::internal {
namespace {

double MicrosecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start)
      .count();
}

// Adds every corner's residual block to `problem` (quaternion on its manifold).
void BuildProblem(const Correspondences& c, const CameraModel& camera, ceres::LossFunction* loss,
                  Eigen::Quaterniond* q, Eigen::Vector3d* t, ceres::Problem* problem) {
  for (std::size_t i = 0; i < c.p_F.size(); ++i) {
    problem->AddResidualBlock(
        CornerReprojectionResidual::Create(c.p_F[i], c.uv_px[i], camera.intrinsics()), loss,
        q->coeffs().data(), t->data());
  }
  problem->SetManifold(q->coeffs().data(), new ceres::EigenQuaternionManifold);
}

// Corners whose residual at (q, t) is within `limit_px`.
std::vector<bool> Inliers(const Correspondences& c, const CameraModel& camera,
                          const Eigen::Quaterniond& q, const Eigen::Vector3d& t, double limit_px) {
  std::vector<bool> inlier(c.p_F.size(), false);
  for (std::size_t i = 0; i < c.p_F.size(); ++i) {
    const auto uv = camera.ProjectUnbounded(q * c.p_F[i] + t);
    inlier[i] = uv && (*uv - c.uv_px[i]).norm() <= limit_px;
  }
  return inlier;
}

Correspondences Select(const Correspondences& c, const std::vector<bool>& keep) {
  Correspondences out;
  for (std::size_t i = 0; i < c.p_F.size(); ++i) {
    if (!keep[i]) continue;
    out.p_F.push_back(c.p_F[i]);
    out.uv_px.push_back(c.uv_px[i]);
  }
  return out;
}

}  // namespace

RefinementResult RefinePose(const Correspondences& c, const CameraModel& camera,
                            const PoseCopt& initial, const PoseOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  RefinementResult result;
  Eigen::Quaterniond q = initial.q_Copt_F.normalized();
  Eigen::Vector3d t = initial.p_Copt_F;

  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = 1e-10;
  solver_options.gradient_tolerance = 1e-12;
  solver_options.parameter_tolerance = 1e-10;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  solver_options.num_threads = 1;

  // Plain least squares first: with inlier corners it is the maximum-likelihood pose and its
  // RMS can only be at or below PnP's. If a corner then lies beyond 3 Huber scales, the pose is
  // re-solved with the Huber loss (so the outliers stop pulling), the corners still beyond
  // 3 scales are dropped, and the inliers are fitted by least squares again: that last fit gives
  // the pose, the RMS and the covariance.
  const double outlier_px = 3.0 * options.huber_px;
  ceres::HuberLoss huber(options.huber_px);
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  auto problem = std::make_unique<ceres::Problem>(problem_options);
  BuildProblem(c, camera, nullptr, &q, &t, problem.get());
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, problem.get(), &summary);
  result.iterations = static_cast<int>(summary.iterations.size()) - 1;
  result.inlier.assign(c.p_F.size(), true);
  const std::vector<bool> first = Inliers(c, camera, q, t, outlier_px);
  if (summary.IsSolutionUsable() && std::find(first.begin(), first.end(), false) != first.end()) {
    result.robust = true;
    problem = std::make_unique<ceres::Problem>(problem_options);
    BuildProblem(c, camera, &huber, &q, &t, problem.get());
    ceres::Solve(solver_options, problem.get(), &summary);
    result.iterations += static_cast<int>(summary.iterations.size()) - 1;
    result.inlier = Inliers(c, camera, q, t, outlier_px);
    const Correspondences kept = Select(c, result.inlier);
    if (summary.IsSolutionUsable() && kept.p_F.size() >= 4) {
      problem = std::make_unique<ceres::Problem>(problem_options);
      BuildProblem(kept, camera, nullptr, &q, &t, problem.get());
      ceres::Solve(solver_options, problem.get(), &summary);
      result.iterations += static_cast<int>(summary.iterations.size()) - 1;
    }
  }
  result.solve_us = MicrosecondsSince(start);
  result.usable = summary.IsSolutionUsable() && q.coeffs().allFinite() && t.allFinite();
  result.pose = {q.normalized(), t};
  if (!result.usable || !options.compute_covariance) return result;

  const auto covariance_start = std::chrono::steady_clock::now();
  ceres::Covariance::Options covariance_options;
  covariance_options.algorithm_type = ceres::DENSE_SVD;
  covariance_options.null_space_rank = 0;  // rank-deficient: fail rather than pseudo-invert
  covariance_options.num_threads = 1;
  ceres::Covariance covariance(covariance_options);
  const double* q_block = q.coeffs().data();
  const double* t_block = t.data();
  std::vector<std::pair<const double*, const double*>> blocks{
      {q_block, q_block}, {q_block, t_block}, {t_block, t_block}};
  if (covariance.Compute(blocks, problem.get())) {
    // Tangent order [delta_q (3); p (3)]; Ceres' delta_q is half the rotation vector
    // (Plus(x, d) = [cos|d|, sin|d| d/|d|] * x), a left perturbation in Copt.
    Eigen::Matrix<double, 6, 6, Eigen::RowMajor> tangent;
    if (covariance.GetCovarianceMatrixInTangentSpace({q_block, t_block}, tangent.data())) {
      Eigen::Matrix<double, 6, 6> to_p_theta = Eigen::Matrix<double, 6, 6>::Zero();
      to_p_theta.block<3, 3>(0, 3).setIdentity();                        // p
      to_p_theta.block<3, 3>(3, 0) = 2.0 * Eigen::Matrix3d::Identity();  // theta = 2 delta_q
      const double sigma2 = options.corner_sigma_px * options.corner_sigma_px;
      result.covariance_Copt = sigma2 * to_p_theta * tangent * to_p_theta.transpose();
    }
  }
  result.covariance_us = MicrosecondsSince(covariance_start);
  return result;
}

}  // namespace cbfnav::estimation::internal
