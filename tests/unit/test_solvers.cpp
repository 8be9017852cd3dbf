// Decoder solvers: LstsqL2's blocked primal and its dual against dense solves of the same
// equations, the decoding accuracy Nengo gets for a LIF ensemble, and Lstsq.

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "nefsim/core/distributions.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/core/neuron_types.hpp"
#include "nefsim/core/solvers.hpp"

using namespace nefsim;

namespace {

// A 1-D LIF ensemble as Nengo builds it: encoders +-1, intercepts U(-1, 1), max rates
// U(200, 400), and its tuning curves at eval points x.
struct Ensemble {
  Lif lif;
  Eigen::VectorXd encoders, gain, bias;

  Ensemble(std::size_t n, std::uint64_t seed) {
    Rng rng(seed);
    encoders = Choice(Eigen::Vector2d(1, -1)).sample(n, 1, rng).col(0);
    const Eigen::VectorXd intercepts = Uniform(-1, 1).sample(n, 1, rng).col(0);
    const Eigen::VectorXd max_rates = Uniform(200, 400).sample(n, 1, rng).col(0);
    lif.gain_bias(max_rates, intercepts, gain, bias);
  }

  // Rows row0 .. row0 + count of the activity matrix.
  void fill(const Eigen::VectorXd& x, std::size_t row0, std::size_t count,
            Eigen::MatrixXd& out) const {
    const auto n = gain.size();
    Eigen::VectorXd J(n), rates(n);
    for (std::size_t r = 0; r < count; ++r) {
      const double xr = x[static_cast<Eigen::Index>(row0 + r)];
      J = bias.array() + gain.array() * encoders.array() * xr;
      lif.rates(J.data(), rates.data(), static_cast<std::size_t>(n));
      out.row(static_cast<Eigen::Index>(r)) = rates.transpose();
    }
  }

  Eigen::MatrixXd activities(const Eigen::VectorXd& x) const {
    Eigen::MatrixXd A(x.size(), gain.size());
    fill(x, 0, static_cast<std::size_t>(x.size()), A);
    return A;
  }
};

Eigen::VectorXd eval_points(std::size_t m, std::uint64_t seed) {
  Rng rng(seed);
  return Uniform(-1, 1).sample(m, 1, rng).col(0);
}

Eigen::VectorXd rms_error(const Eigen::MatrixXd& A, const Eigen::MatrixXd& X,
                          const Eigen::MatrixXd& Y) {
  return ((A * X - Y).array().square().colwise().mean()).sqrt().transpose();
}

double relative_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / b.norm();
}

// (A^T A + m sigma^2 I)^-1 A^T Y with sigma = reg max(A), by a dense LU solve.
Eigen::MatrixXd dense_primal(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Y, double reg) {
  const double sigma = reg * A.maxCoeff();
  Eigen::MatrixXd G = A.transpose() * A;
  G.diagonal().array() += static_cast<double>(A.rows()) * sigma * sigma;
  return G.fullPivLu().solve(A.transpose() * Y);
}

}  // namespace

TEST(LstsqL2, DecodesIdentityAccurately) {
  const Ensemble ens(100, 1);
  const Eigen::VectorXd x = eval_points(750, 2);
  const Eigen::MatrixXd A = ens.activities(x);
  SolveInfo info;
  const Eigen::MatrixXd X = LstsqL2().solve(A, x, info);
  ASSERT_EQ(X.rows(), 100);
  ASSERT_EQ(X.cols(), 1);
  EXPECT_EQ(info.method, "cholesky-primal");
  ASSERT_EQ(info.rmses.size(), 1);
  EXPECT_LT(info.rmses[0], 0.02);
  EXPECT_NEAR(info.rmses[0], rms_error(A, X, x)[0], 1e-12);
  EXPECT_GE(info.seconds, 0.0);
  // And on fresh points, not only those it was fit to.
  const Eigen::VectorXd test_x = eval_points(500, 3);
  EXPECT_LT(rms_error(ens.activities(test_x), X, test_x)[0], 0.02);
}

TEST(LstsqL2, PrimalMatchesDenseNormalEquations) {
  const Ensemble ens(100, 4);
  const Eigen::VectorXd x = eval_points(3000, 5);  // several row blocks
  const Eigen::MatrixXd A = ens.activities(x);
  Eigen::MatrixXd Y(x.size(), 2);
  Y << x, x.array().square().matrix();
  for (const double reg : {0.1, 0.01}) {
    SolveInfo info;
    const Eigen::MatrixXd X = LstsqL2(reg).solve(A, Y, info);
    EXPECT_EQ(info.method, "cholesky-primal");
    EXPECT_LT(relative_difference(X, dense_primal(A, Y, reg)), 1e-9) << reg;
    ASSERT_EQ(info.rmses.size(), 2);
    EXPECT_LT((info.rmses - rms_error(A, X, Y)).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(LstsqL2, DualMatchesPrimalFormula) {
  const Ensemble ens(200, 6);
  const Eigen::VectorXd x = eval_points(80, 7);  // m < n
  const Eigen::MatrixXd A = ens.activities(x);
  SolveInfo info;
  const Eigen::MatrixXd X = LstsqL2().solve(A, x, info);
  EXPECT_EQ(info.method, "cholesky-dual");
  ASSERT_EQ(X.rows(), 200);
  EXPECT_LT(relative_difference(X, dense_primal(A, x, 0.1)), 1e-8);
  EXPECT_NEAR(info.rmses[0], rms_error(A, X, x)[0], 1e-12);
}

TEST(LstsqL2, GeneratedBlocksGiveTheSameBitsAsAMatrix) {
  const Ensemble ens(150, 8);
  const Eigen::VectorXd x = eval_points(2500, 9);
  std::size_t largest_request = 0;
  ActivitySource source;
  source.rows = static_cast<std::size_t>(x.size());
  source.cols = 150;
  source.fill = [&](std::size_t row0, std::size_t count, Eigen::MatrixXd& out) {
    largest_request = std::max(largest_request, count);
    ens.fill(x, row0, count, out);
  };
  SolveInfo chunked_info, matrix_info;
  const Eigen::MatrixXd chunked = LstsqL2().solve(source, x, chunked_info);
  const Eigen::MatrixXd whole = LstsqL2().solve(ens.activities(x), x, matrix_info);
  EXPECT_EQ(chunked, whole);
  EXPECT_EQ(chunked_info.rmses, matrix_info.rmses);
  EXPECT_LT(largest_request, source.rows);  // A was never requested whole
  SolveInfo again;
  EXPECT_EQ(LstsqL2().solve(source, x, again), chunked);  // deterministic
}

TEST(LstsqL2, Errors) {
  const Eigen::MatrixXd A = Eigen::MatrixXd::Random(20, 5);
  SolveInfo info;
  EXPECT_THROW(LstsqL2().solve(A, Eigen::VectorXd::Zero(19), info), BuildError);
  Eigen::MatrixXd singular = A.cwiseAbs();
  singular.col(3).setZero();  // A^T A is singular and reg = 0 adds nothing
  EXPECT_THROW(LstsqL2(0.0).solve(singular, Eigen::VectorXd::Ones(20), info), BuildError);
  EXPECT_NO_THROW(LstsqL2(0.1).solve(singular, Eigen::VectorXd::Ones(20), info));
  Eigen::MatrixXd bad = A;
  bad(4, 2) = NAN;
  EXPECT_THROW(LstsqL2().solve(bad, Eigen::VectorXd::Ones(20), info), BuildError);
  EXPECT_THROW(LstsqL2().solve(Eigen::MatrixXd(0, 5), Eigen::VectorXd(0), info), BuildError);
  EXPECT_THROW(LstsqL2(-0.1), ValidationError);
  EXPECT_THROW(LstsqL2(NAN), ValidationError);
}

TEST(Lstsq, SolvesLeastSquares) {
  Rng rng(10);
  const Eigen::MatrixXd A = Uniform(0, 1).sample(60, 8, rng);
  const Eigen::MatrixXd Y = Uniform(-1, 1).sample(60, 2, rng);
  SolveInfo info;
  const Eigen::MatrixXd X = Lstsq(1e-12).solve(A, Y, info);
  const Eigen::MatrixXd expected = (A.transpose() * A).ldlt().solve(A.transpose() * Y);
  EXPECT_LT(relative_difference(X, expected), 1e-9);
  EXPECT_LT((info.rmses - rms_error(A, X, Y)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Lstsq, MinimumNormForRankDeficientActivities) {
  // Two identical columns: the minimum-norm solution splits the weight equally.
  Eigen::MatrixXd A(4, 2);
  A << 1, 1, 2, 2, 3, 3, 4, 4;
  const Eigen::VectorXd y = 2 * A.col(0);
  SolveInfo info;
  const Eigen::MatrixXd X = Lstsq().solve(A, y, info);
  EXPECT_NEAR(X(0, 0), 1.0, 1e-12);
  EXPECT_NEAR(X(1, 0), 1.0, 1e-12);
  EXPECT_NEAR(info.rmses[0], 0.0, 1e-12);
}

TEST(Solvers, RegistryAndDescribe) {
  EXPECT_EQ(solver_names(), (std::vector<std::string>{"lstsq_l2", "lstsq"}));
  EXPECT_EQ(make_solver("lstsq_l2")->describe(), "lstsq_l2(reg=0.1)");
  EXPECT_EQ(make_solver("lstsq_l2", {{"reg", 0.05}})->describe(), "lstsq_l2(reg=0.05)");
  EXPECT_EQ(make_solver("lstsq")->describe(), "lstsq(rcond=0.01)");
  try {
    make_solver("nnls");
    FAIL() << "unknown solver accepted";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.object(), "solver");
    EXPECT_EQ(e.attr(), "type");
    EXPECT_EQ(e.message(), "unknown solver 'nnls'; known: lstsq_l2, lstsq");
  }
  try {
    make_solver("lstsq_l2", {{"rcond", 0.1}});
    FAIL() << "unknown parameter accepted";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.attr(), "rcond");
    EXPECT_NE(e.message().find("lstsq_l2 takes: reg"), std::string::npos) << e.what();
  }
  EXPECT_THROW(make_solver("lstsq_l2", {{"reg", -1}}), ValidationError);
}
