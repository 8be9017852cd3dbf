// MPC: a QP condensed here from a cost rollout (not from the controller's matrices), its KKT
// conditions, warm starts and closed loops on the linearized cartpole.

#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../../models/src/box_qp.hpp"
#include "allocation_counter.hpp"
#include "controller_test_support.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/models/controllers.hpp"
#include "nefsim/models/lqr.hpp"
#include "nefsim/models/plant.hpp"

namespace nefsim::models {
namespace {

using namespace test_support;
using Eigen::MatrixXd;
using Eigen::VectorXd;

// Zero-order hold by the exponential series, independently of the controller's augmented
// matrix exponential: Ad = sum (A h)^k / k!, Bd = sum A^k h^(k+1) / (k+1)! B.
void zoh_by_series(const MatrixXd& A, const MatrixXd& B, double h, MatrixXd& Ad, MatrixXd& Bd) {
  const Eigen::Index n = A.rows();
  Ad = MatrixXd::Identity(n, n);
  MatrixXd term = MatrixXd::Identity(n, n), integral = h * MatrixXd::Identity(n, n);
  for (int k = 1; k < 40; ++k) {
    term = (term * A * h / k).eval();  // (A h)^k / k!
    Ad += term;
    integral += term * h / (k + 1);  // A^k h^(k+1) / (k+1)!
  }
  Bd = integral * B;
}

// The MPC's QP, built from the cost it minimizes: J(U, x0) = sum_{k<N} h (x'Qx + u'Ru) + x_N'P x_N
// is 1/2 U'HU + x0'F'U + x0'G x0, so H and F follow from J at unit vectors (exact for a quadratic).
struct Condensed {
  MatrixXd H, F;
};
Condensed condensed_from_rollouts(const LinearModel& model, const MatrixXd& Q, const MatrixXd& R,
                                  int N, double h) {
  MatrixXd Ad, Bd;
  zoh_by_series(model.A, model.B, h, Ad, Bd);
  const MatrixXd P = solve_care(model.A, model.B, Q, R).P;
  const Eigen::Index n = model.states(), nU = N;
  const auto J = [&](const VectorXd& U, const VectorXd& x0) {
    VectorXd x = x0;
    double cost = 0;
    for (int k = 0; k < N; ++k) {
      const double u = U[k];
      cost += h * (x.dot(Q * x) + u * R(0, 0) * u);
      x = (Ad * x + Bd * u).eval();
    }
    return cost + x.dot(P * x);
  };
  const auto e = [](Eigen::Index size, Eigen::Index i) {
    return VectorXd(VectorXd::Unit(size, i));
  };
  const VectorXd U0 = VectorXd::Zero(nU), X0 = VectorXd::Zero(n);
  Condensed c{MatrixXd(nU, nU), MatrixXd(nU, n)};
  for (Eigen::Index i = 0; i < nU; ++i) {
    for (Eigen::Index j = 0; j < nU; ++j)
      c.H(i, j) = J(e(nU, i) + e(nU, j), X0) - J(e(nU, i), X0) - J(e(nU, j), X0);
    for (Eigen::Index j = 0; j < n; ++j)
      c.F(i, j) = J(e(nU, i), e(n, j)) - J(e(nU, i), X0) - J(U0, e(n, j));
  }
  return c;
}

const MatrixXd kMpcQ = diag({1, 1, 10, 1});
const MatrixXd kMpcR = MatrixXd::Constant(1, 1, 0.1);

ParamValues mpc_params(std::initializer_list<std::pair<const char*, ParamValue>> extra = {}) {
  ParamValues p("mpc");
  p.set("plant", std::string("cart"));
  p.set("Q", kMpcQ);
  p.set("R", kMpcR);
  for (const auto& [name, v] : extra) p.set(name, v);
  return p;
}

NodeModelPtr mpc(const ParamValues& p) { return mpc_node_type().make(p, cartpole_resolver()); }

double first_move(NodeModel& c, const VectorXd& x0, double t) {
  double u = 0;
  c.output(t, {x0.data(), static_cast<std::size_t>(x0.size())}, {&u, 1});
  return u;
}

// KKT of min 1/2 U'HU + g'U on lo <= U <= hi: the gradient is zero on free variables and pushes
// into the bound at active ones.
void expect_kkt(const MatrixXd& H, const VectorXd& g, const VectorXd& U, double lo, double hi,
                double tol) {
  const VectorXd gradient = H * U + g;
  for (Eigen::Index i = 0; i < U.size(); ++i) {
    EXPECT_GE(U[i], lo);
    EXPECT_LE(U[i], hi);
    if (U[i] == lo) {
      EXPECT_GE(gradient[i], -tol) << "at the lower bound, i = " << i;
    } else if (U[i] == hi) {
      EXPECT_LE(gradient[i], tol) << "at the upper bound, i = " << i;
    } else {
      EXPECT_NEAR(gradient[i], 0, tol) << "free, i = " << i;
    }
  }
}

TEST(Mpc, FirstMoveIsTheUnconstrainedMinimizerWhenNoBoundIsActive) {
  const Condensed qp = condensed_from_rollouts(cartpole(), kMpcQ, kMpcR, 20, 0.01);
  const VectorXd x0 = vec({0.1, -0.2, 0.05, 0.3});
  const VectorXd U = -qp.H.ldlt().solve(qp.F * x0);
  for (const ParamValues& p : {mpc_params(), mpc_params({{"force_limit", 1e6}})}) {
    const NodeModelPtr made = mpc(p);
    auto c = made->clone();
    EXPECT_NEAR(first_move(*c, x0, 0.01), U[0], 1e-9 * std::abs(U[0]));
    ASSERT_TRUE(made->feedback_gains());  // the unconstrained first-move gain: u0 = -K x0
    EXPECT_NEAR(-(*made->feedback_gains() * x0)(0), U[0], 1e-9 * std::abs(U[0]));
  }
}

TEST(Mpc, TightBoundsGiveAKktPointAndTheNodeAppliesItsFirstInput) {
  const double limit = 5, h = 0.05;
  const Condensed qp = condensed_from_rollouts(cartpole(), kMpcQ, kMpcR, 20, h);
  const VectorXd x0 = vec({0, 0, 0.2, 0});
  const VectorXd g = qp.F * x0;
  detail::BoxQp solver(qp.H, VectorXd::Constant(20, -limit), VectorXd::Constant(20, limit));
  solver.solve(g);
  const VectorXd U = solver.solution();
  int active = 0;
  for (const double u : U) active += std::abs(u) == limit;
  EXPECT_GE(active, 3) << U.transpose();
  EXPECT_LT(active, 20) << U.transpose();
  expect_kkt(qp.H, g, U, -limit, limit, 1e-9);
  auto c = mpc(mpc_params({{"force_limit", limit}, {"sample_time", h}}))->clone();
  EXPECT_NEAR(first_move(*c, x0, h), U[0], 1e-9);
}

TEST(Mpc, WarmStartedSolvesMatchColdStarts) {
  // A sequence of states along a trajectory: the shifted previous solution as the start must
  // reach the same optimum as a solve from scratch.
  const double limit = 3;
  const Condensed qp = condensed_from_rollouts(cartpole(), kMpcQ, kMpcR, 20, 0.01);
  const VectorXd lo = VectorXd::Constant(20, -limit), hi = VectorXd::Constant(20, limit);
  detail::BoxQp warm(qp.H, lo, hi);
  for (int k = 0; k < 30; ++k) {
    const VectorXd x = vec({0.02 * k, -0.1, 0.4 * std::exp(-0.1 * k), 0.5 * std::cos(0.3 * k)});
    const VectorXd g = qp.F * x;
    warm.solve(g);
    detail::BoxQp cold(qp.H, lo, hi);
    cold.solve(g);
    EXPECT_LT((warm.solution() - cold.solution()).lpNorm<Eigen::Infinity>(), 1e-9) << "k = " << k;
    expect_kkt(qp.H, g, warm.solution(), -limit, limit, 1e-9);
    warm.shift(1);
  }
}

TEST(Mpc, TwoDecoupledInputsPlanAsTwoSingleInputControllers) {
  // Two double integrators, each with its own input and diagonal weights: the cost and the box
  // separate, so each input of the two-input MPC is what a one-input MPC of its plant applies.
  MatrixXd A = MatrixXd::Zero(4, 4), B = MatrixXd::Zero(4, 2), A1(2, 2), B1(2, 1);
  A1 << 0, 1, 0, 0;
  B1 << 0, 1;
  A.topLeftCorner(2, 2) = A.bottomRightCorner(2, 2) = A1;
  B.block(0, 0, 2, 1) = B.block(2, 1, 2, 1) = B1;
  const NodeResolver r =
      resolver({{"both", std::make_shared<LinearPlant>(A, B, VectorXd::Zero(4))},
                {"one", std::make_shared<LinearPlant>(A1, B1, VectorXd::Zero(2))}});
  const auto make = [&](const std::string& plant, const MatrixXd& Q, const MatrixXd& R) {
    ParamValues p("mpc");
    p.set("plant", plant);
    p.set("Q", Q);
    p.set("R", R);
    p.set("force_limit", 1.0);
    return mpc_node_type().make(p, r)->clone();
  };
  auto both = make("both", diag({1, 2, 3, 4}), diag({0.5, 0.7}));
  auto first = make("one", diag({1, 2}), diag({0.5}));
  auto second = make("one", diag({3, 4}), diag({0.7}));
  ASSERT_EQ(both->size_out(), 2u);
  const std::vector<double> x{5, 2, -0.3, 0.4};
  std::vector<double> u(2);
  both->output(0.01, x, u);
  EXPECT_NEAR(u[0], first_move(*first, vec({x[0], x[1]}), 0.01), 1e-9);
  EXPECT_NEAR(u[1], first_move(*second, vec({x[2], x[3]}), 0.01), 1e-9);
  EXPECT_EQ(std::abs(u[0]), 1.0) << "the first input should be at its bound";
}

TEST(Mpc, ClosedLoopWithAForceLimitStabilizesTheCartpole) {
  const double limit = 5, dt = 0.001;
  auto c = mpc(mpc_params({{"force_limit", limit}}))->clone();
  auto plant = cartpole_plant(vec({0, 0, 0.2, 0}))->clone();
  double peak = 0;
  std::vector<double> x;
  close_loop(*plant, *c, dt, 10000,
             [&](int, const std::vector<double>& xk, const std::vector<double>& u) {
               peak = std::max(peak, std::abs(u[0]));
               x = xk;
             });
  EXPECT_LE(peak, limit);
  EXPECT_EQ(peak, limit) << "the bound should be active at the start";
  EXPECT_LT(std::abs(x[0]), 1e-2);
  EXPECT_LT(std::abs(x[2]), 1e-3);
}

TEST(Mpc, HoldsItsInputBetweenSamples) {
  auto c = mpc(mpc_params({{"sample_time", 0.005}}))->clone();
  auto plant = cartpole_plant(vec({0, 0, 0.1, 0}))->clone();
  std::vector<double> u;
  close_loop(
      *plant, *c, 0.001, 20,
      [&](int, const std::vector<double>&, const std::vector<double>& uk) { u.push_back(uk[0]); });
  for (int k = 0; k < 20; ++k) {
    if (k % 5) {
      EXPECT_EQ(u[k], u[k - 1]) << "k = " << k;
    } else if (k) {
      EXPECT_NE(u[k], u[k - 1]) << "k = " << k;
    }
  }
}

TEST(Mpc, ReplanWithHorizon20AllocatesNothing) {
  auto c = mpc(mpc_params({{"horizon", 20LL}, {"force_limit", 5.0}}))->clone();
  auto plant = cartpole_plant(vec({0, 0, 0.2, 0}))->clone();
  close_loop(*plant, *c, 0.01, 5,
             [](int, const std::vector<double>&, const std::vector<double>&) {});
  std::vector<double> x(4), u(1);
  const long before = nefsim::test::allocations();
  for (int k = 5; k < 105; ++k) {  // the plant here allocates, so it is stepped outside the count
    x[2] = 0.2 * std::cos(0.1 * k);
    c->output((k + 1) * 0.01, x, u);
    c->advance((k + 1) * 0.01, x);
  }
  EXPECT_EQ(nefsim::test::allocations(), before);
}

TEST(Mpc, SampleTimeThatIsNotAMultipleOfTheStepIsASimulationError) {
  const VectorXd x0 = VectorXd::Zero(4);
  auto odd = mpc(mpc_params({{"sample_time", 0.015}}))->clone();
  EXPECT_THROW(first_move(*odd, x0, 0.01), SimulationError);
  auto shorter = mpc(mpc_params({{"sample_time", 0.005}}))->clone();
  EXPECT_THROW(first_move(*shorter, x0, 0.01), SimulationError);
  // 0.03 / 0.01 is 2.9999999999999996
  auto three = mpc(mpc_params({{"sample_time", 0.03}}))->clone();
  EXPECT_NO_THROW(first_move(*three, x0, 0.01));
}

TEST(Mpc, FactoryRejectsBadParametersNamingThem) {
  const NodeModelType type = mpc_node_type();
  const NodeResolver r = cartpole_resolver();
  EXPECT_EQ(invalid_attr(type, mpc_params({{"horizon", 0LL}}), r), "horizon");
  EXPECT_EQ(invalid_attr(type, mpc_params({{"horizon", 2.5}}), r), "horizon");
  EXPECT_EQ(invalid_attr(type, mpc_params({{"sample_time", -0.01}}), r), "sample_time");
  EXPECT_EQ(invalid_attr(type, mpc_params({{"force_limit", 0.0}}), r), "force_limit");
  EXPECT_EQ(invalid_attr(type, mpc_params({{"force_limit", 1.0}, {"u_min", -1.0}}), r), "u_min");
  EXPECT_EQ(invalid_attr(type, mpc_params({{"u_min", 1.0}, {"u_max", -1.0}}), r), "u_max");
  EXPECT_EQ(invalid_attr(type, mpc_params({{"R", MatrixXd(MatrixXd::Zero(1, 1))}}), r), "R");
  EXPECT_EQ(invalid_attr(type, mpc_params({{"Q", MatrixXd(MatrixXd::Identity(2, 2))}}), r), "Q");
  EXPECT_EQ(invalid_attr(type, mpc_params({{"plant", std::string("nowhere")}}), r), "plant");
  EXPECT_EQ(invalid_attr(type, mpc_params({{"plant", std::string("relay")}}), r), "plant");
  ParamValues no_R("mpc");
  no_R.set("plant", std::string("cart"));
  no_R.set("Q", kMpcQ);
  EXPECT_EQ(invalid_attr(type, no_R, r), "R");
}

}  // namespace
}  // namespace nefsim::models
