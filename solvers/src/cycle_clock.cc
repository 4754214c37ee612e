#include "cycle_clock.h"

#include <ratio>

#if CBFNAV_HAS_TSC
#include <cpuid.h>
#endif

namespace cbfnav::solvers::internal {
namespace {

using SteadyClock = std::chrono::steady_clock;

bool HasInvariantTsc() {
#if CBFNAV_HAS_TSC
  unsigned eax = 0, ebx = 0, ecx = 0, edx = 0;
  if (static_cast<unsigned>(__get_cpuid_max(0x80000000U, nullptr)) < 0x80000007U) return false;
  __get_cpuid(0x80000007U, &eax, &ebx, &ecx, &edx);
  return (edx & (1U << 8)) != 0;
#else
  return false;
#endif
}

}  // namespace

CycleClock::CycleClock() {
  seconds_per_unit_ = static_cast<double>(SteadyClock::period::num) / SteadyClock::period::den;
#if CBFNAV_HAS_TSC
  if (!HasInvariantTsc()) return;
  // Counter ticks over a 2 ms span of steady_clock: the reads at both ends (~25 ns each) bound
  // the rate's error to about 3e-5, far below what a solve time is read for.
  const auto wall_start = SteadyClock::now();
  const std::uint64_t tick_start = __rdtsc();
  auto wall_end = wall_start;
  while (wall_end - wall_start < std::chrono::milliseconds(2)) wall_end = SteadyClock::now();
  const std::uint64_t tick_end = __rdtsc();
  const double seconds = std::chrono::duration<double>(wall_end - wall_start).count();
  if (tick_end <= tick_start || seconds <= 0.0) return;
  seconds_per_unit_ = seconds / static_cast<double>(tick_end - tick_start);
  use_tsc_ = true;
#endif
}

const CycleClock& CycleClock::Get() {
  static const CycleClock clock;
  return clock;
}

}  // namespace cbfnav::solvers::internal
