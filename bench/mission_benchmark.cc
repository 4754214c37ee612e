// Wall time of whole missions (paper setting 1, 5 m/s wind with turbulence) per backend and
// sensing mode, reported as a multiple of real time (simulated seconds per wall second).
// Targets: ideal sensing >= 1000x real time with `analytic`; camera sensing >= 5x.
#include <string>

#include <benchmark/benchmark.h>

#include "cbfnav/sim/mission/mission_config.h"

namespace {

using cbfnav::sim::MissionResult;
using cbfnav::sim::MissionScenario;
using cbfnav::sim::MissionSimulation;
using cbfnav::sim::Sensing;

const char* const kBackends[] = {"analytic", "nlopt", "ipopt"};

void BM_Mission(benchmark::State& state) {
  MissionScenario s = cbfnav::sim::LoadMissionScenario(std::string(CBFNAV_SOURCE_DIR) +
                                                       "/configs/setting1.yaml");
  s.filter_options.backend = kBackends[state.range(0)];
  s.sensing = state.range(1) == 0 ? Sensing::kIdeal : Sensing::kCamera;
  double simulated_s = 0.0;
  MissionResult last;
  for (auto _ : state) {
    last = MissionSimulation(s).Run();
    simulated_s += last.rows.empty() ? 0.0 : last.rows.back().t_s;
  }
  // Checked after the timed loop: a mission that did not land cannot look fast.
  if (!last.landed) state.SkipWithError(("mission did not land: " + last.outcome).c_str());
  state.counters["x_real_time"] =
      benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);  // per wall (CPU) second
  state.counters["landing_error_mm"] = 1e3 * last.landing_error_m;
  state.counters["solver_median_us"] = 1e6 * last.solve_time.median_s;
  state.SetLabel(std::string(kBackends[state.range(0)]) +
                 (state.range(1) == 0 ? "/ideal" : "/camera"));
}

BENCHMARK(BM_Mission)
    ->ArgsProduct({{0, 1, 2}, {0}})
    ->Args({0, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

}  // namespace

BENCHMARK_MAIN();
