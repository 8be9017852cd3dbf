// Closed-loop control benchmarks: the shipped examples, run as `nefsim run` runs them (load,
// build, compile outside the timing; the simulated steps timed). bench/README.md has the floors.

#include <benchmark/benchmark.h>

#include <cmath>
#include <string>

#include "nefsim/backends/backend.hpp"
#include "nefsim/frontend/builder.hpp"
#include "nefsim/frontend/model_file.hpp"

namespace {

using benchmark::Counter;
using namespace nefsim;

/// 10 simulated seconds of examples/<name>.yaml on the reference backend.
void BM_Example(benchmark::State& state, const std::string& name) {
  const std::string path = std::string(NEFSIM_SOURCE_DIR) + "/examples/" + name + ".yaml";
  BuiltModel model;
  double dt = 0.001;
  try {
    const frontend::ModelFile file = frontend::load_model_file(path);
    dt = file.run.dt;
    model = frontend::build(file.network, {dt});
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  const double sim_seconds = 10.0;
  const auto steps = static_cast<std::size_t>(std::llround(sim_seconds / dt));
  const Backend& ref = backend("reference");
  for (auto _ : state) {
    state.PauseTiming();  // compiling the simulator is not part of the run time
    auto sim = ref.compile(model);
    state.ResumeTiming();
    try {
      sim->run_steps(steps);
    } catch (const std::exception& e) {
      state.SkipWithError(e.what());
      return;
    }
    state.PauseTiming();
    sim.reset();
    state.ResumeTiming();
  }
  state.counters["real_time_factor"] = Counter(sim_seconds * static_cast<double>(state.iterations()), Counter::kIsRate);
}

BENCHMARK_CAPTURE(BM_Example, cartpole_lqr, std::string("cartpole_lqr"))->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Example, cartpole_spiking_lqr, std::string("cartpole_spiking_lqr"))
    ->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Example, cartpole_mpc, std::string("cartpole_mpc"))->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
