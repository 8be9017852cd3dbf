// Random neuron-to-neuron connectivity (Transform::random_sparse): the number of synapses,
// self-connections, the weights' distribution, seeding, memory, and the model file's errors.

#include <cmath>
#include <cstdint>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "error_of.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/frontend/builder.hpp"
#include "nefsim/frontend/model_file.hpp"
#include "nefsim/run/load.hpp"

namespace nefsim::frontend {
namespace {

// The model files with nefsim's shipped node models.
using nefsim::parse_model_text;
using SparseMatrix = Eigen::SparseMatrix<double>;

Transform random_sparse(double p, DistributionPtr weight, bool allow_self = false) {
  RandomSparse r;
  r.p = p;
  r.weight = std::move(weight);
  r.allow_self = allow_self;
  return Transform::random_sparse(std::move(r));
}

DistributionPtr constant(double w) {
  return std::make_shared<Samples>(Eigen::MatrixXd::Constant(1, 1, w));
}

// Ensembles of gain 1 and bias 0, so the built weights are the transform's.
Ensemble& raw_ensemble(Network& net, const std::string& name, int n) {
  return net.ensemble(name, n, 1).gain(constant(1.0)).bias(constant(0.0));
}

// One connection pre.neurons -> post.neurons built, its weights (post x pre).
SparseMatrix built_weights(const Network& net) {
  return build(net, {0.001}).connections.at(0).weights;
}

// The weights of a.neurons (n_pre) -> b.neurons (n_post) through t, both ensembles raw.
SparseMatrix weights_between(std::uint64_t seed, int n_pre, int n_post, Transform t) {
  Network net(seed);
  raw_ensemble(net, "a", n_pre);
  raw_ensemble(net, "b", n_post);
  net.connect(net.find_ensemble("a")->neurons(), net.find_ensemble("b")->neurons())
      .transform(std::move(t));
  return built_weights(net);
}

// The count of a Binomial(n, p) draw lies within 4 standard deviations of n p.
void expect_binomial(double count, double n, double p) {
  const double sd = std::sqrt(n * p * (1 - p));
  EXPECT_LE(std::abs(count - n * p), 4 * sd)
      << count << " synapses of " << n << " pairs at p " << p;
}

TEST(RandomSparse, SynapseCountIsBinomial) {
  for (const double p : {0.02, 0.3}) {
    const SparseMatrix W = weights_between(5, 700, 500, random_sparse(p, constant(1.0)));
    ASSERT_EQ(W.rows(), 500);
    ASSERT_EQ(W.cols(), 700);
    expect_binomial(static_cast<double>(W.nonZeros()), 500.0 * 700.0, p);
    // Each pre neuron's fan-out is Binomial(500, p) too: its mean over 700 columns is within
    // 4 standard errors of 500 p.
    double sum_sq = 0;
    for (Eigen::Index c = 0; c < W.cols(); ++c) {
      const double k = static_cast<double>(W.col(c).nonZeros()) - 500 * p;
      sum_sq += k * k;
    }
    // The variance of the fan-outs: 500 p (1 - p), within 20% at 700 samples (its relative
    // standard error is about sqrt(2 / 700) = 5%).
    EXPECT_NEAR(sum_sq / 700, 500 * p * (1 - p), 0.2 * 500 * p * (1 - p));
  }
}

TEST(RandomSparse, EdgeProbabilitiesGiveNoneOrAll) {
  for (const double p : {0.0, 1.0}) {
    EXPECT_EQ(weights_between(1, 30, 20, random_sparse(p, constant(1.0))).nonZeros(),
              p == 0 ? 0 : 600);
  }
}

TEST(RandomSparse, NoSelfConnectionsUnlessAllowed) {
  for (const bool allow : {false, true}) {
    Network net(2);
    raw_ensemble(net, "a", 400);
    const Endpoint a = net.find_ensemble("a")->neurons();
    net.connect(a, a).transform(random_sparse(0.5, constant(1.0), allow));
    const SparseMatrix W = built_weights(net);
    Eigen::Index diagonal = 0;
    for (Eigen::Index i = 0; i < 400; ++i) diagonal += W.coeff(i, i) != 0.0;
    if (allow) {
      expect_binomial(static_cast<double>(diagonal), 400, 0.5);
      expect_binomial(static_cast<double>(W.nonZeros()), 400.0 * 400.0, 0.5);
    } else {
      EXPECT_EQ(diagonal, 0);
      expect_binomial(static_cast<double>(W.nonZeros()), 400.0 * 399.0, 0.5);
    }
  }
}

TEST(RandomSparse, SlicedEndsExcludeTheSameNeuronsNotTheSameIndices) {
  // pre a[100:200] -> post a: the self pairs are (row 100 + c, column c) of the slice's matrix.
  Network net(3);
  raw_ensemble(net, "a", 200);
  const Endpoint a = net.find_ensemble("a")->neurons();
  net.connect(a[Slice::range(100, 200)], a).transform(random_sparse(0.9, constant(1.0)));
  const SparseMatrix W = built_weights(net);  // 200 x 200: columns are a's neurons
  Eigen::Index self = 0, kept = 0;
  for (Eigen::Index c = 100; c < 200; ++c) {
    self += W.coeff(c, c) != 0.0;
    kept += W.coeff(c - 100, c) != 0.0;  // neuron c - 100 is not c
  }
  EXPECT_EQ(self, 0);
  EXPECT_GT(kept, 70);
  EXPECT_EQ(W.leftCols(100).nonZeros(), 0);  // neurons 0..99 are not in the pre slice
}

TEST(RandomSparse, WeightsAreDrawnFromTheDistributionAndScaledByTheGains) {
  Network net(4);
  raw_ensemble(net, "a", 300);
  net.ensemble("b", 200, 1);  // Nengo's default tuning: gains from max rates and intercepts
  net.connect(net.find_ensemble("a")->neurons(), net.find_ensemble("b")->neurons())
      .transform(random_sparse(0.2, std::make_shared<Uniform>(1.0, 3.0)));
  const BuiltModel m = build(net, {0.001});
  const SparseMatrix& W = m.connections[0].weights;
  const Eigen::VectorXd& gain = m.ensembles[1].gain;
  double sum = 0, sum_sq = 0;
  for (int c = 0; c < W.outerSize(); ++c)
    for (SparseMatrix::InnerIterator it(W, c); it; ++it) {
      const double w = it.value() / gain[it.row()];
      EXPECT_GE(w, 1.0 - 1e-12);
      EXPECT_LT(w, 3.0 + 1e-12);
      sum += w;
      sum_sq += w * w;
    }
  const double n = static_cast<double>(W.nonZeros());
  // U(1, 3): mean 2, variance 1/3; the sample mean within 4 standard errors.
  EXPECT_NEAR(sum / n, 2.0, 4 * std::sqrt(1.0 / 3.0 / n));
  EXPECT_NEAR(sum_sq / n - (sum / n) * (sum / n), 1.0 / 3.0, 0.05);
}

TEST(RandomSparse, SameSeedSameMatrixAndOtherObjectsChangeNothing) {
  auto weights = [](std::uint64_t seed, bool extra, std::optional<std::uint64_t> own) {
    Network net(seed);
    if (extra) raw_ensemble(net, "other", 50);
    raw_ensemble(net, "a", 300);
    RandomSparse r{0.1, std::make_shared<Gaussian>(0.0, 1.0), own, false};
    const Endpoint a = net.find_ensemble("a")->neurons();
    if (extra)
      net.connect(net.find_ensemble("other")->neurons(), a)
          .transform(random_sparse(0.1, constant(1.0)));
    net.connect(a, a).name("recurrent").transform(Transform::random_sparse(r));
    const BuiltModel m = build(net, {0.001});
    return SparseMatrix(m.connections.back().weights);
  };
  auto same = [](const SparseMatrix& x, const SparseMatrix& y) {
    return x.nonZeros() == y.nonZeros() && SparseMatrix(x - y).norm() == 0.0;
  };
  const SparseMatrix base = weights(7, false, std::nullopt);
  EXPECT_TRUE(same(base, weights(7, false, std::nullopt)));
  // Another ensemble and another random connection before it.
  EXPECT_TRUE(same(base, weights(7, true, std::nullopt)));
  EXPECT_FALSE(same(base, weights(8, false, std::nullopt)));
  // The connection's own seed fixes it whatever the network's.
  EXPECT_TRUE(same(weights(7, false, 99), weights(8, false, 99)));
  EXPECT_FALSE(same(weights(7, false, 99), base));
}

TEST(RandomSparse, MemoryIsProportionalToTheSynapses) {
  // 200,000 x 200,000 pairs: dense, 320 GB, which the build's memory check would refuse long
  // before; sparse at p = 2.5e-7, ~10,000 synapses.
  const SparseMatrix W = weights_between(6, 200000, 200000, random_sparse(2.5e-7, constant(1.0)));
  expect_binomial(static_cast<double>(W.nonZeros()), 4e10, 2.5e-7);
}

// --- The model file's form and its errors. ---------------------------------------------------

const char* kTwoEnsembles = R"(seed: 3
ensembles:
  - {name: a, n_neurons: 100, dimensions: 1, gain: 1, bias: 0}
  - {name: b, n_neurons: 80, dimensions: 1, gain: 1, bias: 0}
connections:
)";

BuiltModel build_text(const std::string& yaml) {
  const ModelFile f = parse_model_text(yaml, "model.yaml");
  return build(f.network, {f.run.dt});
}

TEST(RandomSparseModelFile, IsTheSameAsTheCppApi) {
  const BuiltModel m = build_text(
      std::string(kTwoEnsembles) +
      "  - {name: c, pre: a.neurons, post: b.neurons,\n"
      "     transform: {random_sparse: {p: 0.1, weight: {uniform: [-1, 1]}, seed: 11}}}\n");
  // The connection's own seed: the same matrix whatever its label (here "a.neurons ->
  // b.neurons", in the file "c") and the network seed.
  const SparseMatrix x = m.connections[0].weights,
                     y = weights_between(
                         3, 100, 80,
                         Transform::random_sparse(
                             {0.1, std::make_shared<Uniform>(-1.0, 1.0), 11, false}));
  ASSERT_GT(x.nonZeros(), 0);
  EXPECT_EQ(SparseMatrix(x - y).norm(), 0.0);
}

std::string file_error(const std::string& connection) {
  return test::error_of([&] { build_text(std::string(kTwoEnsembles) + connection); });
}

TEST(RandomSparseModelFile, ErrorsNameTheFieldAndWhere) {
  std::string msg = file_error(
      "  - {pre: a.neurons, post: b.neurons, transform: {random_sparse: {p: 1.5, weight: 1}}}\n");
  EXPECT_NE(msg.find("model.yaml:6:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("probability in [0, 1] (got 1.5)"), std::string::npos) << msg;

  msg = file_error("  - {pre: a.neurons, post: b.neurons, transform: {random_sparse: {p: 0.1}}}\n");
  EXPECT_NE(msg.find("weight"), std::string::npos) << msg;

  msg = file_error(
      "  - {pre: a.neurons, post: b.neurons, transform: {random_sparse: {p: 0.1, weight: 1, "
      "allow_selff: true}}}\n");
  EXPECT_NE(msg.find("allow_selff"), std::string::npos) << msg;

  msg = file_error(
      "  - {pre: a, post: b.neurons, transform: {random_sparse: {p: 0.1, weight: 1}}}\n");
  EXPECT_NE(msg.find("model.yaml:6:5: connections[0]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("must be '.neurons' ends (got 'a' -> 'b.neurons')"), std::string::npos) << msg;

  // Explicit weights must be one value or one per synapse.
  msg = file_error(
      "  - {pre: a.neurons, post: b.neurons, transform: {random_sparse: {p: 0.1, weight: [1, "
      "2]}}}\n");
  EXPECT_NE(msg.find("transform random_sparse weight"), std::string::npos) << msg;
  EXPECT_NE(msg.find("model.yaml:6:5"), std::string::npos) << msg;
}

}  // namespace
}  // namespace nefsim::frontend
