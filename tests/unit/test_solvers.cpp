// Decoder solvers: LstsqL2's blocked primal and its dual against dense solves of the same
// equations, the decoding accuracy Nengo gets for a LIF ensemble, Lstsq, LstsqL2nz and
// LstsqDrop against independent dense computations of Nengo's formulas, and the NNLS solvers
// against the KKT conditions and a brute force over active sets.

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

Eigen::Index idx_of(std::size_t i) { return static_cast<Eigen::Index>(i); }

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
  EXPECT_EQ(solver_names(),
            (std::vector<std::string>{"lstsq_l2", "lstsq", "lstsq_l2nz", "lstsq_drop", "nnls",
                                      "nnls_l2", "nnls_l2nz"}));
  EXPECT_EQ(make_solver("lstsq_l2nz")->describe(), "lstsq_l2nz(reg=0.1)");
  EXPECT_EQ(make_solver("nnls")->describe(), "nnls()");
  EXPECT_EQ(make_solver("nnls_l2")->describe(), "nnls_l2(reg=0.1)");
  EXPECT_EQ(make_solver("nnls_l2nz", {{"reg", 0.2}})->describe(), "nnls_l2nz(reg=0.2)");
  EXPECT_EQ(make_solver("lstsq_drop")->describe(), "lstsq_drop(drop=0.25, reg1=0.001, reg2=0.1)");
  EXPECT_EQ(make_solver("lstsq_drop", {{"drop", 0.5}, {"reg2", 0.05}})->describe(),
            "lstsq_drop(drop=0.5, reg1=0.001, reg2=0.05)");
  EXPECT_EQ(LstsqDrop(0.1, std::make_shared<Lstsq>(), std::make_shared<Nnls>()).describe(),
            "lstsq_drop(drop=0.1, solver1=lstsq(rcond=0.01), solver2=nnls())");
  for (const char* name : {"lstsq_l2", "lstsq", "lstsq_l2nz"})
    EXPECT_TRUE(make_solver(name)->compositional()) << name;
  for (const char* name : {"lstsq_drop", "nnls", "nnls_l2", "nnls_l2nz"})
    EXPECT_FALSE(make_solver(name)->compositional()) << name;
  EXPECT_THROW(make_solver("nnls", {{"reg", 0.1}}), ValidationError);
  EXPECT_THROW(make_solver("lstsq_drop", {{"drop", 1.5}}), ValidationError);
  EXPECT_THROW(make_solver("nnls_l2nz", {{"reg", -1}}), ValidationError);
  EXPECT_EQ(make_solver("lstsq_l2")->describe(), "lstsq_l2(reg=0.1)");
  EXPECT_EQ(make_solver("lstsq_l2", {{"reg", 0.05}})->describe(), "lstsq_l2(reg=0.05)");
  EXPECT_EQ(make_solver("lstsq")->describe(), "lstsq(rcond=0.01)");
  try {
    make_solver("lstsq_l1");
    FAIL() << "unknown solver accepted";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.object(), "solver");
    EXPECT_EQ(e.attr(), "type");
    EXPECT_EQ(e.message(),
              "unknown solver 'lstsq_l1'; known: lstsq_l2, lstsq, lstsq_l2nz, lstsq_drop, nnls, "
              "nnls_l2, nnls_l2nz");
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

namespace {

// (A^T A + m diag(sigma^2))^-1 A^T Y by a dense LU solve.
Eigen::MatrixXd dense_primal_diag(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Y,
                                  const Eigen::VectorXd& sigma) {
  Eigen::MatrixXd G = A.transpose() * A;
  G.diagonal() += static_cast<double>(A.rows()) * sigma.cwiseAbs2();
  return G.fullPivLu().solve(A.transpose() * Y);
}

// The NNLS minimiser of 1/2 x^T G x - c^T x over x >= 0 for positive definite G, by trying
// every active set: the one whose unconstrained solution is positive and satisfies the KKT
// conditions (unique for positive definite G).
Eigen::VectorXd brute_force_nnls(const Eigen::MatrixXd& G, const Eigen::VectorXd& c) {
  const auto n = G.rows();
  Eigen::VectorXd best = Eigen::VectorXd::Zero(n);
  double best_f = 0.0;  // f(0)
  for (long mask = 1; mask < (1L << n); ++mask) {
    std::vector<Eigen::Index> s;
    for (Eigen::Index j = 0; j < n; ++j)
      if (mask & (1L << j)) s.push_back(j);
    const Eigen::VectorXd z = G(s, s).fullPivLu().solve(c(s));
    if ((z.array() <= 0).any()) continue;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    x(s) = z;
    const double f = 0.5 * x.dot(G * x) - c.dot(x);
    if (f < best_f) {
      best_f = f;
      best = x;
    }
  }
  return best;
}

// The largest violation of the KKT conditions of argmin |A x - y| over x >= 0, relative to
// |A^T y|: x >= 0, g = A^T (A x - y) >= 0, and g = 0 where x > 0.
double kkt_violation(const Eigen::MatrixXd& A, const Eigen::VectorXd& y, const Eigen::VectorXd& x) {
  const Eigen::VectorXd g = A.transpose() * (A * x - y);
  const double scale = std::max((A.transpose() * y).cwiseAbs().maxCoeff(), 1e-300);
  double worst = std::max(0.0, -x.minCoeff()) / std::max(x.cwiseAbs().maxCoeff(), 1e-300);
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    worst = std::max(worst, std::max(0.0, -g[j]) / scale);
    if (x[j] > 0) worst = std::max(worst, std::abs(g[j]) / scale);
  }
  return worst;
}

}  // namespace

TEST(LstsqL2nz, MatchesNengosFormula) {
  const Ensemble ens(60, 11);
  const Eigen::VectorXd x = eval_points(700, 12);  // several row blocks
  Eigen::MatrixXd A = ens.activities(x);
  A.col(7).setZero();  // a neuron never active: Nengo gives it the largest sigma
  Eigen::MatrixXd Y(x.size(), 2);
  Y << x, x.array().cube().matrix();
  const double m = static_cast<double>(A.rows());
  for (const double reg : {0.1, 0.01}) {
    Eigen::VectorXd sigma(A.cols());
    for (Eigen::Index j = 0; j < A.cols(); ++j)
      sigma[j] = reg * A.cwiseAbs().maxCoeff() * std::sqrt((A.col(j).array() != 0).count() / m);
    ASSERT_EQ(sigma[7], 0.0);
    sigma[7] = sigma.maxCoeff();
    SolveInfo info;
    const Eigen::MatrixXd X = LstsqL2nz(reg).solve(A, Y, info);
    EXPECT_EQ(info.method, "cholesky-primal");
    EXPECT_LT(relative_difference(X, dense_primal_diag(A, Y, sigma)), 1e-9) << reg;
    EXPECT_EQ(X(7, 0), 0.0);
    EXPECT_LT((info.rmses - rms_error(A, X, Y)).cwiseAbs().maxCoeff(), 1e-10);
  }
  // Fewer eval points than neurons: still the primal, with per-neuron sigmas.
  const Eigen::MatrixXd wide = Ensemble(120, 13).activities(eval_points(50, 14));
  const Eigen::VectorXd y = Eigen::VectorXd::LinSpaced(50, -1, 1);
  SolveInfo info;
  const Eigen::MatrixXd X = LstsqL2nz().solve(wide, y, info);
  Eigen::VectorXd sigma(wide.cols());
  for (Eigen::Index j = 0; j < wide.cols(); ++j)
    sigma[j] = 0.1 * wide.maxCoeff() * std::sqrt((wide.col(j).array() > 0).count() / 50.0);
  for (double& s : sigma)
    if (s == 0) s = sigma.maxCoeff();
  EXPECT_LT(relative_difference(X, dense_primal_diag(wide, y, sigma)), 1e-8);
}

TEST(NnlsWorkspace, KnownAnswers) {
  NnlsWorkspace work;
  Eigen::VectorXd x(2);
  // |x - (1, -1)|: the negative target is clipped to 0.
  work.solve(Eigen::Matrix2d::Identity(), Eigen::Vector2d(1, -1), x);
  EXPECT_EQ(x, Eigen::Vector2d(1, 0));
  // An interior solution is the unconstrained one.
  Eigen::Matrix2d G;
  G << 2, 1, 1, 2;
  work.solve(G, Eigen::Vector2d(3, 3), x);
  EXPECT_NEAR(x[0], 1.0, 1e-15);
  EXPECT_NEAR(x[1], 1.0, 1e-15);
  // The unconstrained solution (3, -1) is infeasible: x = (c0 / G00, 0) = (2.5, 0).
  work.solve(G, Eigen::Vector2d(5, 1), x);
  EXPECT_NEAR(x[0], 2.5, 1e-15);
  EXPECT_EQ(x[1], 0.0);
  // All gradients at zero point away: x = 0.
  work.solve(G, Eigen::Vector2d(-1, -2), x);
  EXPECT_EQ(x, Eigen::Vector2d::Zero());
  // A zero column (a dead neuron) never enters; the same workspace, other sizes.
  Eigen::Matrix3d G3 = Eigen::Matrix3d::Identity();
  G3(1, 1) = 0;
  Eigen::VectorXd x3(3);
  work.solve(G3, Eigen::Vector3d(1, 0, 2), x3);
  EXPECT_EQ(x3, Eigen::Vector3d(1, 0, 2));
}

TEST(NnlsWorkspace, MatchesBruteForceOverActiveSets) {
  Rng rng(20);
  NnlsWorkspace work;
  for (int trial = 0; trial < 200; ++trial) {
    const auto n = static_cast<std::size_t>(1 + trial % 7);
    const Eigen::MatrixXd M = Uniform(-1, 1).sample(n + 3, n, rng);
    const Eigen::VectorXd b = Uniform(-1, 1).sample(n + 3, 1, rng).col(0);
    const Eigen::MatrixXd G = M.transpose() * M;
    const Eigen::VectorXd c = M.transpose() * b;
    Eigen::VectorXd x(static_cast<Eigen::Index>(n));
    work.solve(G, c, x);
    const Eigen::VectorXd expected = brute_force_nnls(G, c);
    EXPECT_LT((x - expected).cwiseAbs().maxCoeff(), 1e-10 * (1 + expected.cwiseAbs().maxCoeff()))
        << "trial " << trial;
    EXPECT_LT(kkt_violation(M, b, x), 1e-10) << "trial " << trial;
  }
}

TEST(Nnls, SatisfiesKktOnLifActivities) {
  const Ensemble ens(80, 21);
  const Eigen::VectorXd x = eval_points(900, 22);  // several row blocks
  const Eigen::MatrixXd A = ens.activities(x);
  Eigen::MatrixXd Y(x.size(), 3);
  Y << x, x.array().square().matrix(), (x.array() + 1).matrix();
  SolveInfo info;
  const Eigen::MatrixXd X = Nnls().solve(A, Y, info);
  EXPECT_EQ(info.method, "lawson-hanson");
  ASSERT_EQ(X.rows(), 80);
  ASSERT_EQ(X.cols(), 3);
  EXPECT_GE(X.minCoeff(), 0.0);
  for (Eigen::Index c = 0; c < 3; ++c) {
    EXPECT_LT(kkt_violation(A, Y.col(c), X.col(c)), 1e-8) << c;
    EXPECT_GT((X.col(c).array() > 0).count(), 2) << c;
  }
  EXPECT_LT((info.rmses - rms_error(A, X, Y)).cwiseAbs().maxCoeff(), 1e-9);
  // Non-negative decoders decode x + 1 (all positive) well, x itself only for x > ~0.
  EXPECT_LT(info.rmses[2], 0.05);
  // Generated in blocks: the same bits as from the matrix.
  ActivitySource source{static_cast<std::size_t>(x.size()), 80,
                        [&](std::size_t row0, std::size_t count, Eigen::MatrixXd& out) {
                          ens.fill(x, row0, count, out);
                        }};
  SolveInfo again;
  EXPECT_EQ(Nnls().solve(source, Y, again), X);
}

TEST(Nnls, FewerEvalPointsThanNeurons) {
  Rng rng(23);
  const Eigen::MatrixXd A = Uniform(0, 1).sample(15, 40, rng);
  // y in the cone of the columns: an exact fit exists.
  const Eigen::VectorXd y = A * Uniform(0, 1).sample(40, 1, rng).col(0);
  SolveInfo info;
  const Eigen::MatrixXd X = Nnls().solve(A, y, info);
  EXPECT_GE(X.minCoeff(), 0.0);
  EXPECT_LT(kkt_violation(A, y, X.col(0)), 1e-9);
  EXPECT_LE((X.array() > 0).count(), 15);  // a basic solution: at most m columns
  EXPECT_LT(info.rmses[0], 1e-6 * y.norm());
}

TEST(NnlsL2, IsNengosNnlsOfTheRegularisedNormalEquations) {
  const Ensemble ens(30, 24);
  const Eigen::VectorXd x = eval_points(400, 25);
  Eigen::MatrixXd A = ens.activities(x);
  A.col(3).setZero();
  Eigen::MatrixXd Y(x.size(), 2);
  Y << x, (0.5 - x.array()).matrix();
  const double m = static_cast<double>(A.rows());
  for (const bool nonzero : {false, true}) {
    const double reg = 0.1;
    Eigen::VectorXd sigma = Eigen::VectorXd::Constant(A.cols(), reg * A.maxCoeff());
    if (nonzero) {
      for (Eigen::Index j = 0; j < A.cols(); ++j)
        sigma[j] *= std::sqrt((A.col(j).array() > 0).count() / m);
      ASSERT_EQ(sigma[3], 0.0);
      sigma[3] = 1.0;  // Nengo's NnlsL2nz: 1, not the largest
    }
    Eigen::MatrixXd GA = A.transpose() * A;
    GA.diagonal() += m * sigma.cwiseAbs2();
    const Eigen::MatrixXd GY = A.transpose() * Y.cwiseMax(0.0);
    SolveInfo info;
    const NnlsL2 solver(reg, nonzero);
    EXPECT_EQ(solver.name(), nonzero ? "nnls_l2nz" : "nnls_l2");
    const Eigen::MatrixXd X = solver.solve(A, Y, info);
    EXPECT_GE(X.minCoeff(), 0.0);
    for (Eigen::Index c = 0; c < 2; ++c)
      EXPECT_LT(kkt_violation(GA, GY.col(c), X.col(c)), 1e-9) << nonzero << c;
    EXPECT_LT((info.rmses - rms_error(A, X, Y)).cwiseAbs().maxCoeff(), 1e-9);
  }
  // Small enough for every active set.
  Rng rng(26);
  const Eigen::MatrixXd B = Uniform(0, 1).sample(12, 6, rng);
  const Eigen::MatrixXd Z = Uniform(-1, 1).sample(12, 3, rng);
  Eigen::MatrixXd GB = B.transpose() * B;
  GB.diagonal().array() += 12 * std::pow(0.05 * B.maxCoeff(), 2);
  const Eigen::MatrixXd GZ = B.transpose() * Z.cwiseMax(0.0);
  SolveInfo info;
  const Eigen::MatrixXd X = NnlsL2(0.05).solve(B, Z, info);
  for (Eigen::Index c = 0; c < 3; ++c) {
    const Eigen::VectorXd expected = brute_force_nnls(GB * GB, GB * GZ.col(c));
    EXPECT_LT((X.col(c) - expected).cwiseAbs().maxCoeff(), 1e-9) << c;
  }
}

TEST(LstsqDrop, MatchesNengosTwoStages) {
  const Ensemble ens(50, 27);
  const Eigen::VectorXd x = eval_points(600, 28);
  const Eigen::MatrixXd A = ens.activities(x);
  Eigen::MatrixXd Y(x.size(), 2);
  Y << x, x.array().square().matrix();
  for (const double drop : {0.25, 0.5, 0.0}) {
    // Nengo's LstsqDrop with LstsqL2(0.001) then LstsqL2(0.1), computed densely here.
    Eigen::MatrixXd expected = dense_primal(A, Y, 0.001);
    std::vector<double> mags(expected.data(), expected.data() + expected.size());
    for (double& v : mags) v = std::abs(v);
    std::sort(mags.begin(), mags.end());
    const double threshold = mags[static_cast<std::size_t>(std::nearbyint(drop * 100))];
    expected = (expected.array().abs() < threshold).select(0.0, expected);
    for (Eigen::Index c = 0; c < 2; ++c) {
      std::vector<Eigen::Index> kept;
      for (Eigen::Index j = 0; j < 50; ++j)
        if (expected(j, c) != 0) kept.push_back(j);
      const Eigen::MatrixXd sub = A(Eigen::all, kept);
      const Eigen::VectorXd xc = dense_primal(sub, Y.col(c), 0.1);  // sigma from sub's max
      for (std::size_t i = 0; i < kept.size(); ++i) expected(kept[i], c) = xc[idx_of(i)];
    }
    SolveInfo info;
    const Eigen::MatrixXd X = LstsqDrop(drop).solve(A, Y, info);
    EXPECT_LT(relative_difference(X, expected), 1e-9) << drop;
    EXPECT_EQ((X.array() == 0).count(), (expected.array() == 0).count()) << drop;
    EXPECT_EQ((X.array() == 0).count(), static_cast<long>(std::nearbyint(drop * 100))) << drop;
    EXPECT_LT((info.rmses - rms_error(A, X, Y)).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_EQ(info.method, "cholesky-primal, then cholesky-primal");
  }
  // round(0.25 * 10) = 2 (half to even, as np.round): two of ten dropped, not three.
  const Eigen::MatrixXd small = A.leftCols(10);
  SolveInfo info;
  EXPECT_EQ((LstsqDrop(0.25).solve(small, x, info).array() == 0).count(), 2);
  // Everything dropped (Nengo raises an IndexError): zero decoders.
  EXPECT_EQ(LstsqDrop(1.0).solve(small, x, info), Eigen::MatrixXd::Zero(10, 1));
}
