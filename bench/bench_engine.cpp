// Engine benchmarks: the simulator loop, the neuron update and the decoder solve.
// See bench/README.md for what each figure means and the floors it is checked against;
// bench/run_benchmarks.sh runs them with repetitions and prints medians.
//
// Every model here uses a fixed seed, so a run measures the same numbers each time.

#include <sys/resource.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "nefsim/backends/backend.hpp"
#include "nefsim/core/distributions.hpp"
#include "nefsim/core/expression.hpp"
#include "nefsim/core/neuron_types.hpp"
#include "nefsim/core/node_model.hpp"
#include "nefsim/core/rng.hpp"
#include "nefsim/core/solvers.hpp"
#include "nefsim/core/synapse.hpp"
#include "nefsim/frontend/builder.hpp"
#include "nefsim/frontend/model_file.hpp"
#include "nefsim/frontend/network.hpp"
#include "nefsim/run/load.hpp"

namespace {

using namespace nefsim;
using benchmark::Counter;

constexpr std::uint64_t kSeed = 20240611;
constexpr double kDt = 0.001;

/// Peak resident set size of this process so far, in MiB (Linux reports ru_maxrss in KiB).
/// Process-wide: it is the maximum over everything this process has run.
double peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

// ---------------------------------------------------------------------------------------
// 1. The communication channel: stim -> a (100 LIF) -> b (100 LIF), 10 s at dt 1 ms.

/// The README's example, as shipped.
frontend::Network channel_model() {
  return nefsim::load_model_file(std::string(NEFSIM_SOURCE_DIR) +
                                 "/examples/communication_channel.yaml")
      .network;
}

void BM_CommunicationChannel(benchmark::State& state) {
  BuiltModel model;
  try {
    model = frontend::build(channel_model(), {kDt});
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  const double sim_seconds = 10.0;
  const auto steps = static_cast<std::size_t>(std::llround(sim_seconds / kDt));
  const Backend& ref = backend("reference");
  std::uint64_t spikes = 0;
  for ([[maybe_unused]] auto _ : state) {
    state.PauseTiming();  // compiling the simulator is not part of the run time
    auto sim = ref.compile(model);
    state.ResumeTiming();
    sim->run_steps(steps);
    state.PauseTiming();
    spikes = 0;
    for (auto s : sim->spike_counts()) spikes += s;
    sim.reset();
    state.ResumeTiming();
  }
  if (spikes == 0) state.SkipWithError("no neuron spiked: the simulator is not running the model");
  std::size_t neurons = 0;
  for (const auto& e : model.ensembles) neurons += e.n_neurons;
  // Rate counters divide by the measured (real) time, summed over iterations.
  state.counters["real_time_factor"] =
      Counter(sim_seconds * static_cast<double>(state.iterations()), Counter::kIsRate);
  state.counters["steps_per_second"] =
      Counter(static_cast<double>(steps * state.iterations()), Counter::kIsRate);
  state.counters["neurons"] = static_cast<double>(neurons);
  state.counters["spikes_per_run"] = static_cast<double>(spikes);
}
BENCHMARK(BM_CommunicationChannel)->Unit(benchmark::kMillisecond)->UseRealTime();

// ---------------------------------------------------------------------------------------
// 1b. PES: examples/learn_communication_channel.yaml (pre and post of 100 LIF, the pre -> post
// connection learned from zero, error = post - stim), 10 s, against the same model without
// learning: no learning_rule, no error connection into it, and the solved identity decoders, which
// is what learning converges to (zero decoders would deliver no spikes at all and flatter the
// baseline). Arg 1 learns, arg 0 does not; run_benchmarks.sh reports the ratio of their medians.

// The example file, or (learn false) the same text without the learning rule, its error
// connection and its weights probe (100 samples, a negligible cost); empty if the file no
// longer has the lines this edits.
std::string pes_model(bool learn) {
  std::ifstream in(std::string(NEFSIM_SOURCE_DIR) + "/examples/learn_communication_channel.yaml");
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  if (learn) return text;
  for (const std::string& cut :
       {std::string(", function: zero, learning_rule: {pes: {learning_rate: 1.0e-4}}"),
        std::string("  - {pre: error, post: learned.learning_rule}\n"),
        std::string("  - {name: weights, target: learned, sample_every: 0.1}\n")}) {
    const std::size_t at = text.find(cut);
    if (at == std::string::npos) return {};
    text.erase(at, cut.size());
  }
  return text;
}

void BM_PesChannel(benchmark::State& state) {
  const bool learn = state.range(0) != 0;
  BuiltModel model;
  const std::string text = pes_model(learn);
  if (text.empty()) {
    state.SkipWithError("examples/learn_communication_channel.yaml changed; update pes_model()");
    return;
  }
  try {
    model = frontend::build(nefsim::parse_model_text(text, "pes.yaml").network, {kDt});
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  const auto steps = static_cast<std::size_t>(std::llround(10.0 / kDt));
  const Backend& ref = backend("reference");
  for ([[maybe_unused]] auto _ : state) {
    state.PauseTiming();
    auto sim = ref.compile(model);
    state.ResumeTiming();
    sim->run_steps(steps);
    state.PauseTiming();
    sim.reset();
    state.ResumeTiming();
  }
  state.counters["real_time_factor"] =
      Counter(10.0 * static_cast<double>(state.iterations()), Counter::kIsRate);
}
BENCHMARK(BM_PesChannel)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// ---------------------------------------------------------------------------------------
// 2. Neuron updates: one n-neuron 1-D LIF ensemble driven by a sine node.

/// Through the simulator: node output, Lowpass(0.005) synapse, encoding, LIF step, spike
/// bookkeeping. No outgoing connection and no probe, so this is the per-neuron cost of the
/// loop itself.
void BM_NeuronUpdates(benchmark::State& state) {
  const auto n = static_cast<int>(state.range(0));
  const std::size_t steps = 1000;
  frontend::Network net(kSeed);
  const auto& stim = net.node("stim", sine_node(1.0, 1.0));
  const auto& ens = net.ensemble("ens", n, 1);
  net.connect(stim, ens).synapse(Synapse::lowpass(0.005));
  std::unique_ptr<Simulator> sim;
  try {
    sim = backend("reference").compile(frontend::build(net, {kDt}));
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  sim->run_steps(100);  // warm up: voltages and filter past their initial transient
  for ([[maybe_unused]] auto _ : state) sim->run_steps(steps);
  if (sim->spike_counts().at(0) == 0) state.SkipWithError("no neuron spiked");
  const double updates =
      static_cast<double>(n) * static_cast<double>(steps) * static_cast<double>(state.iterations());
  state.counters["neuron_updates_per_second"] = Counter(updates, Counter::kIsRate);
  state.counters["spikes_per_neuron_second"] =
      static_cast<double>(sim->spike_counts()[0]) / (static_cast<double>(n) * sim->time());
}
BENCHMARK(BM_NeuronUpdates)->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime();

/// NeuronGroup::step alone: Lif::make_group and step on J = bias + gain * e * sin(2 pi t),
/// with Nengo's default max rates U(200, 400) and intercepts U(-1, 1) and encoders +-1. The
/// difference from BM_NeuronUpdates is the simulator loop around the neurons.
void BM_NeuronGroupStep(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const std::size_t steps = 1000;
  const auto n_i = static_cast<Eigen::Index>(n);
  const Lif lif;
  Rng rng(kSeed);
  const Eigen::VectorXd max_rates = Uniform(200, 400).sample(n, 1, rng).col(0);
  const Eigen::VectorXd intercepts = Uniform(-1, 1).sample(n, 1, rng).col(0);
  Eigen::VectorXd gain(n_i), bias(n_i);
  lif.gain_bias(max_rates, intercepts, gain, bias);
  std::vector<double> scaled(n), b(n), J(n), value(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    scaled[i] = gain[ii] * (rng.uniform() < 0.5 ? -1.0 : 1.0);
    b[i] = bias[ii];
  }
  std::vector<std::uint32_t> active(n);
  Rng state_rng(kSeed + 1);
  auto group = lif.make_group(n, kDt, state_rng);
  std::uint64_t spikes = 0, k = 0;
  for ([[maybe_unused]] auto _ : state) {
    for (std::size_t s = 0; s < steps; ++s, ++k) {
      const double x = std::sin(2.0 * std::numbers::pi * static_cast<double>(k + 1) * kDt);
      for (std::size_t i = 0; i < n; ++i) J[i] = b[i] + scaled[i] * x;
      spikes += group->step(J.data(), active.data(), value.data());
    }
    benchmark::DoNotOptimize(value.data());
  }
  if (spikes == 0) state.SkipWithError("no neuron spiked");
  const double updates =
      static_cast<double>(n) * static_cast<double>(steps) * static_cast<double>(state.iterations());
  state.counters["neuron_updates_per_second"] = Counter(updates, Counter::kIsRate);
  state.counters["spikes_per_neuron_second"] =
      static_cast<double>(spikes) / (static_cast<double>(n) * static_cast<double>(k) * kDt);
}
BENCHMARK(BM_NeuronGroupStep)->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime();

// ---------------------------------------------------------------------------------------
// 3. Decoder solve: frontend::build of one n-neuron 1-D LIF ensemble with one decoded
//    connection (LstsqL2, Nengo's default 2n eval points for n >= 1250) to a node.

void BM_DecoderSolve(benchmark::State& state) {
  const auto n = static_cast<int>(state.range(0));
  frontend::Network net(kSeed);
  const auto& ens = net.ensemble("ens", n, 1);
  const auto& out = net.node("out", passthrough_node(1));
  net.connect(ens, out);
  double solve_seconds = 0.0, rmse = 0.0;
  std::size_t eval_points = 0;
  for ([[maybe_unused]] auto _ : state) {
    BuiltModel m;
    try {
      m = frontend::build(net, {kDt});
    } catch (const std::exception& e) {
      state.SkipWithError(e.what());
      break;
    }
    const DecodedConnection* decoded = m.connections.at(0).decoded();
    if (!decoded) {
      state.SkipWithError("the connection has no decoder solve report");
      break;
    }
    solve_seconds += decoded->solve.seconds;
    rmse = decoded->solve.rmses.size() ? decoded->solve.rmses.mean() : 0.0;
    eval_points = decoded->solve.n_eval_points;
    benchmark::DoNotOptimize(decoded->decoders.data());
  }
  const double iters = static_cast<double>(state.iterations());
  // The solver's own wall time (SolveInfo::seconds); the benchmark time adds sampling,
  // gain/bias and building the weight matrix.
  state.counters["solve_seconds"] = iters > 0 ? solve_seconds / iters : 0.0;
  state.counters["rmse"] = rmse;
  state.counters["eval_points"] = static_cast<double>(eval_points);
  // Process-wide peak: run this benchmark alone (--benchmark_filter=DecoderSolve/10000) for
  // the RSS of one solve.
  state.counters["peak_rss_mib"] = peak_rss_mib();
}
BENCHMARK(BM_DecoderSolve)->Arg(2048)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_DecoderSolve)->Arg(10000)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// ---------------------------------------------------------------------------------------
// 4. A node's output per step: `0.5*sin(2*pi*t) + x[0]*x[1]` as an expression
//    (nefsim/core/expression.hpp, muparser's bytecode) against the same formula as a C++
//    lambda (function_node), the baseline. Arg 0: the lambda; 1: the expression.

void BM_NodeExpression(benchmark::State& state) {
  const NodeModelPtr model =
      state.range(0) == 0 ? function_node(
                                2, 1,
                                [](double t, std::span<const double> in, std::span<double> out) {
                                  out[0] = 0.5 * std::sin(2 * std::numbers::pi * t) + in[0] * in[1];
                                },
                                "lambda")
                          : expression_node("0.5*sin(2*pi*t) + x[0]*x[1]", 2);
  const std::unique_ptr<NodeModel> node = model->clone();
  const std::size_t steps = 1000;
  double in[2] = {0.3, -0.7}, out[1] = {0.0}, sum = 0.0;
  std::uint64_t k = 0;
  for ([[maybe_unused]] auto _ : state) {
    for (std::size_t s = 0; s < steps; ++s, ++k) {
      in[0] = static_cast<double>(k % 7) * 0.1;
      node->output(static_cast<double>(k) * kDt, in, out);
      sum += out[0];
    }
    benchmark::DoNotOptimize(sum);
  }
  state.counters["steps_per_second"] = Counter(
      static_cast<double>(steps) * static_cast<double>(state.iterations()), Counter::kIsRate);
}
BENCHMARK(BM_NodeExpression)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
