// Closed-loop control benchmarks: the shipped examples, run as `nefsim run` runs them (load,
// build, compile outside the timing; the simulated steps timed). bench/README.md has the floors.

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include <benchmark/benchmark.h>

#include "nefsim/backends/backend.hpp"
#include "nefsim/backends/loihi_report.hpp"
#include "nefsim/frontend/builder.hpp"
#include "nefsim/frontend/model_file.hpp"
#include "nefsim/run/load.hpp"

namespace {

using benchmark::Counter;
using namespace nefsim;

std::string example_text(const std::string& name) {
  std::ifstream in(std::string(NEFSIM_SOURCE_DIR) + "/examples/" + name + ".yaml");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// 10 simulated seconds of a model file's text on a backend.
void run_model_text(benchmark::State& state, const std::string& text, const std::string& name,
                    const std::string& backend_name = "reference") {
  BuiltModel model;
  double dt = 0.001;
  try {
    const frontend::ModelFile file = nefsim::parse_model_text(text, name);
    dt = file.run.dt;
    model = frontend::build(file.network, {dt});
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  const double sim_seconds = 10.0;
  const auto steps = static_cast<std::size_t>(std::llround(sim_seconds / dt));
  const Backend& ref = backend(backend_name);
  for ([[maybe_unused]] auto _ : state) {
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
  state.counters["real_time_factor"] =
      Counter(sim_seconds * static_cast<double>(state.iterations()), Counter::kIsRate);
}

void BM_Example(benchmark::State& state, const std::string& name) {
  run_model_text(state, example_text(name), name);
}

/// examples/cartpole_mpc.yaml re-planning every 1 ms step instead of every 10 ms: one 20-step QP
/// solve per step, the worst case of the MPC floor.
void BM_MpcEveryStep(benchmark::State& state) {
  std::string text = example_text("cartpole_mpc");
  const std::string from = "sample_time: 0.01", to = "sample_time: 0.001";
  const auto at = text.find(from);
  if (at == std::string::npos) {
    state.SkipWithError("examples/cartpole_mpc.yaml no longer says 'sample_time: 0.01'");
    return;
  }
  text.replace(at, from.size(), to);
  run_model_text(state, text, "cartpole_mpc (every step)");
}

/// The flagship on the loihi backend: the integer emulator for the chip, the reference
/// simulator for the plant.
void BM_LoihiExample(benchmark::State& state, const std::string& name) {
  run_model_text(state, example_text(name), name, "loihi");
}

/// `nefsim map` of the flagship with 2048 neurons: parse, build (decoders for the reference
/// curves), lower (decoders again, for the chip's), split, discretize, validate, allocate.
void BM_LoihiMap2048(benchmark::State& state) {
  std::string text = example_text("cartpole_spiking_lqr");
  const std::string from = "n_neurons: 100", to = "n_neurons: 2048";
  const auto at = text.find(from);
  if (at == std::string::npos) {
    state.SkipWithError("examples/cartpole_spiking_lqr.yaml no longer says 'n_neurons: 100'");
    return;
  }
  text.replace(at, from.size(), to);
  for ([[maybe_unused]] auto _ : state) {
    const frontend::ModelFile file = nefsim::parse_model_text(text, "cartpole_spiking_lqr (2048)");
    const loihi::MapReport report =
        loihi::map_report(frontend::build(file.network, {file.run.dt}), "");
    benchmark::DoNotOptimize(report.cores);
  }
}

BENCHMARK_CAPTURE(BM_LoihiExample, cartpole_spiking_lqr, std::string("cartpole_spiking_lqr"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_LoihiMap2048)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Example, cartpole_lqr, std::string("cartpole_lqr"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Example, cartpole_spiking_lqr, std::string("cartpole_spiking_lqr"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Example, cartpole_mpc, std::string("cartpole_mpc"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_MpcEveryStep)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
