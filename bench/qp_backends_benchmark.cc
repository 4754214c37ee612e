// Solve time of every QP backend on one fixed, seeded set of paper-shaped problems (n = 3, m = 1,
// box +-0.1 m/s, |u_nom| about 1 m/s, rows from the VCBF's and DCBF's gradients), all in one run,
// on a mixed set (half the rows active) and an inactive-only set.
//
// With no arguments it runs 5 repetitions of each benchmark (Google Benchmark then reports the
// mean, median, stddev and a p99 across repetitions) and ends with a comparison table: median
// time per solve (wall and CPU), a per-solve p99, the ratio to analytic, heap allocations per
// solve, iterations and issue 2's targets. Each benchmark checks every answer of its timed loop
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
  int active = 0;
};

// Rejection-samples paper-shaped problems until the set holds the wanted number of active
// (clip(u_nom) breaks the row) and inactive ones; infeasible draws are skipped (the filter
// relaxes those before any backend sees them).
ProblemSet MakeSet(int active_wanted, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  AnalyticQpSolver analytic;
  ProblemSet set;
  int inactive = 0;
  while (static_cast<int>(set.problems.size()) < kProblemsPerSet) {
    QpProblem p(3, 1);
    p.lo.setConstant(-kBox);
    p.hi.setConstant(kBox);
    // The a-priori velocity: about 1 m/s, mostly forward.
    const double speed = 0.7 + 0.6 * uniform(rng);
    const double yaw = 0.6 * (2.0 * uniform(rng) - 1.0);
    p.u_nom << speed * std::cos(yaw), speed * std::sin(yaw), 0.3 * (2.0 * uniform(rng) - 1.0);
    if (uniform(rng) < 0.5) {
      VisualLockingRow(&rng, &p);
    } else {
      DescendingRow(&rng, &p);
    }
    const QpResult result = analytic.Solve(p);
    if (!result.ok()) continue;
    const Eigen::VectorXd clipped = p.u_nom.cwiseMax(p.lo).cwiseMin(p.hi);
    const bool is_active = (result.u - clipped).cwiseAbs().maxCoeff() > 0.0;
    if (is_active ? set.active >= active_wanted : inactive >= kProblemsPerSet - active_wanted) {
      continue;
    }
    (is_active ? set.active : inactive) += 1;
    set.problems.push_back(p);
    set.expected.push_back(result.u);
  }
  return set;
}

const ProblemSet& Set(const std::string& name) {
  static const ProblemSet mixed = MakeSet(kProblemsPerSet / 2, 2024);
  static const ProblemSet inactive = MakeSet(0, 2025);
  return name == "mixed" ? mixed : inactive;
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
  for (const char* set_name : {"mixed", "inactive"}) {
    // analytic first: the others' ratios refer to it.
    const std::string suffix = std::string("/") + set_name;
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
        "\ncbfnav QP backends on paper-shaped problems (n = 3, m = 1, box +-%.1f m/s, "
        "%d problems per set)\n",
        kBox, kProblemsPerSet);
    std::printf(
        "median: Google Benchmark's time per solve (wall and CPU), median over "
        "repetitions; p99: wall time per solve over one\npass through the set "
        "(time-stamp counter, ~10 ns resolution). Targets and ratios use the CPU "
        "median, since other\nprocesses may share the 2 cores. Allocator: %s.\n\n",
        realtime_malloc ? "real-time (mallopt M_MMAP_MAX = 0, M_TRIM_THRESHOLD = -1)"
                        : "glibc default");
    std::printf("%-26s %11s %11s %11s %10s %8s %6s  %s\n", "benchmark", "median", "median CPU",
                "p99", "x analytic", "allocs", "iters", "target");
    for (const char* set_name : {"mixed", "inactive"}) {
      const auto analytic = rows_.find(std::string("analytic/") + set_name);
      for (const char* backend : {"analytic_kernel", "analytic", "nlopt", "ipopt"}) {
        const std::string name = std::string(backend) + "/" + set_name;
        const auto it = rows_.find(name);
        if (it == rows_.end()) continue;
        const Row& row = it->second;
        if (!row.error.empty()) {
          std::printf("%-26s FAILED: %s\n", name.c_str(), row.error.c_str());
          continue;
        }
        const double ratio = analytic != rows_.end() && analytic->second.cpu_median_ns > 0.0
                                 ? row.cpu_median_ns / analytic->second.cpu_median_ns
                                 : 0.0;
        std::printf("%-26s %11s %11s %11s %10.3g %8.2f %6.1f  %s\n", name.c_str(),
                    Duration(row.median_ns).c_str(), Duration(row.cpu_median_ns).c_str(),
                    Duration(row.p99_ns).c_str(), ratio, row.allocs, row.iterations,
                    Target(backend, set_name, row).c_str());
      }
    }
    std::printf(
        "\nanalytic_kernel is the closed form alone (AnalyticQpSolver::SolveValidated); "
        "the other rows go through\nQpSolver::Solve(): validation, two steady_clock "
        "reads (~25 ns each on this VM), the backend and the re-check.\n");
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

  // Issue 2's targets (single thread, this 2-core machine).
  static std::string Target(const std::string& backend, const std::string& set_name,
                            const Row& row) {
    double limit_ns = 0.0;
    std::string text;
    if (backend == "analytic" || backend == "analytic_kernel") {
      limit_ns = set_name == "mixed" ? 50.0 : 10.0;
      text = set_name == "mixed" ? "median <= 50 ns" : "median <= 10 ns";
      text += ", 0 allocs";
    } else if (backend == "nlopt") {
      limit_ns = 10e3;
      text = "median <= 10 us";
    } else {
      limit_ns = 2e6;
      text = "median <= 2 ms";
    }
    bool met = row.cpu_median_ns <= limit_ns;
    if (backend.rfind("analytic", 0) == 0) met = met && row.allocs == 0.0;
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
