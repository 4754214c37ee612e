#pragma once

// A cheap per-solve stopwatch (internal header). steady_clock costs ~25 ns a read on the VMs
// this project runs on, as much as the closed-form solve it would time; the CPU's time-stamp
// counter costs a few ns. The counter is calibrated against steady_clock once per process, and
// used only where it is invariant (constant rate, never stops: CPUID 0x80000007 EDX bit 8) and
// x86-64; anywhere else the stopwatch falls back to steady_clock.

#include <chrono>
#include <cstdint>

#if defined(__x86_64__) || defined(_M_X64)
#include <x86intrin.h>
#define CBFNAV_HAS_TSC 1
#else
#define CBFNAV_HAS_TSC 0
#endif

namespace cbfnav::solvers::internal {

class CycleClock {
 public:
  /// The process-wide clock; the first call calibrates it (about 2 ms of spinning), so QpSolver's
  /// constructor calls it, keeping that out of the first solve.
  static const CycleClock& Get();

  /// A reading in the clock's own units.
  std::int64_t Now() const {
#if CBFNAV_HAS_TSC
    if (use_tsc_) return static_cast<std::int64_t>(__rdtsc());
#endif
    return std::chrono::steady_clock::now().time_since_epoch().count();
  }

  /// Seconds between two readings (never negative: a thread moved between two cores whose
  /// counters disagree by a few ticks reads as 0).
  double Seconds(std::int64_t start, std::int64_t end) const {
    return end > start ? static_cast<double>(end - start) * seconds_per_unit_ : 0.0;
  }

  /// Whether readings come from the time-stamp counter (false: steady_clock).
  bool uses_tsc() const { return use_tsc_; }
  double seconds_per_unit() const { return seconds_per_unit_; }

 private:
  CycleClock();

  bool use_tsc_ = false;
  double seconds_per_unit_ = 0.0;
};

}  // namespace cbfnav::solvers::internal
