// Solve time of every QP backend on fixed, seeded problem sets, all in one run:
//  - paper-shaped (n = 3, m = 1, box +-0.1 m/s, |u_nom| about 1 m/s, rows from the VCBF's and
//    DCBF's gradients): a mixed set (half the rows active) and an inactive-only set;
//  - filter-shaped with several rows (issue 13), m = 5 and m = 9: four image-edge rows per
//    protected point (half-spaces of the cone |x| <= z tan a, |y| <= z tan b, as rows on the
//    velocity) plus a DCBF row, box +-0.1 m/s ("rect5", "rect9");
//  - random multi-row problems, m = 5 and m = 9, rows through a random point of the box
//    ("random5", "random9").
//
// With no arguments it runs 5 repetitions of each benchmark (Google Benchmark then reports the
// mean, median, stddev and a p99 across repetitions) and ends with a comparison table: median
// time per solve (wall and CPU), a per-solve p99, the ratio to analytic through Solve() and to
// analytic's kernel (SolveValidated, what Solve() wraps), heap allocations per solve, iterations
// and the targets of issues 2, 11 and 13. Each benchmark checks every answer of its timed loop
// against analytic's afterwards (SkipWithError on any failure), so a failed solve cannot look
// fast.
//
// Timing: Google Benchmark's time is the mean over a timed loop that cycles through the set, one
// solve per iteration. The counters median_ns and p99_ns are per-solve times over one pass
// through the set, read from the CPU's time-stamp counter around each solve minus the counter's
// own cost (measured at start-up), because steady_clock costs ~25 ns here, as much as a solve.
//
// Allocator: by default the process keeps freed memory (mallopt M_MMAP_MAX = 0,
// M_TRIM_THRESHOLD = -1), as a real-time control process configures glibc; otherwise every
// MUMPS factorization inside Ipopt maps and faults in fresh pages. --default_malloc skips it.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <malloc.h>
#include <map>
#include <memory>
#include <new>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <vector>
#include <x86intrin.h>

#include <benchmark/benchmark.h>

#include "cbfnav/solvers/analytic_qp_solver.h"
#include "cbfnav/solvers/qp_solver_registry.h"

// ---------------------------------------------------------------------------------------------
// Allocation counting. Eigen allocates with malloc, not operator new, so both are counted: the
// global operator new (replaced below) and the malloc family (interposed, forwarding to glibc).
namespace {
std::atomic<long> g_allocations{0};
}  // namespace

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void __libc_free(void* pointer);

void* malloc(std::size_t size) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(pointer, size);
}
void free(void* pointer) noexcept { __libc_free(pointer); }
}

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* pointer = __libc_malloc(size == 0 ? 1 : size)) return pointer;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* pointer) noexcept { __libc_free(pointer); }
void operator delete[](void* pointer) noexcept { __libc_free(pointer); }
void operator delete(void* pointer, std::size_t) noexcept { __libc_free(pointer); }
void operator delete[](void* pointer, std::size_t) noexcept { __libc_free(pointer); }

namespace {

using cbfnav::solvers::AnalyticQpSolver;
using cbfnav::solvers::QpProblem;
using cbfnav::solvers::QpResult;
using cbfnav::solvers::QpSolver;
using cbfnav::solvers::QpStatus;

constexpr int kProblemsPerSet = 256;
constexpr double kBox = 0.1;         // the paper's v_m, m/s
constexpr double kAgreement = 1e-6;  // every answer within this of analytic's
constexpr int kDefaultRepetitions = 5;

// ---------------------------------------------------------------------------------------------
// Time-stamp counter, calibrated against steady_clock once.
inline std::uint64_t Ticks() {
  _mm_lfence();
  const std::uint64_t t = __rdtsc();
  _mm_lfence();
  return t;
}

struct TickClock {
  double ns_per_tick = 1.0;
  double overhead_ticks = 0.0;  // median cost of an empty Ticks() pair

  TickClock() {
    const auto wall0 = std::chrono::steady_clock::now();
    const std::uint64_t tick0 = Ticks();
    while (std::chrono::steady_clock::now() - wall0 < std::chrono::milliseconds(50)) {
    }
    const std::uint64_t tick1 = Ticks();
    const double wall_ns =
        std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - wall0).count();
    ns_per_tick = wall_ns / static_cast<double>(tick1 - tick0);
    std::vector<double> empty(10001);
    for (double& d : empty) {
      const std::uint64_t a = Ticks();
      d = static_cast<double>(Ticks() - a);
    }
    std::nth_element(empty.begin(), empty.begin() + 5000, empty.end());
    overhead_ticks = empty[5000];
  }
};

const TickClock& Clock() {
  static const TickClock clock;
  return clock;
}

double Percentile(std::vector<double> values, double fraction) {
  const size_t k = std::min(values.size() - 1, static_cast<size_t>(fraction * values.size()));
  std::nth_element(values.begin(), values.begin() + static_cast<long>(k), values.end());
  return values[k];
}

// ---------------------------------------------------------------------------------------------
// The fixed problem sets.

// eq. (hv_derivative) at the base's position p seen from the drone (body frame, z down), with
// the paper's camera offset p_D^C = (-0.1, 0, 0.1) m and theta_f = 50 deg; the filter's row is
// -dh_v/dp (the base moves opposite to the drone) and b = -alpha_v h_v with alpha_v = 5.
void VisualLockingRow(std::mt19937_64* rng, QpProblem* p) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double theta_f = 50.0 * std::numbers::pi / 180.0;
  const double dz = 0.5 + 2.5 * uniform(*rng);
  // Off-axis angle from 0 to a little past the cone's half angle.
  const double angle = (theta_f / 2.0 + 0.15) * uniform(*rng);
  const double heading = 2.0 * std::numbers::pi * uniform(*rng);
  const double dx = dz * std::tan(angle) * std::cos(heading);
  const double dy = dz * std::tan(angle) * std::sin(heading);
  const double l = std::max(dx * dx + dy * dy, 1e-12);
  const double sqrt_l = std::sqrt(l);
  const double h = std::atan2(dz, sqrt_l) - std::numbers::pi / 2.0 + theta_f / 2.0;
  const double denominator = (dz * dz + l) * sqrt_l;
  p->A(0, 0) = dx * dz / denominator;    // -dh_v/dx
  p->A(0, 1) = dy * dz / denominator;    // -dh_v/dy
  p->A(0, 2) = -sqrt_l / (dz * dz + l);  // -dh_v/dz
  p->b[0] = -5.0 * h;
}

// eq. (hd_derivative) at the drone's position in the target frame (z down, drone above), with
// the landing gains K1 = 120.6, K2 = 4.2 or the approach's K1 = 2.38, K2 = 0; b = -alpha_d h_d
// with alpha_d = 3.5 and K3 = 0.35 m or 1.75 m.
void DescendingRow(std::mt19937_64* rng, QpProblem* p) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const bool landing = uniform(*rng) < 0.5;
  const double k1 = landing ? 120.6 : 2.38;
  const double k2 = landing ? 4.2 : 0.0;
  const double k3 = landing ? 0.35 : 1.75;
  const double x = 0.3 * (2.0 * uniform(*rng) - 1.0);
  const double y = 0.3 * (2.0 * uniform(*rng) - 1.0);
  const double z = -(k3 - 0.3 + 1.5 * uniform(*rng));
  const double l = x * x + y * y;
  const double bump = std::exp(-k1 * l);
  const double h = -z - k1 * k2 * l * bump - k3;
  p->A(0, 0) = 2.0 * k1 * k2 * x * (k1 * l - 1.0) * bump;
  p->A(0, 1) = 2.0 * k1 * k2 * y * (k1 * l - 1.0) * bump;
  p->A(0, 2) = -1.0;
  p->b[0] = -3.5 * h;
}

struct ProblemSet {
  std::vector<QpProblem> problems;
  std::vector<Eigen::VectorXd> expected;  // analytic's answers
  int active = 0;                         // problems where clip(u_nom) breaks a row
};

struct Answer {
  Eigen::VectorXd u;
  bool active = false;  // clip(u_nom) breaks a row
};

// analytic's answer to p, or nullopt when p is infeasible (the filter relaxes those rows before
// any backend sees them, so the sets skip them).
std::optional<Answer> Solve(const QpProblem& p, AnalyticQpSolver* analytic) {
  const QpResult result = analytic->Solve(p);
  if (!result.ok()) return std::nullopt;
  const Eigen::VectorXd clipped = p.u_nom.cwiseMax(p.lo).cwiseMin(p.hi);
  return Answer{result.u, (result.u - clipped).cwiseAbs().maxCoeff() > 0.0};
}

void Add(const QpProblem& p, const Answer& answer, ProblemSet* set) {
  set->problems.push_back(p);
  set->expected.push_back(answer.u);
  set->active += answer.active;
}

// The a-priori velocity: about 1 m/s, mostly forward.
Eigen::Vector3d NominalVelocity(std::mt19937_64* rng) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double speed = 0.7 + 0.6 * uniform(*rng);
  const double yaw = 0.6 * (2.0 * uniform(*rng) - 1.0);
  return {speed * std::cos(yaw), speed * std::sin(yaw), 0.3 * (2.0 * uniform(*rng) - 1.0)};
}

// Rejection-samples paper-shaped problems until the set holds the wanted number of active
// (clip(u_nom) breaks the row) and inactive ones; infeasible draws are skipped.
ProblemSet MakePaperSet(int active_wanted, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  AnalyticQpSolver analytic;
  ProblemSet set;
  while (static_cast<int>(set.problems.size()) < kProblemsPerSet) {
    QpProblem p(3, 1);
    p.lo.setConstant(-kBox);
    p.hi.setConstant(kBox);
    p.u_nom = NominalVelocity(&rng);
    if (uniform(rng) < 0.5) {
      VisualLockingRow(&rng, &p);
    } else {
      DescendingRow(&rng, &p);
    }
    const std::optional<Answer> answer = Solve(p, &analytic);
    if (!answer) continue;
    const int inactive = static_cast<int>(set.problems.size()) - set.active;
    if (answer->active ? set.active >= active_wanted : inactive >= kProblemsPerSet - active_wanted) {
      continue;
    }
    Add(p, *answer, &set);
  }
  return set;
}

// Issue 13's filter rows at landing: the target's marker points (`points` of them, each with
// four image-edge rows) and the DCBF. The camera looks down (z along its axis, parallel to the
// body's z-down axis) from 0.4 to 2.5 m; with half-angles a, b (a little less than the camera's
// 40 x 28 degrees) a point p in the camera frame is in the image when |x| <= z tan a and
// |y| <= z tan b, four barriers h = z tan a -+ x, z tan b -+ y, each linear in p. The point moves
// as p' = -u (body and target frames differ by a heading psi), so each condition
// -grad_h . u >= -alpha h is the row -R(psi) grad_h with bound -alpha h, in the target frame of
// the DCBF's row (eq. hd_derivative, landing gains).
QpProblem RectFovProblem(int points, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const int m = 4 * points + 1;
  QpProblem p(3, m);
  p.lo.setConstant(-kBox);
  p.hi.setConstant(kBox);
  p.u_nom = NominalVelocity(rng);
  const double tan_a = std::tan((40.0 - 5.0 * uniform(*rng)) * std::numbers::pi / 180.0);
  const double tan_b = std::tan((28.0 - 4.0 * uniform(*rng)) * std::numbers::pi / 180.0);
  const double alpha = 2.0 + 3.0 * uniform(*rng);
  const double psi = std::numbers::pi * (2.0 * uniform(*rng) - 1.0);
  const double c = std::cos(psi);
  const double s = std::sin(psi);
  const double z = 0.4 + 2.1 * uniform(*rng);
  // The marker's centre somewhere in the image, its points 0.1 m apart (may reach an edge).
  const double cx = z * tan_a * (2.0 * uniform(*rng) - 1.0) * 0.95;
  const double cy = z * tan_b * (2.0 * uniform(*rng) - 1.0) * 0.95;
  int row = 0;
  for (int k = 0; k < points; ++k) {
    const double x = cx + 0.1 * (k - 0.5 * (points - 1));
    const double y = cy;
    const double h[4] = {z * tan_a - x, z * tan_a + x, z * tan_b - y, z * tan_b + y};
    const Eigen::Vector3d grad[4] = {
        {-1.0, 0.0, tan_a}, {1.0, 0.0, tan_a}, {0.0, -1.0, tan_b}, {0.0, 1.0, tan_b}};
    for (int e = 0; e < 4; ++e) {
      const Eigen::Vector3d g(c * grad[e].x() - s * grad[e].y(), s * grad[e].x() + c * grad[e].y(),
                              grad[e].z());
      p.A.row(row) = -g.transpose();
      p.b[row] = -alpha * h[e];
      ++row;
    }
  }
  // The DCBF at the drone's position in the target frame, eq. (hd_derivative).
  const double k1 = 120.6;
  const double k2 = 4.2;
  const double k3 = 0.35;
  const double tx = 0.2 * (2.0 * uniform(*rng) - 1.0);
  const double ty = 0.2 * (2.0 * uniform(*rng) - 1.0);
  const double l = tx * tx + ty * ty;
  const double bump = std::exp(-k1 * l);
  const double h_d = z - k1 * k2 * l * bump - k3;  // z_T = -z: the drone z above the target
  p.A.row(row) << 2.0 * k1 * k2 * tx * (k1 * l - 1.0) * bump,
      2.0 * k1 * k2 * ty * (k1 * l - 1.0) * bump, -1.0;
  p.b[row] = -3.5 * h_d;
  return p;
}

// m rows with random directions and lengths (1e-2 to 10) through a random point of the box,
// half of them tight there: feasible, with between none and several rows active.
QpProblem RandomRowsProblem(int m, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  QpProblem p(3, m);
  p.lo.setConstant(-kBox);
  p.hi.setConstant(kBox);
  p.u_nom = NominalVelocity(rng);
  const Eigen::Vector3d point = kBox * Eigen::Vector3d(uniform(*rng), uniform(*rng), uniform(*rng));
  for (int i = 0; i < m; ++i) {
    Eigen::Vector3d normal(uniform(*rng), uniform(*rng), uniform(*rng));
    normal *= std::pow(10.0, 1.5 * uniform(*rng) - 0.5) / std::max(normal.norm(), 1e-3);
    p.A.row(i) = normal.transpose();
    p.b[i] = normal.dot(point) - (i % 2 == 0 ? 0.0 : 0.05 * (1.0 + uniform(*rng)) * normal.norm());
  }
  return p;
}

template <typename Draw>
ProblemSet MakeMultiRowSet(std::uint64_t seed, Draw draw) {
  std::mt19937_64 rng(seed);
  AnalyticQpSolver analytic;
  ProblemSet set;
  while (static_cast<int>(set.problems.size()) < kProblemsPerSet) {
    const QpProblem p = draw(&rng);
    if (const std::optional<Answer> answer = Solve(p, &analytic)) Add(p, *answer, &set);
  }
  return set;
}

// The sets in the order of the table; the first two are the paper's m = 1.
const std::vector<std::string>& SetNames() {
  static const std::vector<std::string> names = {"mixed", "inactive", "rect5",
                                                 "rect9", "random5",  "random9"};
  return names;
}

const ProblemSet& Set(const std::string& name) {
  static const std::map<std::string, ProblemSet> sets = [] {
    std::map<std::string, ProblemSet> built;
    built["mixed"] = MakePaperSet(kProblemsPerSet / 2, 2024);
    built["inactive"] = MakePaperSet(0, 2025);
    built["rect5"] = MakeMultiRowSet(2026, [](auto* rng) { return RectFovProblem(1, rng); });
    built["rect9"] = MakeMultiRowSet(2027, [](auto* rng) { return RectFovProblem(2, rng); });
    built["random5"] = MakeMultiRowSet(2028, [](auto* rng) { return RandomRowsProblem(5, rng); });
    built["random9"] = MakeMultiRowSet(2029, [](auto* rng) { return RandomRowsProblem(9, rng); });
    return built;
  }();
  return sets.at(name);
}

// ---------------------------------------------------------------------------------------------
// One benchmark: `solve(problem, index)` solves problem `index` of the set and returns its
// status and u (stored per problem, so that the checks after the loop see the timed answers).
template <typename SolveFn, typename AnswerFn>
void RunOnSet(benchmark::State& state, const std::string& set_name, SolveFn solve, AnswerFn answer,
              const std::vector<QpResult>* results = nullptr) {
  const ProblemSet& set = Set(set_name);
  const int n = static_cast<int>(set.problems.size());
  const TickClock& clock = Clock();

  // One pass, which also warms up (sizes workspaces, builds the backend's internals): the
  // per-solve samples.
  std::vector<double> samples_ns(n);
  for (int k = 0; k < n; ++k) {
    const std::uint64_t start = Ticks();
    solve(k);
    const double ticks = static_cast<double>(Ticks() - start) - clock.overhead_ticks;
    samples_ns[k] = std::max(0.0, ticks) * clock.ns_per_tick;
  }

  const long allocations_before = g_allocations.load();
  int k = 0;
  std::int64_t solves = 0;
  for (auto _ : state) {
    solve(k);
    if (++k == n) k = 0;
    ++solves;
  }
  const long allocations = g_allocations.load() - allocations_before;

  // Every answer of the timed loop (the last one for each problem) must be solved and agree.
  const int checked = static_cast<int>(std::min<std::int64_t>(solves, n));
  for (int i = 0; i < checked; ++i) {
    QpStatus status;
    const Eigen::VectorXd& u = answer(i, &status);
    if (status != QpStatus::kSolved) {
      state.SkipWithError(
          ("problem " + std::to_string(i) + ": " + std::string(cbfnav::solvers::ToString(status)))
              .c_str());
      return;
    }
    if ((u - set.expected[i]).cwiseAbs().maxCoeff() > kAgreement) {
      state.SkipWithError(("problem " + std::to_string(i) + " disagrees with analytic").c_str());
      return;
    }
  }

  const double median = Percentile(samples_ns, 0.5);
  state.counters["median_ns"] = median;
  state.counters["p99_ns"] = Percentile(samples_ns, 0.99);
  state.counters["allocs_per_solve"] =
      solves > 0 ? static_cast<double>(allocations) / static_cast<double>(solves) : 0.0;
  if (results != nullptr) {
    double iterations = 0.0;
    for (int i = 0; i < checked; ++i) iterations += (*results)[i].iterations;
    state.counters["iterations"] = iterations / std::max(checked, 1);
  }
  state.SetLabel(set_name + ": " + std::to_string(set.active) + " of " + std::to_string(n) +
                 " active");
}

// Through the public QpSolver::Solve(): validation, timing, the backend, the re-check.
void BM_Solve(benchmark::State& state, std::string id, std::string set_name) {
  const std::unique_ptr<QpSolver> solver = cbfnav::solvers::MakeQpSolver(id);
  std::vector<QpResult> results(kProblemsPerSet);
  for (QpResult& r : results) r.u.resize(3);
  const ProblemSet& set = Set(set_name);
  RunOnSet(
      state, set_name, [&](int k) { solver->Solve(set.problems[k], &results[k]); },
      [&](int k, QpStatus* status) -> const Eigen::VectorXd& {
        *status = results[k].status;
        return results[k].u;
      },
      &results);
}

// analytic's closed form alone (AnalyticQpSolver::SolveValidated): what Solve() wraps.
void BM_AnalyticKernel(benchmark::State& state, std::string set_name) {
  AnalyticQpSolver solver;
  std::vector<Eigen::VectorXd> us(kProblemsPerSet, Eigen::VectorXd(3));
  std::vector<QpStatus> statuses(kProblemsPerSet, QpStatus::kNotSolved);
  const ProblemSet& set = Set(set_name);
  RunOnSet(
      state, set_name,
      [&](int k) {
        statuses[k] = solver.SolveValidated(set.problems[k], &us[k]);
        benchmark::DoNotOptimize(us[k].data());
      },
      [&](int k, QpStatus* status) -> const Eigen::VectorXd& {
        *status = statuses[k];
        return us[k];
      });
}

double P99(const std::vector<double>& values) { return Percentile(values, 0.99); }

void RegisterAll() {
  for (const std::string& set_name : SetNames()) {
    // analytic first: the others' ratios refer to it.
    const std::string suffix = "/" + set_name;
    benchmark::RegisterBenchmark(("analytic" + suffix).c_str(), BM_Solve, "analytic", set_name)
        ->ComputeStatistics("p99", P99);
    benchmark::RegisterBenchmark(("analytic_kernel" + suffix).c_str(), BM_AnalyticKernel, set_name)
        ->ComputeStatistics("p99", P99);
    for (const std::string& id : cbfnav::solvers::KnownQpSolverIds()) {
      if (id == "analytic") continue;
      benchmark::RegisterBenchmark((id + suffix).c_str(), BM_Solve, id, set_name)
          ->ComputeStatistics("p99", P99);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// The closing comparison table.

struct Row {
  std::string name;
  double median_ns = 0.0;      // Google Benchmark's time: median over repetitions of the mean
  double cpu_median_ns = 0.0;  // the same in CPU time
  double p99_ns = 0.0;         // per solve, from the time-stamp counter samples
  double allocs = 0.0;
  double iterations = 0.0;
  std::string error;
};

class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      const bool keep =
          run.run_type == Run::RT_Aggregate ? run.aggregate_name == "median" : run.repetitions <= 1;
      if (!keep && !run.error_occurred) continue;
      Row row;
      row.name = run.run_name.function_name;
      row.error = run.error_occurred ? run.error_message : "";
      const double to_ns = run.time_unit == benchmark::kNanosecond    ? 1.0
                           : run.time_unit == benchmark::kMicrosecond ? 1e3
                           : run.time_unit == benchmark::kMillisecond ? 1e6
                                                                      : 1e9;
      row.median_ns = run.GetAdjustedRealTime() * to_ns;
      row.cpu_median_ns = run.GetAdjustedCPUTime() * to_ns;
      const auto counter = [&](const char* key) {
        const auto it = run.counters.find(key);
        return it == run.counters.end() ? 0.0 : it->second.value;
      };
      row.p99_ns = counter("p99_ns");
      row.allocs = counter("allocs_per_solve");
      row.iterations = counter("iterations");
      rows_[row.name] = row;
    }
  }

  void PrintSummary(bool realtime_malloc) const {
    std::printf(
        "\ncbfnav QP backends, n = 3, box +-%.1f m/s, %d problems per set: mixed, inactive "
        "(paper-shaped, m = 1),\nrect5, rect9 (filter-shaped, m = 5 and 9), random5, random9 "
        "(random rows, m = 5 and 9)\n",
        kBox, kProblemsPerSet);
    std::printf(
        "median: Google Benchmark's time per solve (wall and CPU), median over "
        "repetitions; p99: wall time per solve over one\npass through the set "
        "(time-stamp counter, ~10 ns resolution). Targets and ratios use the CPU "
        "median, since other\nprocesses may share the 2 cores. Allocator: %s.\n\n",
        realtime_malloc ? "real-time (mallopt M_MMAP_MAX = 0, M_TRIM_THRESHOLD = -1)"
                        : "glibc default");
    std::printf("%-24s %10s %11s %10s %10s %9s %7s %6s  %s\n", "benchmark", "median",
                "median CPU", "p99", "x analytic", "x kernel", "allocs", "iters", "target");
    for (const std::string& set_name : SetNames()) {
      const double analytic = CpuMedian("analytic/" + set_name);
      const double kernel = CpuMedian("analytic_kernel/" + set_name);
      for (const char* backend : {"analytic_kernel", "analytic", "nlopt", "ipopt"}) {
        const std::string name = std::string(backend) + "/" + set_name;
        const auto it = rows_.find(name);
        if (it == rows_.end()) continue;
        const Row& row = it->second;
        if (!row.error.empty()) {
          std::printf("%-24s FAILED: %s\n", name.c_str(), row.error.c_str());
          continue;
        }
        std::printf("%-24s %10s %11s %10s %10.3g %9.3g %7.2f %6.1f  %s\n", name.c_str(),
                    Duration(row.median_ns).c_str(), Duration(row.cpu_median_ns).c_str(),
                    Duration(row.p99_ns).c_str(), Ratio(row.cpu_median_ns, analytic),
                    Ratio(row.cpu_median_ns, kernel), row.allocs, row.iterations,
                    Target(backend, set_name, row).c_str());
      }
    }
    const double solve = CpuMedian("analytic/mixed");
    const double kernel = CpuMedian("analytic_kernel/mixed");
    if (solve > 0.0 && kernel > 0.0) {
      std::printf(
          "\nanalytic/mixed through QpSolver::Solve(): %s CPU median, %.2f x the kernel's %s "
          "(validation, the\nstopwatch, the backend call and the feasibility re-check; "
          "sub-microsecond solves are timed one in 16).\n",
          Duration(solve).c_str(), solve / kernel, Duration(kernel).c_str());
    }
    std::printf(
        "analytic_kernel is AnalyticQpSolver::SolveValidated alone: the closed form for m = 1, "
        "the dual active-set\nmethod for m > 1 (iters: its steps). x analytic, x kernel: CPU "
        "median over analytic's on the same set.\n");
  }

 private:
  static std::string Duration(double ns) {
    char text[32];
    if (ns < 1e3) {
      std::snprintf(text, sizeof(text), "%.1f ns", ns);
    } else if (ns < 1e6) {
      std::snprintf(text, sizeof(text), "%.2f us", ns / 1e3);
    } else {
      std::snprintf(text, sizeof(text), "%.3f ms", ns / 1e6);
    }
    return text;
  }

  static double Ratio(double value, double reference) {
    return reference > 0.0 ? value / reference : 0.0;
  }

  double CpuMedian(const std::string& name) const {
    const auto it = rows_.find(name);
    return it == rows_.end() || !it->second.error.empty() ? 0.0 : it->second.cpu_median_ns;
  }

  // The targets of issue 2 (m = 1: the kernel, nlopt, ipopt), issue 11 (analytic/mixed through
  // Solve()) and issue 13 (the kernel at m = 5); no allocation on any analytic path. Single
  // thread, this 2-core machine.
  static std::string Target(const std::string& backend, const std::string& set_name,
                            const Row& row) {
    const bool paper = set_name == "mixed" || set_name == "inactive";
    const bool m5 = set_name == "rect5" || set_name == "random5";
    double limit_ns = 0.0;  // 0: no time target
    if (backend == "analytic_kernel") {
      limit_ns = set_name == "mixed" ? 50.0 : set_name == "inactive" ? 10.0 : m5 ? 300.0 : 0.0;
    } else if (backend == "analytic") {
      limit_ns = set_name == "mixed" ? 40.0 : 0.0;
    } else if (paper) {
      limit_ns = backend == "nlopt" ? 10e3 : 2e6;
    }
    const bool analytic = backend.rfind("analytic", 0) == 0;
    if (limit_ns == 0.0 && !analytic) return "-";
    std::string text;
    bool met = true;
    if (limit_ns > 0.0) {
      text = "median <= " + Duration(limit_ns);
      met = row.cpu_median_ns <= limit_ns;
    }
    if (analytic) {
      text += text.empty() ? "0 allocs" : ", 0 allocs";
      met = met && row.allocs == 0.0;
    }
    return text + (met ? ": met" : ": MISSED");
  }

  std::map<std::string, Row> rows_;
};

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> args;
  bool realtime_malloc = true;
  bool repetitions_given = false;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--default_malloc") == 0) {
      realtime_malloc = false;
      continue;
    }
    repetitions_given =
        repetitions_given || std::strncmp(argv[i], "--benchmark_repetitions", 23) == 0;
    args.push_back(argv[i]);
  }
  std::string repetitions = "--benchmark_repetitions=" + std::to_string(kDefaultRepetitions);
  std::string aggregates_only = "--benchmark_report_aggregates_only=true";
  if (!repetitions_given) {
    args.push_back(repetitions.data());
    args.push_back(aggregates_only.data());
  }
  if (realtime_malloc) {
    mallopt(M_MMAP_MAX, 0);
    mallopt(M_TRIM_THRESHOLD, -1);
  }
  int count = static_cast<int>(args.size());
  args.push_back(nullptr);
  benchmark::Initialize(&count, args.data());
  if (benchmark::ReportUnrecognizedArguments(count, args.data())) return 1;
  Clock();  // calibrate before any benchmark runs
  RegisterAll();
  SummaryReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  reporter.PrintSummary(realtime_malloc);
  return 0;
}
