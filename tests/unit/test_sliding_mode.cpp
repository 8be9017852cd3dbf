// Sliding-mode control: the double integrator's optimal sliding surface, the sliding motion's
// cost and the reaching law's closed form on the linearized cartpole.

#include <cmath>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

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

NodeModelPtr sliding_mode(const NodeResolver& r,
                          std::initializer_list<std::pair<const char*, double>> numbers,
                          std::optional<MatrixXd> Q = std::nullopt) {
  ParamValues p("smc");
  p.set("plant", std::string("cart"));
  for (const auto& [name, v] : numbers) p.set(name, v);
  if (Q) p.set("Q", *Q);
  return sliding_mode_node_type().make(p, r);
}

// The motion on C x = 0 under the equivalent control u = -(CB)^-1 C A x, in coordinates w of an
// orthonormal basis N of the surface: w' = N' (I - B (CB)^-1 C) A N w.
struct SlidingMotion {
  MatrixXd N, Ar;
};
SlidingMotion sliding_motion(const LinearModel& model, const Eigen::RowVectorXd& C) {
  const MatrixXd Aeq =
      (MatrixXd::Identity(model.states(), model.states()) - model.B * C / (C * model.B)(0, 0)) *
      model.A;
  const MatrixXd N = Eigen::FullPivLU<MatrixXd>(C).kernel().householderQr().householderQ() *
                     MatrixXd::Identity(model.states(), model.states() - 1);
  return {N, N.transpose() * Aeq * N};
}

// Integral of x'Qx along the sliding motion from the surface point above z1 = w (the part of x
// orthogonal to B, in the basis Nb): x0 = Nb w + beta B with beta putting x0 on C x = 0.
double sliding_cost(const LinearModel& model, const Eigen::RowVectorXd& C, const MatrixXd& Q,
                    const MatrixXd& Nb, const VectorXd& w) {
  const SlidingMotion s = sliding_motion(model, C);
  const Eigen::Index r = s.Ar.rows();
  // The Lyapunov equation Ar' W + W Ar + N'QN = 0, vectorized: (I kron Ar' + Ar' kron I) vec(W).
  MatrixXd L = MatrixXd::Zero(r * r, r * r);
  const MatrixXd I = MatrixXd::Identity(r, r), At = s.Ar.transpose();
  for (Eigen::Index i = 0; i < r; ++i)
    for (Eigen::Index j = 0; j < r; ++j) L.block(i * r, j * r, r, r) = I(i, j) * At + At(i, j) * I;
  const MatrixXd QN = s.N.transpose() * Q * s.N;
  const VectorXd Wv = L.fullPivLu().solve(-Eigen::Map<const VectorXd>(QN.data(), r * r));
  const MatrixXd W = Eigen::Map<const MatrixXd>(Wv.data(), r, r);
  VectorXd x0 = Nb * w;
  x0 += -(C * x0)(0, 0) / (C * model.B)(0, 0) * model.B;
  const VectorXd w0 = s.N.transpose() * x0;
  return w0.dot(W * w0);
}

TEST(SlidingMode, DoubleIntegratorSurfaceIsTheHandDerivedOptimum) {
  // x1' = x2, x2' = 2 u: on the surface x2 = -k x1, and minimizing the integral of 4 x1^2 + x2^2
  // is the scalar LQR of x1' = x2 with q = 4, r = 1: k = sqrt(q / r) = 2, so s = 2 x1 + x2 (scaled
  // so that C B / |B| = 1).
  MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 2;
  const NodeResolver r =
      resolver({{"cart", std::make_shared<LinearPlant>(A, B, VectorXd::Zero(2))}});
  const NodeModelPtr made = sliding_mode(r, {}, diag({4, 1}));
  ASSERT_TRUE(made->feedback_gains());
  const MatrixXd C = *made->feedback_gains();
  ASSERT_EQ(C.rows(), 1);
  ASSERT_EQ(C.cols(), 2);
  EXPECT_NEAR(C(0, 0), 2, 1e-9);
  EXPECT_NEAR(C(0, 1), 1, 1e-12);
  EXPECT_EQ(made->size_in(), 2u);
  EXPECT_EQ(made->size_out(), 1u);
  EXPECT_TRUE(made->direct_feedthrough());
}

TEST(SlidingMode, ReducedDynamicsAreStable) {
  const NodeModelPtr made = sliding_mode(cartpole_resolver(), {});
  const Eigen::RowVectorXd C = made->feedback_gains()->row(0);
  EXPECT_NEAR((C * cartpole().B)(0, 0), cartpole().B.norm(), 1e-12);  // the scale of s
  const SlidingMotion s = sliding_motion(cartpole(), C);
  EXPECT_NEAR((s.N.transpose() * s.N - MatrixXd::Identity(3, 3)).norm(), 0, 1e-12);
  EXPECT_NEAR((C * s.N).norm(), 0, 1e-12);
  const Eigen::VectorXcd poles = eigenvalues(s.Ar);
  for (Eigen::Index i = 0; i < poles.size(); ++i)
    EXPECT_LT(poles[i].real(), -0.1) << poles.transpose();
}

TEST(SlidingMode, SurfaceMinimizesTheSlidingMotionsCost) {
  // Utkin-Young: the surface minimizes the integral of x'Qx along the sliding motion for every
  // start, here with weights that couple the coordinates across B; other surfaces cost more.
  const MatrixXd Q = diag({1, 2, 10, 3});
  const LinearModel model = cartpole();
  const Eigen::RowVectorXd C = sliding_mode(cartpole_resolver(), {}, Q)->feedback_gains()->row(0);
  const MatrixXd Nb =
      Eigen::FullPivLU<MatrixXd>(model.B.transpose()).kernel().householderQr().householderQ() *
      MatrixXd::Identity(4, 3);
  // Small steps both ways along each axis and some random directions: at the optimum the cost's
  // slope is zero, so each costs more (by about the squared step, 1e-6 relative).
  std::vector<Eigen::RowVectorXd> directions;
  for (Eigen::Index i = 0; i < 4; ++i)
    for (const double sign : {-1.0, 1.0})
      directions.emplace_back(sign * Eigen::RowVectorXd::Unit(4, i));
  std::mt19937 gen(7);
  std::normal_distribution<double> normal;
  for (int k = 0; k < 8; ++k) {
    Eigen::RowVectorXd d(4);
    for (double& v : d) v = normal(gen);
    directions.push_back(d.normalized());
  }
  for (int trial = 0; trial < 5; ++trial) {
    VectorXd w(3);
    for (double& v : w) v = normal(gen);
    const double best = sliding_cost(model, C, Q, Nb, w);
    EXPECT_GT(best, 0);
    for (const Eigen::RowVectorXd& d : directions)
      EXPECT_GT(sliding_cost(model, C + 1e-3 * C.norm() * d, Q, Nb, w), best * (1 + 1e-12)) << d;
  }
}

TEST(SlidingMode, SlidingVariableFollowsTheReachingLawAndTheStateGoesToZero) {
  // On the linear plant s' = -eta sat(s / phi): s falls at rate eta until |s| = phi (at t1),
  // then s = phi exp(-eta (t - t1) / phi). The control is held over each step, hence the tolerance.
  const double eta = 10, phi = 0.1, dt = 1e-4;
  const NodeModelPtr made =
      sliding_mode(cartpole_resolver(), {{"eta", eta}, {"boundary_layer", phi}});
  const VectorXd C = made->feedback_gains()->row(0).transpose();
  const VectorXd x0 = vec({0.1, 0, 0.3, 0});
  const double s0 = C.dot(x0);
  ASSERT_GT(std::abs(s0), 4 * phi) << "the start must lie well outside the boundary layer";
  const double sign = s0 > 0 ? 1 : -1, t1 = (std::abs(s0) - phi) / eta;
  const auto closed_form = [&](double t) {
    return t < t1 ? s0 - sign * eta * t : sign * phi * std::exp(-eta * (t - t1) / phi);
  };
  auto controller = made->clone();
  auto plant = cartpole_plant(x0)->clone();
  double worst = 0;
  VectorXd x;
  close_loop(*plant, *controller, dt, 100000,
             [&](int k, const std::vector<double>& xk, const std::vector<double>&) {
               x = Eigen::Map<const VectorXd>(xk.data(), 4);
               const double t = k * dt;
               if (t < t1 + 10 * phi / eta)
                 worst = std::max(worst, std::abs(C.dot(x) - closed_form(t)));
             });
  EXPECT_LT(worst, 2 * eta * dt);  // one step of rate eta, where the step straddles |s| = phi
  EXPECT_LT(x.lpNorm<Eigen::Infinity>(), 1e-3) << x.transpose();  // after 10 s
}

TEST(SlidingMode, ForceLimitClipsTheControl) {
  const NodeModelPtr made = sliding_mode(cartpole_resolver(), {{"force_limit", 0.5}});
  auto c = made->clone();
  std::vector<double> x{0, 0, 0.5, 0}, u(1);
  c->output(0.001, x, u);
  EXPECT_DOUBLE_EQ(std::abs(u[0]), 0.5);
  EXPECT_NE(c->describe().find("force_limit=0.5"), std::string::npos) << c->describe();
}

TEST(SlidingMode, OutputAllocatesNothing) {
  auto c = sliding_mode(cartpole_resolver(), {})->clone();
  std::vector<double> x{0.1, -0.2, 0.05, 0.3}, u(1);
  const long before = nefsim::test::allocations();
  for (int k = 0; k < 100; ++k) {
    c->output(0.001 * (k + 1), x, u);
    c->advance(0.001 * (k + 1), x);
  }
  EXPECT_EQ(nefsim::test::allocations(), before);
}

TEST(SlidingMode, FactoryRejectsBadParametersNamingThem) {
  const NodeModelType type = sliding_mode_node_type();
  const auto params = [](const std::string& plant, const char* name = nullptr, ParamValue v = 0.0) {
    ParamValues p("smc");
    p.set("plant", plant);
    if (name) p.set(name, std::move(v));
    return p;
  };
  MatrixXd B2 = MatrixXd::Identity(2, 2);
  const NodeResolver r = resolver(
      {{"cart", cartpole_plant()},
       {"relay", passthrough_node(4)},
       {"two_inputs", std::make_shared<LinearPlant>(MatrixXd::Zero(2, 2), B2, VectorXd::Zero(2))}});
  EXPECT_EQ(invalid_attr(type, params("cart", "eta", -1.0), r), "eta");
  EXPECT_EQ(invalid_attr(type, params("cart", "boundary_layer", 0.0), r), "boundary_layer");
  EXPECT_EQ(invalid_attr(type, params("cart", "force_limit", -2.0), r), "force_limit");
  EXPECT_EQ(invalid_attr(type, params("cart", "Q", MatrixXd(MatrixXd::Identity(3, 3))), r), "Q");
  EXPECT_EQ(invalid_attr(type, params("cart", "Q", MatrixXd(diag({1, -1, 1, 1}))), r), "Q");
  EXPECT_EQ(invalid_attr(type, params("nowhere"), r), "plant");
  EXPECT_EQ(invalid_attr(type, params("relay"), r), "plant");
  EXPECT_EQ(invalid_attr(type, params("two_inputs"), r), "plant");
}

}  // namespace
}  // namespace nefsim::models
