// Rng and distributions. Reference values come from an independent Python transcription of
// the published xoshiro256** / SplitMix64 / FNV-1a definitions and of numpy.linspace.

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "nefsim/core/distributions.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/core/rng.hpp"

using namespace nefsim;

namespace {

// Mean and standard deviation of all entries.
std::pair<double, double> mean_std(const Eigen::MatrixXd& x) {
  const double mean = x.mean();
  const double var = (x.array() - mean).square().sum() / static_cast<double>(x.size());
  return {mean, std::sqrt(var)};
}

template <class F>
std::string error_message(F f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(Rng, MatchesReferenceSequence) {
  Rng zero(0);
  EXPECT_EQ(zero.next_u64(), 0x99ec5f36cb75f2b4ULL);
  EXPECT_EQ(zero.next_u64(), 0xbf6e1f784956452aULL);
  EXPECT_EQ(zero.next_u64(), 0x1a5f849d4933e6e0ULL);
  Rng other(12345);
  EXPECT_EQ(other.next_u64(), 0xbe6a36374160d49bULL);
  Rng u(12345);
  EXPECT_EQ(u.uniform(), 0.7438081631565894);  // (first output >> 11) * 2^-53
}

TEST(Rng, SameSeedSameBitsDifferentSeedDifferent) {
  Rng a(7), b(7), c(8);
  int differ = 0;
  for (int i = 0; i < 100; ++i) {
    const auto x = a.next_u64();
    EXPECT_EQ(x, b.next_u64());
    differ += x != c.next_u64();
  }
  EXPECT_EQ(differ, 100);
}

TEST(Rng, UniformMoments) {
  Rng rng(1);
  const int n = 200000;
  double sum = 0, sum_sq = 0, lo = 1, hi = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform();
    sum += u;
    sum_sq += u * u;
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  EXPECT_GE(lo, 0.0);
  EXPECT_LT(hi, 1.0);
  const double mean = sum / n, var = sum_sq / n - mean * mean;
  EXPECT_NEAR(mean, 0.5, 5 * std::sqrt(1.0 / 12 / n));
  EXPECT_NEAR(var, 1.0 / 12, 0.002);
  EXPECT_EQ(Rng(3).uniform(2.0, 2.0), 2.0);
}

TEST(Rng, NormalMoments) {
  Rng rng(2);
  const int n = 200000;
  double sum = 0, sum_sq = 0, sum_4 = 0;
  for (int i = 0; i < n; ++i) {
    const double z = rng.normal();
    ASSERT_TRUE(std::isfinite(z));
    sum += z;
    sum_sq += z * z;
    sum_4 += z * z * z * z;
  }
  EXPECT_NEAR(sum / n, 0.0, 5 / std::sqrt(n));
  EXPECT_NEAR(sum_sq / n, 1.0, 5 * std::sqrt(2.0 / n));
  EXPECT_NEAR(sum_4 / n, 3.0, 0.1);  // the fourth moment separates a normal from look-alikes
}

// The polar method's vector of normals: the moments as above, the CDF against the normal's
// (Kolmogorov-Smirnov: sqrt(n) D stays below 1.95 with probability 0.999), and the two values
// of a pair uncorrelated. An odd length takes one value of the last pair.
TEST(Rng, NormalsArePolarNormals) {
  Rng rng(5);
  const std::size_t n = 200001;
  std::vector<double> z(n);
  rng.normals(z);
  double sum = 0, sum_sq = 0, sum_4 = 0, pair = 0;
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_TRUE(std::isfinite(z[i]));
    sum += z[i];
    sum_sq += z[i] * z[i];
    sum_4 += z[i] * z[i] * z[i] * z[i];
    if (i % 2 == 1) pair += z[i - 1] * z[i];
  }
  const auto count = static_cast<double>(n);
  EXPECT_NEAR(sum / count, 0.0, 5 / std::sqrt(count));
  EXPECT_NEAR(sum_sq / count, 1.0, 5 * std::sqrt(2.0 / count));
  EXPECT_NEAR(sum_4 / count, 3.0, 0.1);
  EXPECT_NEAR(pair / (count / 2), 0.0, 5 / std::sqrt(count / 2));
  std::sort(z.begin(), z.end());
  double d = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double cdf = 0.5 * std::erfc(-z[i] / std::sqrt(2.0));
    d = std::max({d, std::abs(cdf - static_cast<double>(i) / count),
                  std::abs(cdf - static_cast<double>(i + 1) / count)});
  }
  EXPECT_LT(std::sqrt(count) * d, 1.95);
  // The same seed, the same values, whatever the vector is split into.
  std::vector<double> whole(6), first(4), second(2);
  Rng(9).normals(whole);
  Rng again(9);
  again.normals(first);
  again.normals(second);
  EXPECT_EQ(std::vector<double>(whole.begin(), whole.begin() + 4), first);
}

TEST(Rng, BelowIsInRangeAndUniform) {
  Rng rng(3);
  const std::uint64_t k = 7;
  const int n = 70000;
  std::vector<int> counts(k, 0);
  for (int i = 0; i < n; ++i) {
    const auto x = rng.below(k);
    ASSERT_LT(x, k);
    ++counts[x];
  }
  const double expected = static_cast<double>(n) / k, sd = std::sqrt(expected * (1 - 1.0 / k));
  for (const int c : counts) EXPECT_NEAR(c, expected, 5 * sd);
  EXPECT_EQ(rng.below(1), 0u);
  // A bound just above 2^63 rejects almost half of all draws; results must still be in range.
  const std::uint64_t big = (1ULL << 63) + 1;
  for (int i = 0; i < 100; ++i) EXPECT_LT(rng.below(big), big);
  EXPECT_THROW(rng.below(0), InternalError);
}

TEST(DeriveSeed, MatchesReferenceValues) {
  // mix64(mix64(parent + golden) ^ fnv1a64(key)), computed independently.
  EXPECT_EQ(derive_seed(0, ""), 0xaebe53f85cdc3c4cULL);
  EXPECT_EQ(derive_seed(42, "ensemble/a/encoders"), 0x3bc3b1b49adf5e5aULL);
  EXPECT_EQ(derive_seed(1, "x"), 0x9f518886b196613fULL);
}

TEST(DeriveSeed, PureAndDistinct) {
  EXPECT_EQ(derive_seed(5, "ensemble/a"), derive_seed(5, "ensemble/a"));
  std::set<std::uint64_t> seen;
  const std::vector<std::string> keys = {"",
                                         "a",
                                         "b",
                                         "ab",
                                         "ba",
                                         "ensemble/a/encoders",
                                         "ensemble/a/intercepts",
                                         "ensemble/b/encoders"};
  for (const std::uint64_t parent : {0ULL, 1ULL, 2ULL, 0xffffffffffffffffULL})
    for (const auto& key : keys) seen.insert(derive_seed(parent, key));
  EXPECT_EQ(seen.size(), 4 * keys.size());
}

TEST(Uniform, RangeMeanAndErrors) {
  Rng rng(4);
  const Eigen::MatrixXd x = Uniform(-2, 3).sample(20000, 2, rng);
  ASSERT_EQ(x.rows(), 20000);
  ASSERT_EQ(x.cols(), 2);
  EXPECT_GE(x.minCoeff(), -2.0);
  EXPECT_LT(x.maxCoeff(), 3.0);
  const auto [mean, sd] = mean_std(x);
  EXPECT_NEAR(mean, 0.5, 5 * 5 / std::sqrt(12.0 * 40000));
  EXPECT_NEAR(sd, 5 / std::sqrt(12.0), 0.02);
  EXPECT_TRUE((Uniform(1, 1).sample(3, 1, rng).array() == 1.0).all());
  EXPECT_EQ(Uniform(-1, 1).describe(), "Uniform(-1, 1)");
  EXPECT_EQ(Uniform(0.25, 0.5).describe(), "Uniform(0.25, 0.5)");

  try {
    const Uniform refused(1, 0);
    FAIL() << "low > high accepted";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.object(), "Uniform");
    EXPECT_EQ(e.attr(), "high");
  }
  EXPECT_THROW(Uniform(0, INFINITY), ValidationError);
  EXPECT_THROW(Uniform(NAN, 1), ValidationError);
}

TEST(Uniform, RowMajorDrawOrder) {
  // numpy fills an (n, d) array row by row; so must we.
  Rng a(9), b(9);
  const Eigen::MatrixXd x = Uniform(0, 1).sample(2, 3, a);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_EQ(x(i, j), b.uniform());
}

TEST(Gaussian, MomentsAndErrors) {
  Rng rng(5);
  const auto [mean, sd] = mean_std(Gaussian(2, 0.5).sample(50000, 1, rng));
  EXPECT_NEAR(mean, 2.0, 5 * 0.5 / std::sqrt(50000.0));
  EXPECT_NEAR(sd, 0.5, 0.01);
  EXPECT_TRUE((Gaussian(3, 0).sample(4, 2, rng).array() == 3.0).all());
  EXPECT_THROW(Gaussian(0, -1), ValidationError);
  EXPECT_THROW(Gaussian(0, NAN), ValidationError);
  EXPECT_EQ(Gaussian(0, 1).describe(), "Gaussian(0, 1)");
}

TEST(Choice, FrequenciesFollowWeights) {
  Eigen::MatrixXd options(3, 2);
  options << 1, 10, 2, 20, 3, 30;
  const Choice choice(options, {1, 0, 3});
  Rng rng(6);
  const int n = 40000;
  const Eigen::MatrixXd x = choice.sample(n, 2, rng);
  int first = 0, third = 0;
  for (int i = 0; i < n; ++i) {
    ASSERT_EQ(x(i, 1), 10 * x(i, 0));  // whole rows are drawn
    first += x(i, 0) == 1;
    third += x(i, 0) == 3;
  }
  EXPECT_EQ(first + third, n);  // the zero-weight option never appears
  EXPECT_NEAR(first / double(n), 0.25, 5 * std::sqrt(0.25 * 0.75 / n));
}

TEST(Choice, EqualWeightsByDefault) {
  const Choice choice(Eigen::Vector2d(1, -1));
  Rng rng(7);
  const Eigen::MatrixXd x = choice.sample(20000, 1, rng);
  EXPECT_TRUE((x.array().abs() == 1.0).all());
  EXPECT_NEAR(x.mean(), 0.0, 5 / std::sqrt(20000.0));
}

TEST(Choice, Errors) {
  const Choice scalar(Eigen::Vector2d(1, -1));
  Rng rng(8);
  EXPECT_EQ(error_message([&] { scalar.sample(3, 2, rng); }),
            "Choice: options have dimension 1, but 2 dimensions were requested");
  EXPECT_THROW(Choice(Eigen::Vector2d(1, 2), {1, -1}), ValidationError);
  EXPECT_THROW(Choice(Eigen::Vector2d(1, 2), {0, 0}), ValidationError);
  EXPECT_THROW(Choice(Eigen::Vector2d(1, 2), {1, 2, 3}), ValidationError);
  EXPECT_THROW(Choice(Eigen::MatrixXd(0, 1)), ValidationError);
}

TEST(LinSpace, MatchesNumpy) {
  Rng rng(9), untouched(9);
  const Eigen::MatrixXd a = LinSpace(0, 1).sample(11, 2, rng);
  // numpy.linspace(0, 1, 11): i * 0.1, so 0.30000000000000004 at i = 3.
  const double expected[] = {
      0.0, 0.1, 0.2, 0.30000000000000004, 0.4, 0.5, 0.6000000000000001, 0.7000000000000001,
      0.8, 0.9, 1.0};
  for (int i = 0; i < 11; ++i) {
    EXPECT_EQ(a(i, 0), expected[i]) << i;
    EXPECT_EQ(a(i, 1), expected[i]) << i;
  }
  const Eigen::MatrixXd b = LinSpace(-1, 1).sample(4, 1, rng);
  EXPECT_EQ(b(0, 0), -1.0);
  EXPECT_EQ(b(1, 0), -0.33333333333333337);
  EXPECT_EQ(b(2, 0), 0.33333333333333326);
  EXPECT_EQ(b(3, 0), 1.0);
  EXPECT_EQ(LinSpace(-1, 1).sample(1, 1, rng)(0, 0), -1.0);
  EXPECT_EQ(LinSpace(-1, 1).sample(0, 1, rng).rows(), 0);
  EXPECT_TRUE((LinSpace(2, 2).sample(3, 1, rng).array() == 2.0).all());
  EXPECT_EQ(rng.next_u64(), untouched.next_u64());  // draws nothing
  EXPECT_EQ(LinSpace(-1, 1).describe(), "LinSpace(-1, 1)");
}

TEST(UniformHypersphere, SurfaceHasUnitNorm) {
  Rng rng(10);
  const Eigen::MatrixXd x = UniformHypersphere(true).sample(5000, 4, rng);
  for (int i = 0; i < x.rows(); ++i) ASSERT_NEAR(x.row(i).norm(), 1.0, 1e-12);
  EXPECT_NEAR(x.col(2).mean(), 0.0, 5 * 0.5 / std::sqrt(5000.0));  // sd per coordinate 1/sqrt(d)
  const Eigen::MatrixXd s = UniformHypersphere(true).sample(1000, 1, rng);
  EXPECT_TRUE((s.array().abs() == 1.0).all());
  EXPECT_GT((s.array() > 0).count(), 400);
  EXPECT_GT((s.array() < 0).count(), 400);
}

TEST(UniformHypersphere, BallRadiusHasCdfRToTheD) {
  Rng rng(11);
  const int n = 40000, d = 3;
  const Eigen::MatrixXd x = UniformHypersphere(false).sample(n, d, rng);
  const Eigen::VectorXd r = x.rowwise().norm();
  EXPECT_LE(r.maxCoeff(), 1.0 + 1e-15);
  for (const double q : {0.3, 0.5, 0.8, 0.95}) {
    const double p = std::pow(q, d);
    const double frac = static_cast<double>((r.array() <= q).count()) / n;
    EXPECT_NEAR(frac, p, 5 * std::sqrt(p * (1 - p) / n)) << "q = " << q;
  }
  // In 1-D the ball is the interval: uniform on [-1, 1].
  const Eigen::MatrixXd line = UniformHypersphere(false).sample(n, 1, rng);
  EXPECT_NEAR((line.array() <= -0.5).count() / double(n), 0.25, 0.01);
  EXPECT_THROW(UniformHypersphere(true).sample(3, 0, rng), Error);
}

TEST(Samples, ShapesAndErrors) {
  Rng rng(12);
  Eigen::MatrixXd values(2, 3);
  values << 1, 2, 3, 4, 5, 6;
  EXPECT_EQ(Samples(values).sample(2, 3, rng), values);
  const Eigen::MatrixXd row = Samples(values.topRows(1)).sample(4, 3, rng);
  ASSERT_EQ(row.rows(), 4);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(row.row(i), values.row(0));
  const std::string msg = error_message([&] { Samples(values).sample(4, 3, rng); });
  EXPECT_NE(msg.find("explicit values have shape 2x3, expected 4x3"), std::string::npos) << msg;
  EXPECT_THROW(Samples(values).sample(2, 2, rng), Error);
  EXPECT_THROW(Samples(values.topRows(1)).sample(4, 2, rng), Error);
  Eigen::MatrixXd bad = values;
  bad(1, 1) = NAN;
  EXPECT_THROW(Samples{bad}, ValidationError);
  EXPECT_EQ(Samples(values).describe(), "Samples(2x3)");
}

TEST(Distributions, DeterministicPerSeed) {
  const std::vector<DistributionPtr> dists = {
      std::make_shared<Uniform>(-1, 1), std::make_shared<Gaussian>(0, 1),
      std::make_shared<Choice>(Eigen::Vector3d(1, 2, 3)),
      std::make_shared<UniformHypersphere>(true), std::make_shared<UniformHypersphere>(false)};
  for (const auto& dist : dists) {
    const std::size_t d = dynamic_cast<const Choice*>(dist.get()) ? 1 : 3;
    Rng a(13), b(13), c(14);
    const Eigen::MatrixXd x = dist->sample(50, d, a);
    EXPECT_EQ(x, dist->sample(50, d, b)) << dist->describe();
    EXPECT_NE(x, dist->sample(50, d, c)) << dist->describe();
  }
}
