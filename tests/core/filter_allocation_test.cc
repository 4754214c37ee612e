// The control step must not allocate. This binary counts every heap allocation at the malloc
// level, where Eigen's storage, operator new and the C libraries all end up: by interposing the
// malloc family (forwarding to glibc), or, in a sanitizer build, whose runtime owns malloc,
// through the sanitizer's allocation hooks. It checks that the counter sees allocations, that a
// warmed-up CBF-QP filter with the analytic backend makes none per call (one row and several),
// and that Ipopt and NLopt do allocate, as their headers say.
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <memory>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "cbfnav/core/barriers/descending_cbf.h"
#include "cbfnav/core/barriers/rect_fov_cbf.h"
#include "cbfnav/core/barriers/visual_locking_cbf.h"
#include "cbfnav/core/filters/cbf_qp_filter.h"
#include "cbfnav/solvers/qp_solver_registry.h"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define CBFNAV_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define CBFNAV_SANITIZED 1
#endif
#endif

namespace {
std::atomic<long> g_allocations{0};
void Count() { g_allocations.fetch_add(1, std::memory_order_relaxed); }
int* volatile g_escape = nullptr;  // keeps the compiler from eliding a new/delete pair
}  // namespace

#ifdef CBFNAV_SANITIZED
#include <sanitizer/allocator_interface.h>

namespace {
void OnMalloc(const volatile void*, std::size_t) { Count(); }
void OnFree(const volatile void*) {}  // the runtime wants both hooks
[[maybe_unused]] const int g_hooks_installed =
    __sanitizer_install_malloc_and_free_hooks(&OnMalloc, &OnFree);
}  // namespace
#else
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* pointer);

void* malloc(std::size_t size) noexcept {
  Count();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  Count();
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) noexcept {
  Count();
  return __libc_realloc(pointer, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  Count();
  return __libc_memalign(alignment, size);
}
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  Count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** pointer, std::size_t alignment, std::size_t size) noexcept {
  Count();
  *pointer = __libc_memalign(alignment, size);
  return *pointer == nullptr ? 12 /* ENOMEM */ : 0;
}
void free(void* pointer) noexcept { __libc_free(pointer); }
}
#endif

namespace cbfnav::core {
namespace {

// Heap allocations made by `run`.
template <typename Run>
long AllocationsOf(Run run) {
  const long before = g_allocations.load();
  run();
  return g_allocations.load() - before;
}

TEST(AllocationCounter, SeesEigenStorageAndOperatorNew) {
  // The counter itself can fail: Eigen's dynamic storage is malloc'ed, not new'ed.
  EXPECT_GE(AllocationsOf([] {
              Eigen::VectorXd v(100);
              v.setOnes();
              volatile double sum = v.sum();
              (void)sum;
            }),
            1);
  EXPECT_GE(AllocationsOf([] {
              g_escape = new int(3);
              delete g_escape;
            }),
            1);
}

// A rect-FOV-like request (issue 13): the descending barrier's row and four image-edge rows
// through a cone around the target, |x| <= z tan a, |y| <= z tan b as rows on the velocity, plus
// `extra` more of them for m = 9.
void AddImageEdgeRows(int count, double s, FilterRequest* request) {
  const double tan_a = 0.6;
  const double tan_b = 0.4;
  const Eigen::Vector3d p(0.1 + 0.05 * s, -0.05, 1.2);  // the marker in the camera frame
  const Eigen::Vector3d rows[4] = {{-1.0, 0.0, tan_a}, {1.0, 0.0, tan_a},
                                   {0.0, -1.0, tan_b}, {0.0, 1.0, tan_b}};
  for (int i = 0; i < count; ++i) {
    // h = row . p >= 0 with p' = -u: the condition -row . u >= -alpha h.
    const Eigen::Vector3d& row = rows[i % 4];
    request->extra_rows.push_back({-row, -2.0 * row.dot(p) * (1.0 + 0.1 * (i / 4))});
  }
}

TEST(CbfQpFilter, AnalyticBackendAllocatesNothingPerCall) {
  CbfQpFilter filter(solvers::MakeQpSolver("analytic"));
  const VisualLockingCbf vcbf;
  const DescendingCbf dcbf({.K1 = 120.6, .K2 = 4.2, .K3 = 0.35});
  FilterRequest request;
  FilterResult result;
  request.alpha = 5.0;
  int multi_row_steps = 0;

  const auto run = [&](int calls) {
    for (int i = 0; i < calls; ++i) {
      const double s = 0.01 * (i % 100);
      request.extra_rows.clear();
      request.barrier = (i % 2 == 0) ? static_cast<const BarrierFunction*>(&vcbf) : &dcbf;
      request.p = (i % 2 == 0) ? Eigen::Vector3d(-0.2 - s, 0.1, 1.0) : Eigen::Vector3d(s, 0, -0.4);
      request.u_nom = Eigen::Vector3d(1.0, 0.2 - s, 0.5);
      if (i % 3 == 1) AddImageEdgeRows(4, s, &request);  // m = 5
      if (i % 3 == 2) AddImageEdgeRows(8, s, &request);  // m = 9
      filter.Filter(request, &result);
      ASSERT_TRUE(result.status == FilterStatus::kFiltered ||
                  result.status == FilterStatus::kRelaxed)
          << result.message;
      multi_row_steps += result.iterations > 0;
    }
  };
  run(100);  // warm-up: sizes the workspaces
  EXPECT_EQ(AllocationsOf([&] { run(10000); }), 0);
  EXPECT_GT(multi_row_steps, 100);  // the dual active-set method ran, not only the closed form
}

TEST(CbfQpFilter, TheSixteenRowsOfTheRectangularViewAllocateNothingPerCall) {
  CbfQpFilter filter(solvers::MakeQpSolver("analytic"));
  const RectFovCbf fov;
  FilterRequest request;
  FilterResult result;
  request.barrier = &fov;
  request.alpha = 5.0;
  request.h_margin = 0.05;
  request.disturbance_mps = 0.02;
  request.context.omega_D = {0.02, -0.1, 0.05};
  const auto run = [&](int calls) {
    for (int i = 0; i < calls; ++i) {
      const double s = 0.004 * (i % 100);
      request.context.R_D_B =
          Eigen::AngleAxisd(0.05 - 0.001 * (i % 100), Eigen::Vector3d::UnitY()).toRotationMatrix();
      request.p = Eigen::Vector3d(0.2 + s, 0.05, 1.8);
      request.u_nom = Eigen::Vector3d(-0.1, 0.05 - 0.001 * (i % 100), 0.0);
      filter.Filter(request, &result);
      ASSERT_EQ(result.rows.size(), 16);
      ASSERT_TRUE(result.status == FilterStatus::kFiltered ||
                  result.status == FilterStatus::kRelaxed)
          << result.message;
    }
  };
  run(100);  // warm-up
  EXPECT_EQ(AllocationsOf([&] { run(10000); }), 0);
}

class IterativeBackendAllocation : public ::testing::TestWithParam<std::string> {};

TEST_P(IterativeBackendAllocation, AllocatesInEverySolveAsItsHeaderSays) {
  CbfQpFilter filter(solvers::MakeQpSolver(GetParam()));
  const DescendingCbf dcbf({.K1 = 120.6, .K2 = 4.2, .K3 = 0.35});
  FilterRequest request;
  request.barrier = &dcbf;
  request.alpha = 3.5;
  request.p = Eigen::Vector3d(0.05, 0.0, -0.6);
  request.u_nom = Eigen::Vector3d(0.3, 0.1, 0.5);
  FilterResult result;
  filter.Filter(request, &result);  // warm-up
  ASSERT_EQ(result.status, FilterStatus::kFiltered) << result.message;
  EXPECT_GT(AllocationsOf([&] { filter.Filter(request, &result); }), 0);
}

INSTANTIATE_TEST_SUITE_P(Backends, IterativeBackendAllocation, ::testing::Values("ipopt", "nlopt"));

}  // namespace
}  // namespace cbfnav::core
