// The reference backend against independently derived behaviour: analytic LIF rates,
// closed-form filter responses, exact event timing, and the NEF communication channel.

#include <cmath>
#include <span>
#include <string>

#include <gtest/gtest.h>

#include "model_runs.hpp"
#include "nefsim/backends/backend.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/frontend/builder.hpp"
#include "nefsim/frontend/model_file.hpp"
#include "nefsim/run/load.hpp"

namespace nefsim {
namespace {

using frontend::Network;
using frontend::Transform;

std::unique_ptr<Simulator> run(const Network& net, std::size_t steps, double dt = 0.001) {
  auto sim = backend("reference").compile(frontend::build(net, {dt}));
  sim->run_steps(steps);
  return sim;
}

const ProbeData& probe(const Simulator& sim, const std::string& name) {
  return test::probe_named(sim, name);
}

// The README's example, as shipped.
frontend::ModelFile channel() {
  return nefsim::load_model_file(std::string(NEFSIM_SOURCE_DIR) +
                                 "/examples/communication_channel.yaml");
}

TEST(ReferenceSimulator, LifNeuronFiresAtTheAnalyticRate) {
  // One neuron with encoder 1, driven by a constant through no synapse: J = gain * x + bias.
  Network net(1);
  auto& a = net.ensemble("a", 1, 1)
                .encoders(std::make_shared<Samples>(Eigen::MatrixXd::Ones(1, 1)))
                .intercepts(std::make_shared<Samples>(Eigen::MatrixXd::Constant(1, 1, -0.5)))
                .max_rates(std::make_shared<Samples>(Eigen::MatrixXd::Constant(1, 1, 100.0)));
  net.node("x", constant_node(Eigen::VectorXd::Constant(1, 0.3)));
  net.connect(*net.find_node("x"), a).synapse(Synapse::none());
  const auto sim = run(net, 20000);  // 20 s
  const BuiltModel m = frontend::build(net, {0.001});
  const double J = m.ensembles[0].gain[0] * 0.3 + m.ensembles[0].bias[0];
  const double expected = 1.0 / (0.002 + 0.02 * std::log1p(1.0 / (J - 1.0)));
  EXPECT_NEAR(static_cast<double>(sim->spike_counts()[0]) / 20.0, expected, 0.1);
}

TEST(ReferenceSimulator, LowpassSynapseMatchesTheZeroOrderHoldStepResponse) {
  // A unit step through Lowpass(tau) into a passthrough node: the value visible at step s
  // is 1 - exp(-(s - 1) dt / tau), one step late by Nengo's update semantics.
  const double tau = 0.01, dt = 0.001;
  Network net;
  net.node("one", constant_node(Eigen::VectorXd::Ones(1)));
  net.node("out", passthrough_node(1));
  net.connect(*net.find_node("one"), *net.find_node("out")).synapse(Synapse::lowpass(tau));
  net.probe("out", *net.find_node("out"));
  const auto sim = run(net, 50, dt);
  const ProbeData& p = probe(*sim, "out");
  ASSERT_EQ(p.samples(), 50u);
  for (std::size_t s = 1; s <= 50; ++s) {
    EXPECT_NEAR(p.t[s - 1], s * dt, 1e-12);
    EXPECT_NEAR(p.at(s - 1, 0), 1.0 - std::exp(-(s - 1.0) * dt / tau), 1e-12) << "step " << s;
  }
}

TEST(ReferenceSimulator, AFilteredProbeReadsTheFilterOneStepLateAsAConnectionDoes) {
  // Nengo's probe synapse is an update, as a connection's is: the probe of a unit step through
  // Lowpass(tau) reads 1 - exp(-(s - 1) dt / tau) at step s, the same as the passthrough node
  // fed by that synapse (the test above), not the value one step ahead.
  const double tau = 0.01, dt = 0.001;
  Network net;
  net.node("one", constant_node(Eigen::VectorXd::Ones(1)));
  net.probe("filtered", *net.find_node("one")).synapse(Synapse::lowpass(tau));
  const auto sim = run(net, 20, dt);
  const ProbeData& p = probe(*sim, "filtered");
  ASSERT_EQ(p.samples(), 20u);
  for (std::size_t s = 1; s <= 20; ++s)
    EXPECT_NEAR(p.at(s - 1, 0), 1.0 - std::exp(-(s - 1.0) * dt / tau), 1e-12) << "step " << s;
}

TEST(ReferenceSimulator, ACurrentProbeRecordsBiasPlusEncodedInputPlusNeuronInput) {
  // J = bias + gain e x / radius + gain w (a .neurons connection is scaled by the gains, as
  // Nengo's): x = 0.3 through no synapse, and 2 into neuron 1's input.
  Network net(3);
  auto& a = net.ensemble("a", 2, 1).radius(2.0);
  net.node("x", constant_node(Eigen::VectorXd::Constant(1, 0.3)));
  net.node("w", constant_node(Eigen::VectorXd::Constant(1, 2.0)));
  net.connect(*net.find_node("x"), a).synapse(Synapse::none());
  net.connect(*net.find_node("w"), a.neurons()[frontend::Slice{{1}, std::nullopt}])
      .synapse(Synapse::none());
  net.probe("J", a.neurons()).attr(frontend::Probe::Attr::current);
  const BuiltModel m = frontend::build(net, {0.001});
  const auto sim = run(net, 3);
  const ProbeData& p = probe(*sim, "J");
  ASSERT_EQ(p.samples(), 3u);
  const BuiltEnsemble& e = m.ensembles[0];
  for (std::size_t s = 0; s < 3; ++s)
    for (Eigen::Index i = 0; i < 2; ++i) {
      const double direct = i == 1 ? e.gain[1] * 2.0 : 0.0;
      EXPECT_NEAR(p.at(s, static_cast<std::size_t>(i)),
                  e.bias[i] + e.scaled_encoders(i, 0) * 0.3 + direct, 1e-12);
    }
  EXPECT_NEAR(e.scaled_encoders(0, 0), e.gain[0] * e.encoders(0, 0) / 2.0, 1e-12);
}

// The currents into .neurons are summed two to a pass: three of them (two filtered, one not)
// take both kinds of pass. c into neuron i is gain_i c, and through Lowpass(tau) after s steps
// 1 - exp(-s dt / tau) of it (the filter's output is read a step late).
Network three_neuron_inputs(double last) {
  Network net(5);
  auto& a = net.ensemble("a", 2, 1);
  const double values[] = {1.0, 2.0, last};
  const Synapse synapses[] = {Synapse::lowpass(0.005), Synapse::lowpass(0.02), Synapse::none()};
  for (int k = 0; k < 3; ++k) {
    const std::string name = "c" + std::to_string(k);
    net.node(name, constant_node(Eigen::VectorXd::Constant(2, values[k])));
    net.connect(*net.find_node(name), a.neurons()).synapse(synapses[k]);
  }
  net.probe("J", a.neurons()).attr(frontend::Probe::Attr::current);
  return net;
}

TEST(ReferenceSimulator, CurrentsIntoNeuronsSumWhateverTheirNumber) {
  const Network net = three_neuron_inputs(4.0);
  const BuiltModel m = frontend::build(net, {0.001});
  const auto sim = run(net, 10);
  const ProbeData& p = probe(*sim, "J");
  ASSERT_EQ(p.samples(), 10u);
  const BuiltEnsemble& e = m.ensembles[0];
  for (std::size_t s = 0; s < 10; ++s)
    for (Eigen::Index i = 0; i < 2; ++i) {
      const double k = static_cast<double>(s) * 0.001;
      const double input = 1.0 * -std::expm1(-k / 0.005) + 2.0 * -std::expm1(-k / 0.02) + 4.0;
      EXPECT_NEAR(p.at(s, static_cast<std::size_t>(i)), e.bias[i] + e.gain[i] * input, 1e-12)
          << "step " << s << ", neuron " << i;
    }
}

TEST(ReferenceSimulator, ANonFiniteCurrentInTheLastPassStopsTheRun) {
  // 1e308 x a gain above 1.8 overflows in the third current, the pass of one.
  const Network net = three_neuron_inputs(1e308);
  const BuiltModel m = frontend::build(net, {0.001});
  ASSERT_GT(m.ensembles[0].gain.minCoeff(), 1.8);
  auto sim = backend("reference").compile(m);
  try {
    sim->run_steps(3);
    FAIL() << "expected a SimulationError";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("ensemble 'a' at t = 0.001 s: the input current of "
                                         "neuron 0 is not finite (inf)"),
              std::string::npos)
        << e.what();
  }
}

TEST(ReferenceSimulator, LowpassZeroIsAOneStepDelaySoALoopThroughItRuns) {
  // out = 1 + out through Lowpass(0): no filtering, but as in Nengo the value is read a step
  // late, so the loop is no algebraic loop and out after s steps is s (with no synapse it
  // would be refused).
  const auto loop = [](const Synapse& s) {
    Network net;
    net.node("one", constant_node(Eigen::VectorXd::Ones(1)));
    net.node("out", passthrough_node(1));
    net.connect(*net.find_node("one"), *net.find_node("out")).synapse(Synapse::none());
    net.connect(*net.find_node("out"), *net.find_node("out")).synapse(s);
    net.probe("out", *net.find_node("out"));
    return net;
  };
  const auto sim = run(loop(Synapse::lowpass(0)), 20);
  const ProbeData& p = probe(*sim, "out");
  for (std::size_t s = 1; s <= 20; ++s) EXPECT_EQ(p.at(s - 1, 0), static_cast<double>(s)) << s;
  EXPECT_THROW(frontend::build(loop(Synapse::none()), {0.001}), BuildError);
  // Triangle(0) passes through too, with the same delay.
  const auto tri = run(loop(Synapse::triangle(0)), 20);
  for (std::size_t s = 1; s <= 20; ++s)
    EXPECT_EQ(probe(*tri, "out").at(s - 1, 0), static_cast<double>(s)) << s;
}

TEST(ReferenceSimulator, LinearFilterSynapseIsReadAStepLate) {
  // A unit step through a second-order LinearFilter: the value visible at step s is the
  // filter's output after s - 1 steps (0 at the first step).
  const Synapse syn = Synapse::linear_filter({1}, {1.5831434944115278e-05, 0.00238732414637843, 1});
  Network net;
  net.node("one", constant_node(Eigen::VectorXd::Ones(1)));
  net.node("out", passthrough_node(1));
  net.connect(*net.find_node("one"), *net.find_node("out")).synapse(syn);
  net.probe("out", *net.find_node("out"));
  const auto sim = run(net, 100);
  FilterState f(discretize(syn, 0.001), 1);
  double expected = 0;
  for (std::size_t s = 0; s < 100; ++s) {
    EXPECT_EQ(probe(*sim, "out").at(s, 0), expected) << s;
    const double one = 1;
    f.step(&one, &expected);
  }
}

TEST(ReferenceSimulator, SpikesArriveExactlyDelayStepsLaterThroughSparseFanOut) {
  // Neurons 0 and 2 of a 3-neuron ensemble reach a 2-input node through a sparse transform
  // with a 3-step delay and no synapse: out[s + 3] = W * spikes[s].
  Network net(5);
  auto& a = net.ensemble("a", 3, 1);
  net.node("drive", constant_node(Eigen::VectorXd::Constant(1, 0.9)));
  net.connect(*net.find_node("drive"), a);
  net.node("out", passthrough_node(2));
  Eigen::SparseMatrix<double> W(2, 3);
  W.insert(0, 0) = 0.5;
  W.insert(1, 2) = -2.0;
  W.insert(0, 2) = 1.5;
  net.connect(a.neurons(), *net.find_node("out"))
      .transform(Transform::sparse_matrix(W))
      .synapse(Synapse::none())
      .delay_steps(3);
  net.probe("spikes", a.neurons());
  net.probe("out", *net.find_node("out"));
  const auto sim = run(net, 500);
  const ProbeData& spikes = probe(*sim, "spikes");
  const ProbeData& out = probe(*sim, "out");
  double total = 0;
  for (std::size_t s = 0; s < 500; ++s) {
    const double e0 = s >= 3 ? 0.5 * spikes.at(s - 3, 0) + 1.5 * spikes.at(s - 3, 2) : 0.0;
    const double e1 = s >= 3 ? -2.0 * spikes.at(s - 3, 2) : 0.0;
    EXPECT_DOUBLE_EQ(out.at(s, 0), e0) << "step " << s;
    EXPECT_DOUBLE_EQ(out.at(s, 1), e1) << "step " << s;
    total += spikes.at(s, 0) + spikes.at(s, 1) + spikes.at(s, 2);
  }
  EXPECT_GT(total, 0.0);  // the test saw spikes
  // Spikes are 1/dt high.
  for (std::size_t s = 0; s < 500; ++s)
    for (std::size_t i = 0; i < 3; ++i)
      EXPECT_TRUE(spikes.at(s, i) == 0.0 || spikes.at(s, i) == 1000.0);
}

TEST(ReferenceSimulator, SampleEveryRecordsEveryNthStep) {
  Network net;
  net.node("c", sine_node(1.0, 1.0));
  net.probe("c", *net.find_node("c")).sample_every(0.01);
  const auto sim = run(net, 1000);
  const ProbeData& p = probe(*sim, "c");
  ASSERT_EQ(p.samples(), 100u);
  EXPECT_NEAR(p.t[0], 0.01, 1e-12);
  EXPECT_NEAR(p.at(0, 0), std::sin(2 * M_PI * 0.01), 1e-12);
  EXPECT_NEAR(p.t[99], 1.0, 1e-12);
}

// An integrator without direct feedthrough: its output is its state, so a loop through it
// with no synapse is not an algebraic loop.
class Integrator final : public NodeModel {
 public:
  std::size_t size_in() const override { return 1; }
  std::size_t size_out() const override { return 1; }
  bool direct_feedthrough() const override { return false; }
  void output(double, std::span<const double>, std::span<double> out) override { out[0] = x_; }
  void advance(double, std::span<const double> in) override { x_ += 0.001 * in[0]; }
  std::unique_ptr<NodeModel> clone() const override { return std::make_unique<Integrator>(); }
  std::string describe() const override { return "integrator"; }

 private:
  double x_ = 1.0;
};

TEST(ReferenceSimulator, LoopThroughANodeWithoutFeedthroughRuns) {
  // dx/dt = -x through a passthrough gain of -1 and no synapses: x(t) = (1 - dt)^steps, and
  // the probe's sample at t = k dt is the state after k steps (NodeModel::stateful).
  Network net;
  net.node("int", std::make_shared<Integrator>());
  net.node("neg", passthrough_node(1));
  net.connect(*net.find_node("int"), *net.find_node("neg"))
      .synapse(Synapse::none())
      .transform(Transform::of(-1));
  net.connect(*net.find_node("neg"), *net.find_node("int")).synapse(Synapse::none());
  net.probe("x", *net.find_node("int"));
  const auto sim = run(net, 1000);
  const ProbeData& p = probe(*sim, "x");
  EXPECT_NEAR(p.at(0, 0), 1 - 0.001, 1e-15);
  EXPECT_NEAR(p.at(999, 0), std::pow(1 - 0.001, 1000), 1e-12);
}

TEST(ReferenceSimulator, NonFiniteNodeOutputStopsWithDataKept) {
  Network net;
  net.node("bad",
           time_function_node(
               1, [](double t, std::span<double> out) { out[0] = t > 0.0105 ? NAN : t; }, "bad"));
  net.probe("bad", *net.find_node("bad"));
  auto sim = backend("reference").compile(frontend::build(net, {0.001}));
  try {
    sim->run_steps(100);
    FAIL() << "expected a SimulationError";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("node 'bad' output[0] is not finite at t = 0.011"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(probe(*sim, "bad").samples(), 10u);
}

TEST(ReferenceSimulator, CommunicationChannelTracksTheEquallyFilteredInput) {
  const frontend::ModelFile f = channel();
  auto sim = backend("reference").compile(frontend::build(f.network, {f.run.dt}));
  sim->run_steps(10000);
  const ProbeData& stim = probe(*sim, "stim");
  const ProbeData& b = probe(*sim, "b");
  // The input passes two Lowpass(0.005) synapses and the probe's Lowpass(0.01), each one step
  // late; filter the recorded input the same way and compare.
  std::vector<double> x(stim.samples()), y(stim.samples());
  for (std::size_t s = 0; s < x.size(); ++s) x[s] = stim.at(s, 0);
  for (double tau : {0.005, 0.005}) {
    FilterState f1(discretize(Synapse::lowpass(tau), 0.001), 1);
    double prev = 0;
    for (std::size_t s = 0; s < x.size(); ++s) {
      double out;
      f1.step(&x[s], &out);
      y[s] = prev;  // visible one step later
      prev = out;
    }
    x = y;
  }
  FilterState probe_filter(discretize(Synapse::lowpass(0.01), 0.001), 1);
  double se = 0;
  std::size_t count = 0;
  for (std::size_t s = 0; s < x.size(); ++s) {
    double ref;
    probe_filter.step(&x[s], &ref);
    if (s < 200) continue;  // skip the start-up transient
    se += (b.at(s, 0) - ref) * (b.at(s, 0) - ref);
    ++count;
  }
  const double rmse = std::sqrt(se / static_cast<double>(count));
  EXPECT_LT(rmse, 0.05) << "channel rmse";
}

TEST(ReferenceSimulator, SameSeedSameBitsOtherSeedOtherData) {
  auto data = [](std::uint64_t seed) {
    frontend::ModelFile f = channel();
    f.network.set_seed(seed);
    auto sim = backend("reference").compile(frontend::build(f.network, {f.run.dt}));
    sim->run_steps(2000);
    return sim->probe_data();
  };
  const auto a = data(1), b = data(1), c = data(2);
  ASSERT_EQ(a.size(), 3u);
  for (std::size_t p = 0; p < a.size(); ++p) EXPECT_TRUE(a[p] == b[p]) << a[p].name;
  EXPECT_NE(a[1].values, c[1].values);
  ASSERT_TRUE(a[2].sparse);  // the unfiltered spike probe
  EXPECT_NE(a[2].index, c[2].index);
}

TEST(ReferenceSimulator, RunningInPiecesEqualsRunningAtOnce) {
  const frontend::ModelFile f = channel();
  const BuiltModel m = frontend::build(f.network, {f.run.dt});
  auto whole = backend("reference").compile(m);
  whole->run_steps(1000);
  auto pieces = backend("reference").compile(m);
  pieces->run_steps(300);
  pieces->run_steps(700);
  for (std::size_t p = 0; p < whole->probe_data().size(); ++p)
    EXPECT_TRUE(whole->probe_data()[p] == pieces->probe_data()[p]) << whole->probe_data()[p].name;
}

TEST(ReferenceSimulator, UnknownBackendListsTheKnownOnes) {
  try {
    backend("gpu");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("known: reference"), std::string::npos);
  }
}

}  // namespace
}  // namespace nefsim
