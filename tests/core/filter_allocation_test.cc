// The control step must not allocate: this binary counts every global operator new and checks
// that a warmed-up CBF-QP filter with the analytic backend makes none per call.
#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "cbfnav/core/barriers/descending_cbf.h"
#include "cbfnav/core/barriers/visual_locking_cbf.h"
#include "cbfnav/core/filters/cbf_qp_filter.h"
#include "cbfnav/solvers/qp_solver_registry.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace cbfnav::core {
namespace {

TEST(CbfQpFilter, AnalyticBackendAllocatesNothingPerCall) {
  CbfQpFilter filter(solvers::MakeQpSolver("analytic"));
  const VisualLockingCbf vcbf;
  const DescendingCbf dcbf({.K1 = 120.6, .K2 = 4.2, .K3 = 0.35});
  FilterRequest request;
  FilterResult result;
  request.alpha = 5.0;

  const auto run = [&](int calls) {
    for (int i = 0; i < calls; ++i) {
      const double s = 0.01 * (i % 100);
      request.barrier = (i % 2 == 0) ? static_cast<const BarrierFunction*>(&vcbf) : &dcbf;
      request.p = (i % 2 == 0) ? Eigen::Vector3d(-0.2 - s, 0.1, 1.0) : Eigen::Vector3d(s, 0, -0.4);
      request.u_nom = Eigen::Vector3d(1.0, 0.2 - s, 0.5);
      filter.Filter(request, &result);
      ASSERT_NE(result.status, FilterStatus::kHold) << result.message;
    }
  };
  run(100);  // warm-up: sizes the workspaces
  const long before = g_allocations.load();
  run(10000);
  EXPECT_EQ(g_allocations.load() - before, 0);
}

}  // namespace
}  // namespace cbfnav::core
