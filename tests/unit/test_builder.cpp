// The builder: sampled parameters, seeding, decoders, and the graph checks.

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "nefsim/core/errors.hpp"
#include "nefsim/frontend/builder.hpp"
#include "nefsim/frontend/model_file.hpp"
#include "nefsim/run/load.hpp"

namespace nefsim::frontend {
namespace {

// The model files with nefsim's shipped node models.
using nefsim::parse_model_text;

BuiltModel build_text(const std::string& yaml) {
  const ModelFile f = parse_model_text(yaml, "model.yaml");
  return build(f.network, {f.run.dt});
}

std::string build_error(const std::string& yaml) {
  try {
    build_text(yaml);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Builder, GainAndBiasPlaceInterceptsAndMaxRates) {
  Network net(3);
  net.ensemble("a", 50, 1);
  net.node("sink", passthrough_node(1));
  net.connect(*net.find_ensemble("a"), *net.find_node("sink"));
  const BuiltModel m = build(net, {0.001});
  const BuiltEnsemble& a = m.ensembles[0];
  for (std::size_t i = 0; i < a.n_neurons; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    EXPECT_GE(a.intercepts[k], -1.0);
    EXPECT_LT(a.intercepts[k], 1.0);
    EXPECT_GE(a.max_rates[k], 200.0);
    EXPECT_LT(a.max_rates[k], 400.0);
    // At x = 1 along the encoder the neuron fires at its max rate; below the intercept, not at all.
    EXPECT_NEAR(a.neuron->rate(a.gain[k] + a.bias[k]), a.max_rates[k], 1e-9 * a.max_rates[k]);
    EXPECT_EQ(a.neuron->rate(a.gain[k] * (a.intercepts[k] - 1e-6) + a.bias[k]), 0.0);
    EXPECT_GT(a.neuron->rate(a.gain[k] * (a.intercepts[k] + 1e-3) + a.bias[k]), 0.0);
    EXPECT_NEAR(std::abs(a.encoders(k, 0)), 1.0, 1e-15);
  }
}

TEST(Builder, UnrelatedObjectsDoNotChangeAnEnsemblesNumbers) {
  auto make = [](std::uint64_t seed, bool extra) {
    Network net(seed);
    if (extra) net.ensemble("other", 30, 2);
    net.ensemble("a", 40, 2);
    return build(net, {0.001});
  };
  const BuiltModel base = make(7, false), with_extra = make(7, true), other_seed = make(8, false);
  const BuiltEnsemble& a = base.ensembles[0];
  const BuiltEnsemble& a2 = with_extra.ensembles[1];
  EXPECT_EQ(a.encoders, a2.encoders);
  EXPECT_EQ(a.gain, a2.gain);
  EXPECT_EQ(a.bias, a2.bias);
  EXPECT_EQ(a.eval_points, a2.eval_points);
  EXPECT_NE(a.encoders, other_seed.ensembles[0].encoders);
}

TEST(Builder, EnsembleSeedOverridesTheNetworkSeed) {
  auto make = [](std::uint64_t net_seed) {
    Network net(net_seed);
    net.ensemble("a", 20, 1).seed(99);
    return build(net, {0.001});
  };
  EXPECT_EQ(make(1).ensembles[0].gain, make(2).ensembles[0].gain);
}

TEST(Builder, HundredLifNeuronsDecodeIdentityWithinTwoPercentOfRadius) {
  for (double radius : {1.0, 2.5}) {
    Network net(1);
    net.ensemble("a", 100, 1).radius(radius);
    net.node("sink", passthrough_node(1));
    net.connect(*net.find_ensemble("a"), *net.find_node("sink"));
    const BuiltModel m = build(net, {0.001});
    ASSERT_NE(m.connections[0].decoded(), nullptr);
    EXPECT_LT(m.connections[0].decoded()->solve.rmses[0], 0.02 * radius) << "radius " << radius;
    // Nengo's default for 1-D, 100 neurons
    EXPECT_EQ(m.connections[0].decoded()->solve.n_eval_points, 750u);
  }
}

// The builder hands the solver sorted eval points and reordered neurons (1-D) to skip silent
// neurons; the decoders must still be Nengo's LstsqL2 solution, in the ensemble's order.
TEST(Builder, DecodersEqualADenseNormalEquationSolveInNeuronOrder) {
  for (int d : {1, 2}) {
    Network net(4);
    net.ensemble("a", 300, d);
    net.node("sink", passthrough_node(static_cast<std::size_t>(d)));
    net.connect(*net.find_ensemble("a"), *net.find_node("sink"));
    const BuiltModel m = build(net, {0.001});
    const BuiltEnsemble& a = m.ensembles[0];
    Eigen::MatrixXd A = a.eval_points * a.scaled_encoders.transpose();
    A.rowwise() += a.bias.transpose();
    a.neuron->rates(A.data(), A.data(), static_cast<std::size_t>(A.size()));
    const double sigma = 0.1 * A.maxCoeff();
    Eigen::MatrixXd G = A.transpose() * A;
    G.diagonal().array() += static_cast<double>(A.rows()) * sigma * sigma;
    const Eigen::MatrixXd expected = G.llt().solve(A.transpose() * a.eval_points).transpose();
    const Eigen::MatrixXd& got = m.connections[0].decoded()->decoders;
    EXPECT_LT((got - expected).norm() / expected.norm(), 1e-9) << "d = " << d;
    const Eigen::VectorXd rmse =
        ((A * expected.transpose() - a.eval_points).array().square().colwise().mean()).sqrt();
    EXPECT_LT((m.connections[0].decoded()->solve.rmses - rmse).cwiseAbs().maxCoeff(), 1e-12)
        << "d = " << d;
  }
}

TEST(Builder, DecodedFunctionIsSolvedForItsTargets) {
  Network net(1);
  net.ensemble("a", 200, 1);
  net.node("sink", passthrough_node(1));
  net.connect(*net.find_ensemble("a"), *net.find_node("sink")).function(named_function("square"));
  const BuiltModel m = build(net, {0.001});
  const BuiltConnection& c = m.connections[0];
  // Decode x^2 at a few points from the ideal rates and compare with the target.
  const BuiltEnsemble& a = m.ensembles[0];
  for (double x : {-0.8, -0.3, 0.0, 0.4, 0.9}) {
    Eigen::VectorXd J = a.scaled_encoders.col(0) * x + a.bias;
    Eigen::VectorXd r(J.size());
    a.neuron->rates(J.data(), r.data(), static_cast<std::size_t>(J.size()));
    EXPECT_NEAR((c.decoded()->decoders * r)(0), x * x, 0.03) << "x = " << x;
  }
}

TEST(Builder, ConnectionsIntoNeuronsAreScaledByTheirGains) {
  Network net(1);
  net.node("in", constant_node(Eigen::VectorXd::Ones(1)));
  net.ensemble("b", 3, 1);
  net.connect(*net.find_node("in"), net.find_ensemble("b")->neurons())
      .transform(Transform::matrix(Eigen::MatrixXd::Constant(3, 1, 2.0)));
  const BuiltModel m = build(net, {0.001});
  const Eigen::MatrixXd W(m.connections[0].weights);
  for (Eigen::Index i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(W(i, 0), 2.0 * m.ensembles[0].gain[i]);
}

TEST(Builder, DirectConnectionsOrderPreBeforePost) {
  const BuiltModel m = build_text(R"(
nodes:
  - {name: late, size_in: 1}
  - {name: early, output: 1.0}
ensembles:
  - {name: a, n_neurons: 10, dimensions: 1}
connections:
  - {pre: a, post: late, synapse: null}
  - {pre: early, post: a, synapse: null}
)");
  std::vector<std::string> order;
  for (const auto& u : m.order)
    order.push_back(u.kind == BuiltModel::Unit::Kind::ensemble ? m.ensembles[u.index].name
                                                               : m.nodes[u.index].name);
  auto pos = [&](const std::string& n) {
    return std::find(order.begin(), order.end(), n) - order.begin();
  };
  EXPECT_LT(pos("early"), pos("a"));
  EXPECT_LT(pos("a"), pos("late"));
}

// --- Bad input found by the graph checks, reported at the model-file location. -------------

TEST(BuilderErrors, AlgebraicLoopNamesTheCycleAndItsLocation) {
  const std::string msg = build_error(R"(ensembles:
  - {name: a, n_neurons: 10, dimensions: 1}
  - {name: b, n_neurons: 10, dimensions: 1}
connections:
  - {pre: a, post: b, synapse: null}
  - {pre: b, post: a, synapse: null}
)");
  EXPECT_NE(msg.find("model.yaml:5:5: connections[0]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("algebraic loop a -> b -> a"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'a -> b', 'b -> a'"), std::string::npos) << msg;
}

TEST(BuilderErrors, LoopThroughASynapseOrDelayIsFine) {
  EXPECT_NO_THROW(build_text(R"(ensembles:
  - {name: a, n_neurons: 10, dimensions: 1}
  - {name: b, n_neurons: 10, dimensions: 1}
connections:
  - {pre: a, post: b, synapse: null}
  - {pre: b, post: a, synapse: null, delay_steps: 1}
  - {pre: a, post: a}
)"));
}

TEST(BuilderErrors, DimensionMismatchSaysWhatFits) {
  const std::string msg = build_error(R"(nodes:
  - {name: stim, output: [1, 2]}
ensembles:
  - {name: a, n_neurons: 10, dimensions: 1}
connections:
  - {pre: stim, post: a}
)");
  EXPECT_NE(msg.find("model.yaml:6:5: connections[0]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("gives 2 values but post 'a' takes 1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("1x2"), std::string::npos) << msg;
}

TEST(BuilderErrors, TransformShapeMustMatchPre) {
  const std::string msg = build_error(R"(nodes:
  - {name: stim, output: [1, 2]}
ensembles:
  - {name: a, n_neurons: 10, dimensions: 1}
connections:
  - {pre: stim, post: a, transform: [[1, 2, 3]]}
)");
  EXPECT_NE(msg.find("takes 3 inputs but pre 'stim' gives 2"), std::string::npos) << msg;
}

TEST(BuilderErrors, SliceOutOfRange) {
  const std::string msg = build_error(R"(ensembles:
  - {name: a, n_neurons: 10, dimensions: 2}
  - {name: b, n_neurons: 10, dimensions: 1}
connections:
  - {pre: "a[2]", post: b}
)");
  EXPECT_NE(msg.find("index 2 is out of range for size 2"), std::string::npos) << msg;
}

TEST(BuilderErrors, SampleEveryMustBeWholeSteps) {
  const std::string msg = build_error(R"(nodes:
  - {name: stim, output: 1.0}
probes:
  - {name: p, target: stim, sample_every: 0.0015}
)");
  EXPECT_NE(msg.find("model.yaml:4:5: probes[0]: probe 'p': sample_every"), std::string::npos)
      << msg;
}

TEST(BuilderErrors, ImpossibleMaxRateNamesTheEnsemble) {
  const std::string msg = build_error(R"(ensembles:
  - {name: a, n_neurons: 10, dimensions: 1, max_rates: {uniform: [600, 700]}}
)");
  EXPECT_NE(msg.find("ensemble 'a'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("max_rates"), std::string::npos) << msg;
}

TEST(BuilderErrors, NodeWithoutInputCannotBeAPost) {
  Network net;
  net.node("c", constant_node(Eigen::VectorXd::Ones(1)));
  net.node("d", constant_node(Eigen::VectorXd::Ones(1)));
  net.connect(*net.find_node("c"), *net.find_node("d"));
  try {
    build(net, {0.001});
    FAIL() << "expected an error";
  } catch (const BuildError& e) {
    EXPECT_NE(std::string(e.what()).find("node 'd' takes no input"), std::string::npos) << e.what();
  }
}

// Explicit eval points are as many as are given, as in Nengo, for an ensemble and for a
// connection of its own; n_eval_points, when set, still has to agree.
TEST(Builder, ExplicitEvalPointsAreAsManyAsGiven) {
  Network net(1);
  Eigen::MatrixXd points(7, 1);
  points << -0.9, -0.6, -0.3, 0.0, 0.3, 0.6, 0.9;
  net.ensemble("a", 30, 1).eval_points(std::make_shared<Samples>(points));
  net.node("sink", passthrough_node(1));
  net.connect(*net.find_ensemble("a"), *net.find_node("sink"));
  Eigen::MatrixXd own(3, 1);
  own << -0.5, 0.0, 0.5;
  net.connect(*net.find_ensemble("a"), *net.find_node("sink"))
      .name("own")
      .eval_points(std::make_shared<Samples>(own));
  const BuiltModel m = build(net, {0.001});
  EXPECT_EQ(m.ensembles[0].eval_points, points);
  EXPECT_EQ(m.connections[0].decoded()->solve.n_eval_points, 7u);
  EXPECT_EQ(m.connections[1].decoded()->solve.n_eval_points, 3u);

  net.ensembles()[0].n_eval_points(5);
  EXPECT_THROW(build(net, {0.001}), BuildError);
}

// Explicit decoders (Nengo's NoSolver) and full weights, from a model file.
TEST(Builder, ExplicitDecodersAndFullWeights) {
  const BuiltModel m = build_text(R"(ensembles:
  - {name: a, n_neurons: 3, dimensions: 1}
  - {name: b, n_neurons: 4, dimensions: 2}
connections:
  - {pre: a, post: "b[1]", name: given, decoders: [[1], [2], [3]], transform: 2}
  - {pre: a, post: "b[1]", name: full, decoders: [[1], [2], [3]], transform: 2, weights: true}
  - {pre: a, post: "b[0]", name: nnls, solver: nnls, weights: true}
  - {pre: a, post: "b[0]", name: l2, weights: true}
)");
  ASSERT_EQ(m.connections.size(), 4u);
  const Eigen::RowVector3d D(1, 2, 3);
  const BuiltConnection& given = m.connections[0];
  EXPECT_EQ(given.sink, SinkKind::ensemble);
  ASSERT_NE(given.decoded(), nullptr);
  EXPECT_EQ(given.decoded()->decoders, Eigen::MatrixXd(D));
  EXPECT_EQ(given.decoded()->solve.solver, "explicit decoders");
  EXPECT_EQ(given.decoded()->solve.rmses.size(), 0);
  EXPECT_EQ(given.decoded()->problem->solver, nullptr);
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(2, 3);
  expected.row(1) = 2 * D;
  EXPECT_EQ(Eigen::MatrixXd(given.weights), expected);

  // Full weights: the post's scaled encoders x transform x decoders, into its neurons.
  const BuiltEnsemble& b = m.ensembles[1];
  const BuiltConnection& full = m.connections[1];
  EXPECT_EQ(full.sink, SinkKind::neurons);
  EXPECT_EQ(full.sink_index, 1u);
  const Eigen::MatrixXd W = b.scaled_encoders.col(1) * (2 * D);
  EXPECT_LT((Eigen::MatrixXd(full.weights) - W).cwiseAbs().maxCoeff(), 1e-12 * W.norm());

  // A non-compositional solver solves for them: one NNLS per post neuron, targets its input
  // currents x * scaled_encoders(j, 0) at the eval points.
  const BuiltConnection& nnls = m.connections[2];
  EXPECT_EQ(nnls.sink, SinkKind::neurons);
  const Eigen::MatrixXd Wn(nnls.weights);
  ASSERT_EQ(Wn.rows(), 4);
  ASSERT_EQ(Wn.cols(), 3);
  EXPECT_GE(Wn.minCoeff(), 0.0);
  EXPECT_EQ(nnls.decoded()->decoders, Wn);
  EXPECT_EQ(nnls.decoded()->solve.solver, "nnls()");
  EXPECT_EQ(nnls.decoded()->solve.rmses.size(), 4);
  const DecodeProblem& problem = *nnls.decoded()->problem;
  ASSERT_EQ(problem.targets.cols(), 4);
  EXPECT_LT((problem.targets - problem.eval_points.col(0) * b.scaled_encoders.col(0).transpose())
                .cwiseAbs()
                .maxCoeff(),
            1e-12);
  EXPECT_EQ(Eigen::MatrixXd(problem.transform), Eigen::MatrixXd::Identity(4, 4));

  // A compositional solver's full weights are its decoders times the encoders.
  const BuiltConnection& l2 = m.connections[3];
  EXPECT_EQ(l2.decoded()->decoders.rows(), 1);
  const Eigen::MatrixXd Wl = b.scaled_encoders.col(0) * l2.decoded()->decoders;
  EXPECT_LT((Eigen::MatrixXd(l2.weights) - Wl).cwiseAbs().maxCoeff(), 1e-12 * Wl.norm());
}

TEST(BuilderErrors, ExplicitDecodersAndFullWeights) {
  const std::string objects = R"(nodes:
  - {name: s, output: 1.0}
ensembles:
  - {name: a, n_neurons: 3, dimensions: 1}
  - {name: b, n_neurons: 4, dimensions: 1}
connections:
)";
  std::string msg =
      build_error(objects + "  - {pre: a, post: b, decoders: [[1, 2], [3, 4], [5, 6]]}\n");
  EXPECT_NE(msg.find("model.yaml:7:5: connections[0]: connection 'a -> b'.decoders: expected 3x1 "
                     "(pre 'a' neurons x the 1 values the connection decodes), got 3x2"),
            std::string::npos)
      << msg;
  msg = build_error(objects + "  - {pre: s, post: b, decoders: [[1]]}\n");
  EXPECT_NE(msg.find("connection 's -> b'.decoders: only a decoded connection"), std::string::npos)
      << msg;
  msg = build_error(objects +
                    "  - {pre: a, post: b.neurons, transform: [[1], [1], [1], [1]], "
                    "weights: true}\n");
  EXPECT_NE(msg.find("connection 'a -> b.neurons'.weights: full weights need"), std::string::npos)
      << msg;
  msg = build_error(objects + "  - {pre: a, post: b, solver: nnls, decoders: [[1], [2], [3]]}\n");
  EXPECT_NE(msg.find("explicit decoders replace the solve"), std::string::npos) << msg;
  msg = build_error(objects + "  - {pre: a, post: b, decoders: [[1], [.nan], [3]]}\n");
  EXPECT_NE(msg.find("decoders[1][0]: connection 'a -> b': expected a finite number"),
            std::string::npos)
      << msg;
}

}  // namespace
}  // namespace nefsim::frontend
