// LQR: the CARE against closed forms (scalar, double integrator), against its own definition on
// pseudo-random plants, and against the cost of the closed loop integrated numerically (cart-pole);
// controllability and the errors for unusable plants and weights.

#include <cmath>
#include <functional>
#include <ostream>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "error_of.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/models/lqr.hpp"

namespace nefsim::models {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

MatrixXd mat(std::initializer_list<std::initializer_list<double>> rows) {
  MatrixXd M(static_cast<Eigen::Index>(rows.size()),
             static_cast<Eigen::Index>(rows.begin()->size()));
  Eigen::Index i = 0;
  for (const auto& row : rows) {
    Eigen::Index j = 0;
    for (const double v : row) M(i, j++) = v;
    ++i;
  }
  return M;
}

MatrixXd scalar(double v) { return MatrixXd::Constant(1, 1, v); }

MatrixXd random_matrix(Eigen::Index rows, Eigen::Index cols, std::mt19937& gen) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  MatrixXd M(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) M(i, j) = uniform(gen);
  return M;
}

double max_real(const Eigen::VectorXcd& v) { return v.real().maxCoeff(); }

// The CARE residual computed here, with an explicit inverse, independently of the solver.
double residual_of(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R,
                   const MatrixXd& P) {
  const MatrixXd res = A.transpose() * P + P * A - P * B * R.inverse() * B.transpose() * P + Q;
  return res.norm() / std::max(1.0, Q.norm());
}

using test::error_of;

TEST(CareScalar, MatchesTheClosedFormForStableAndUnstablePlants) {
  const double b = 3, q = 4, r = 5;
  for (const double a : {2.0, -1.5}) {
    SCOPED_TRACE(a);
    // a'p + pa - p b r^-1 b p + q = 0, the positive root.
    const double p = (a * r + std::sqrt(a * a * r * r + b * b * q * r)) / (b * b);
    const CareSolution s = solve_care(scalar(a), scalar(b), scalar(q), scalar(r));
    EXPECT_NEAR(s.P(0, 0), p, 1e-12 * p);
    EXPECT_LT(s.residual, 1e-12);
    EXPECT_GT(s.iterations, 0);

    const LqrDesign d = design_lqr({scalar(a), scalar(b), {"x"}}, scalar(q), scalar(r));
    EXPECT_NEAR(d.K(0, 0), b * p / r, 1e-12 * b * p / r);
    const double pole = -std::sqrt(a * a + b * b * q / r);  // a - b^2 p / r
    EXPECT_NEAR(d.closed_loop_poles(0).real(), pole, 1e-12 * std::abs(pole));
    EXPECT_EQ(d.closed_loop_poles(0).imag(), 0.0);
  }
}

TEST(LqrDoubleIntegrator, GainMatchesTheClosedForm) {
  const MatrixXd A = mat({{0, 1}, {0, 0}}), B = mat({{0}, {1}});
  const double q1 = 3, q2 = 0.5, r = 2;
  const LqrDesign d = design_lqr({A, B, {"x", "v"}}, mat({{q1, 0}, {0, q2}}), scalar(r));
  ASSERT_EQ(d.K.rows(), 1);
  ASSERT_EQ(d.K.cols(), 2);
  const double k1 = std::sqrt(q1 / r), k2 = std::sqrt(q2 / r + 2 * std::sqrt(q1 / r));
  EXPECT_NEAR(d.K(0, 0), k1, 1e-12 * k1);
  EXPECT_NEAR(d.K(0, 1), k2, 1e-12 * k2);
  EXPECT_LT(d.residual, 1e-12);
  // The closed loop s^2 + k2 s + k1: its poles have sum -k2 and product k1.
  EXPECT_NEAR(d.closed_loop_poles.sum().real(), -k2, 1e-12);
  EXPECT_NEAR(d.closed_loop_poles.prod().real(), k1, 1e-12);
  EXPECT_LT(max_real(d.closed_loop_poles), 0);
}

TEST(LqrDoubleIntegrator, DiagonalGivenAsAVectorIsTheSameDesign) {
  const MatrixXd A = mat({{0, 1}, {0, 0}}), B = mat({{0}, {1}});
  const LqrDesign full = design_lqr({A, B, {}}, mat({{3, 0}, {0, 0.5}}), scalar(2));
  const LqrDesign diag = design_lqr({A, B, {}}, mat({{3}, {0.5}}), scalar(2));
  EXPECT_EQ(diag.K, full.K);
  EXPECT_EQ(diag.P, full.P);
}

struct RandomPlant {
  int states, inputs;
  unsigned seed;
  bool stable;
};
void PrintTo(const RandomPlant& p, std::ostream* os) {
  *os << p.states << " states, " << p.inputs << " inputs, seed " << p.seed
      << (p.stable ? ", stable" : ", unstable");
}

class CareRandom : public ::testing::TestWithParam<RandomPlant> {};

TEST_P(CareRandom, SolvesTheEquationWithASymmetricPsdStabilizingP) {
  const RandomPlant plant = GetParam();
  std::mt19937 gen(plant.seed);
  const Eigen::Index n = plant.states, m = plant.inputs;
  MatrixXd A = 2 * random_matrix(n, n, gen);
  // Shifting by the 1-norm bound on the spectral radius makes every eigenvalue stable.
  if (plant.stable) A -= (A.cwiseAbs().colwise().sum().maxCoeff() + 0.5) * MatrixXd::Identity(n, n);
  const MatrixXd B = random_matrix(n, m, gen);
  const MatrixXd C = random_matrix(n / 2, n, gen);  // a singular PSD Q, (Q, A) still observable
  const MatrixXd Q = C.transpose() * C;
  const MatrixXd D = random_matrix(m, m, gen);
  const MatrixXd R = D.transpose() * D + 0.1 * MatrixXd::Identity(m, m);
  ASSERT_EQ(max_real(eigenvalues(A)) < 0, plant.stable) << "the plant is not as named";

  const LqrDesign d = design_lqr({A, B, {}}, Q, R);
  EXPECT_LT(residual_of(A, B, Q, R, d.P), 1e-10);
  EXPECT_LT(d.residual, 1e-10);
  EXPECT_LE((d.P - d.P.transpose()).norm(), 1e-12 * d.P.norm());
  const VectorXd p = symmetric_eigenvalues(d.P);
  EXPECT_GE(p.minCoeff(), -1e-10 * p.maxCoeff());
  EXPECT_LT(max_real(d.closed_loop_poles), 0);
  EXPECT_LT(max_real(eigenvalues(A - B * d.K)), 0);
  EXPECT_LT((d.K - R.inverse() * B.transpose() * d.P).norm(), 1e-10 * d.K.norm());
}

INSTANTIATE_TEST_SUITE_P(Care, CareRandom,
                         ::testing::Values(RandomPlant{4, 1, 1, true}, RandomPlant{4, 1, 2, false},
                                           RandomPlant{6, 2, 3, true}, RandomPlant{7, 2, 4, false},
                                           RandomPlant{10, 3, 5, true},
                                           RandomPlant{10, 3, 6, false}));

// The cart-pole linearized upright: cart mass M, pole mass m, length l, theta positive toward +x,
// state [x, x_dot, theta, theta_dot]: x_ddot = (F - m g theta) / M,
// theta_ddot = ((M + m) g theta - F) / (M l).
LinearModel cart_pole() {
  const double M = 1, m = 1, l = 2, g = 9.81;
  MatrixXd A = MatrixXd::Zero(4, 4), B = MatrixXd::Zero(4, 1);
  A(0, 1) = 1;
  A(1, 2) = -m * g / M;
  A(2, 3) = 1;
  A(3, 2) = (M + m) * g / (M * l);
  B(1, 0) = 1 / M;
  B(3, 0) = -1 / (M * l);
  return {A, B, {"x", "x_dot", "theta", "theta_dot"}};
}

TEST(LqrCartPole, CostMatchesTheIntegratedClosedLoop) {
  const LinearModel plant = cart_pole();
  const MatrixXd Q = VectorXd((VectorXd(4) << 1, 1, 1e4, 1e3).finished()).asDiagonal();
  const MatrixXd R = scalar(20);
  const LqrDesign d = design_lqr(plant, Q, R);
  EXPECT_LT(residual_of(plant.A, plant.B, Q, R, d.P), 1e-12);
  EXPECT_LT(max_real(d.closed_loop_poles), 0);

  // J = integral of x'Qx + u'Ru with u = -Kx along the closed loop, by RK4 on [x; J], over 40
  // time constants of the slowest pole with 100 steps per time constant of the fastest.
  const MatrixXd Acl = plant.A - plant.B * d.K;
  const MatrixXd W = Q + d.K.transpose() * R * d.K;
  const double slowest = -max_real(d.closed_loop_poles);
  const double fastest = d.closed_loop_poles.cwiseAbs().maxCoeff();
  const double dt = 0.01 / fastest;
  const auto steps = static_cast<long>(std::ceil(40 / slowest / dt));
  auto rate = [&](const VectorXd& z) {
    VectorXd dz(5);
    dz.head(4) = Acl * z.head(4);
    dz(4) = z.head(4).dot(W * z.head(4));
    return dz;
  };
  const VectorXd x0 = (VectorXd(4) << 0.3, -0.2, 0.1, 0.05).finished();
  VectorXd z(5);
  z << x0, 0;
  for (long k = 0; k < steps; ++k) {
    const VectorXd k1 = rate(z), k2 = rate(z + 0.5 * dt * k1), k3 = rate(z + 0.5 * dt * k2),
                   k4 = rate(z + dt * k3);
    z += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  const double predicted = x0.dot(d.P * x0);
  EXPECT_NEAR(z(4), predicted, 1e-6 * predicted);
}

TEST(Controllability, ControllablePairsHaveAPositiveMargin) {
  const Controllability di = check_controllability(mat({{0, 1}, {0, 0}}), mat({{0}, {1}}));
  EXPECT_TRUE(di.controllable);
  EXPECT_GT(di.margin, 1e-3);
  EXPECT_TRUE(di.uncontrollable_mode.empty());
  const LinearModel cp = cart_pole();
  EXPECT_TRUE(check_controllability(cp.A, cp.B).controllable);
}

// A double integrator plus a decoupled mode that B does not reach (a zero row of B).
LinearModel with_decoupled_mode(double lambda) {
  return {mat({{0, 1, 0}, {0, 0, 0}, {0, 0, lambda}}), mat({{0}, {1}, {0}}), {}};
}

TEST(Controllability, AnUnreachedModeIsNamed) {
  const LinearModel plant = with_decoupled_mode(0.5);
  const Controllability c = check_controllability(plant.A, plant.B);
  EXPECT_FALSE(c.controllable);
  EXPECT_LT(c.margin, 1e-12);
  EXPECT_EQ(c.uncontrollable_mode, "lambda = 0.5");

  const MatrixXd Q = MatrixXd::Identity(3, 3), R = scalar(1);
  const std::string lqr = error_of([&] { design_lqr(plant, Q, R); });
  EXPECT_NE(lqr.find("not controllable"), std::string::npos) << lqr;
  EXPECT_NE(lqr.find("lambda = 0.5"), std::string::npos) << lqr;
  const std::string care = error_of([&] { solve_care(plant.A, plant.B, Q, R); });
  EXPECT_NE(care.find("not stabilizable"), std::string::npos) << care;
  EXPECT_NE(care.find("lambda = 0.5"), std::string::npos) << care;
}

TEST(Controllability, AnUnreachedOscillationIsNamedAsComplex) {
  MatrixXd A = MatrixXd::Zero(4, 4);
  A.topLeftCorner(2, 2) = mat({{0, 1}, {0, 0}});
  A.bottomRightCorner(2, 2) = mat({{0.3, 1.1}, {-1.1, 0.3}});  // 0.3 +- 1.1i
  const MatrixXd B = mat({{0}, {1}, {0}, {0}});
  const Controllability c = check_controllability(A, B);
  EXPECT_FALSE(c.controllable);
  EXPECT_TRUE(c.uncontrollable_mode == "lambda = 0.3+1.1i" ||
              c.uncontrollable_mode == "lambda = 0.3-1.1i")
      << c.uncontrollable_mode;
}

TEST(CareStabilizable, AStableUnreachedModeStillHasASolutionButNoLqrDesign) {
  const LinearModel plant = with_decoupled_mode(-0.5);
  const MatrixXd Q = MatrixXd::Identity(3, 3), R = scalar(1);
  const CareSolution s = solve_care(plant.A, plant.B, Q, R);
  EXPECT_LT(residual_of(plant.A, plant.B, Q, R, s.P), 1e-12);
  // The decoupled mode keeps its dynamics: p33 solves -p/2 - p/2 + 1 = 0.
  EXPECT_NEAR(s.P(2, 2), 1.0, 1e-12);
  const std::string lqr = error_of([&] { design_lqr(plant, Q, R); });
  EXPECT_NE(lqr.find("lambda = -0.5"), std::string::npos) << lqr;
}

TEST(CareImaginaryAxis, AnUnweightedUndampedModeHasNoStabilizingSolution) {
  // An oscillator with Q = 0: the Hamiltonian keeps A's eigenvalues +-i.
  const std::string care = error_of([] {
    solve_care(mat({{0, 1}, {-1, 0}}), mat({{0}, {1}}), MatrixXd::Zero(2, 2), scalar(1));
  });
  EXPECT_NE(care.find("imaginary axis"), std::string::npos) << care;
}

TEST(CareErrors, BadSizesAndWeightsAreNamed) {
  const MatrixXd A = mat({{0, 1}, {0, 0}}), B = mat({{0}, {1}}), Q = MatrixXd::Identity(2, 2);
  const MatrixXd R = scalar(1);
  const auto expect = [](const std::function<void()>& f, const std::string& part) {
    const std::string message = error_of(f);
    EXPECT_NE(message.find(part), std::string::npos) << message;
  };
  expect([&] { solve_care(MatrixXd::Zero(2, 3), B, Q, R); },
         "A must be square and non-empty (got 2 x 3)");
  expect([&] { solve_care(MatrixXd(), MatrixXd(), MatrixXd(), R); }, "A must be square");
  expect([&] { solve_care(A, mat({{0}, {1}, {2}}), Q, R); }, "B must be n x m with n = 2 rows");
  expect([&] { solve_care(A, MatrixXd::Zero(2, 0), Q, R); }, "m >= 1 inputs (got 2 x 0)");
  expect([&] { solve_care(A, B, MatrixXd::Identity(3, 3), R); }, "Q must be n x n = 2 x 2");
  expect([&] { solve_care(A, B, Q, MatrixXd::Identity(2, 2)); }, "R must be m x m = 1 x 1");
  expect([&] { solve_care(A, B, mat({{1, 1}, {0, 1}}), R); }, "Q must be symmetric");
  expect([&] { solve_care(A, B, mat({{1, 0}, {0, -1}}), R); }, "Q must be positive semi-definite");
  expect([&] { solve_care(A, B, Q, scalar(0)); }, "R must be positive definite");
  expect([&] { solve_care(A, B, Q, scalar(-1)); }, "R must be positive definite");
  expect(
      [&] {
        solve_care(A, mat({{0, 1}, {1, 0}}), Q, mat({{1, 2}, {0, 1}}));
      },
      "R must be symmetric");
  expect([&] { solve_care(mat({{0, NAN}, {0, 0}}), B, Q, R); }, "A contains a non-finite value");
  expect([&] { solve_care(A, B, Q, scalar(INFINITY)); }, "R contains a non-finite value");
  expect([&] { check_controllability(A, MatrixXd::Zero(3, 1)); }, "B must be n x m");
  expect([&] { design_lqr({A, B, {}}, mat({{1}, {1}, {1}}), R); }, "Q must be n x n = 2 x 2");
}

}  // namespace
}  // namespace nefsim::models
