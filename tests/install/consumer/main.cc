// Uses an installed cbfnav as a user would: a QP solved by backend name, a VCBF and its
// gradient, one image localized. Exits 1 naming the first check that failed.
#include <cmath>
#include <cstdio>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "cbfnav/core/barriers/barrier_registry.h"
#include "cbfnav/estimation/camera_model.h"
#include "cbfnav/estimation/marker_layout.h"
#include "cbfnav/estimation/marker_localizer.h"
#include "cbfnav/solvers/qp_solver_registry.h"

namespace {

int Fail(const char* what) {
  std::printf("FAILED: %s\n", what);
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) return Fail("usage: consumer IMAGE CAMERA_YAML LAYOUT_YAML");

  // The projection of u_nom = [1, 0, 0] onto {u : -u_x - u_z >= -0.05} in the 0.1 m/s box:
  // u = [0.1, 0, -0.05] (the VCBF at the cone's edge: full speed ahead and a climb).
  cbfnav::solvers::QpProblem qp(3, 1);
  qp.u_nom << 1.0, 0.0, 0.0;
  qp.A << -1.0, 0.0, -1.0;
  qp.b << -0.05;
  qp.lo.setConstant(-0.1);
  qp.hi.setConstant(0.1);
  for (const char* backend : {"analytic", "nlopt"}) {
    const auto solver = cbfnav::solvers::MakeQpSolver(backend);
    const cbfnav::solvers::QpResult result = solver->Solve(qp);
    std::printf("qp %s: %s u = [%.6f, %.6f, %.6f]\n", backend,
                std::string(cbfnav::solvers::ToString(result.status)).c_str(), result.u[0],
                result.u[1], result.u[2]);
    if (!result.ok() || (result.u - Eigen::Vector3d(0.1, 0.0, -0.05)).norm() > 1e-6) {
      return Fail("the QP's known answer");
    }
  }

  // The VCBF at the base 1 m below and 0.5 m behind the camera: its gradient against a
  // central difference.
  const auto vcbf = cbfnav::core::MakeBarrier("visual_locking");
  const Eigen::Vector3d p_D_W(-0.6, 0.0, 1.1);
  const cbfnav::core::BarrierEvaluation e = vcbf->Evaluate(p_D_W);
  Eigen::Vector3d fd;
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d step = Eigen::Vector3d::Zero();
    step[i] = 1e-6;
    fd[i] = (vcbf->Evaluate(p_D_W + step).h - vcbf->Evaluate(p_D_W - step).h) / 2e-6;
  }
  std::printf("vcbf: h_v = %.6f rad, dh/dp = [%.6f, %.6f, %.6f]\n", e.h, e.dh_dp[0], e.dh_dp[1],
              e.dh_dp[2]);
  // h_v = atan(1 / 0.5) - 90 deg + 25 deg = 0.6705 rad
  if (std::abs(e.h - (std::atan(2.0) - M_PI / 2 + 25.0 * M_PI / 180.0)) > 1e-12 ||
      (fd - e.dh_dp).norm() > 1e-6) {
    return Fail("the VCBF's value and gradient");
  }

  // One real photo localized.
  const cv::Mat image = cv::imread(argv[1], cv::IMREAD_GRAYSCALE);
  if (image.empty()) return Fail("reading the image");
  const cbfnav::estimation::CameraModel camera =
      cbfnav::estimation::LoadCameraYaml(argv[2], std::array<int, 2>{image.cols, image.rows});
  const cbfnav::estimation::MarkerLocalizer localizer(
      camera, {cbfnav::estimation::LoadLayoutYaml(argv[3])});
  const cbfnav::estimation::LocalizationFrame frame = localizer.Localize(image);
  if (frame.layouts.empty() || !frame.layouts[0].valid()) return Fail("localizing the image");
  const Eigen::Vector3d p = frame.layouts[0].p_Copt_F;
  std::printf("localized: %zu markers, layout at [%.3f, %.3f, %.3f] m from the camera\n",
              frame.detections.size(), p.x(), p.y(), p.z());
  std::printf("consumer: all checks passed\n");
  return 0;
}
