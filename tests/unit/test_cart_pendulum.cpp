// The n-link pendulum on a cart against physics derived independently: energy conservation,
// the power balance with damping and force, equations of motion rebuilt numerically from the
// Lagrangian of the bobs' Cartesian positions, a tightly integrated closed-form cartpole, and
// the linearization against a finite-difference Jacobian.

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/models/cart_pendulum.hpp"
#include "nefsim/models/lqr.hpp"

namespace nefsim::models {
namespace {

// The paper's multi-link systems: bob mass 1/n kg and link length 2/n m, initial angles
// 0.2, 0.18, ... rad (tab:expcontrol), with a 1 kg cart.
CartPendulumParams paper_system(std::size_t n, double cart_damping = 0.0,
                                double joint_damping = 0.0) {
  CartPendulumParams p;
  p.cart_mass = 1.0;
  p.cart_damping = cart_damping;
  p.links.assign(n,
                 Link{1.0 / static_cast<double>(n), 2.0 / static_cast<double>(n), joint_damping});
  p.initial_state = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(p.state_size()));
  for (std::size_t j = 0; j < n; ++j)
    p.initial_state[static_cast<Eigen::Index>(2 * (j + 1))] = 0.2 - 0.02 * static_cast<double>(j);
  p.fall_angle.reset();
  return p;
}

// The Lagrangian L = T - V written from the bobs' Cartesian positions and velocities, with no
// mass matrix: an independent statement of the same physics.
double lagrangian(const CartPendulumParams& p, const Eigen::VectorXd& q,
                  const Eigen::VectorXd& qd) {
  double vx = qd[0], vy = 0.0, y = 0.0;
  double T = 0.5 * p.cart_mass * qd[0] * qd[0], V = 0.0;
  for (std::size_t j = 0; j < p.links.size(); ++j) {
    const auto J = static_cast<Eigen::Index>(j + 1);
    const double l = p.links[j].length;
    vx += l * std::cos(q[J]) * qd[J];
    vy -= l * std::sin(q[J]) * qd[J];
    y += l * std::cos(q[J]);
    T += 0.5 * p.links[j].mass * (vx * vx + vy * vy);
    V += p.links[j].mass * p.gravity * y;
  }
  return T - V;
}

// q'' from Euler-Lagrange by finite differences of L: M = d2L/dqd2 (exact for a quadratic T),
// M q'' = F e0 + Q_damp + dL/dq - (d2L/dqd dq) qd.
Eigen::VectorXd lagrange_acceleration(const CartPendulumParams& p, const Eigen::VectorXd& s,
                                      double F) {
  const auto N = static_cast<Eigen::Index>(p.links.size() + 1);
  Eigen::VectorXd q(N), qd(N);
  for (Eigen::Index i = 0; i < N; ++i) {
    q[i] = s[2 * i];
    qd[i] = s[2 * i + 1];
  }
  // T is quadratic in qd, so differences in qd are exact; those in q are O(h^2) accurate.
  const double h = 1e-3;
  const auto L = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    return lagrangian(p, a, b);
  };
  const auto e = [&](Eigen::Index i) { return Eigen::VectorXd::Unit(N, i); };
  Eigen::MatrixXd M(N, N), C(N, N);
  Eigen::VectorXd dLdq(N);
  for (Eigen::Index i = 0; i < N; ++i) {
    dLdq[i] = (L(q + h * e(i), qd) - L(q - h * e(i), qd)) / (2 * h);
    for (Eigen::Index k = 0; k < N; ++k) {
      M(i, k) = (L(q, qd + h * e(i) + h * e(k)) - L(q, qd + h * e(i) - h * e(k)) -
                 L(q, qd - h * e(i) + h * e(k)) + L(q, qd - h * e(i) - h * e(k))) /
                (4 * h * h);
      C(i, k) = (L(q + h * e(k), qd + h * e(i)) - L(q + h * e(k), qd - h * e(i)) -
                 L(q - h * e(k), qd + h * e(i)) + L(q - h * e(k), qd - h * e(i))) /
                (4 * h * h);
    }
  }
  Eigen::VectorXd rhs = dLdq - C * qd;
  rhs[0] += F - p.cart_damping * qd[0];
  for (std::size_t j = 0; j < p.links.size(); ++j) {
    const auto J = static_cast<Eigen::Index>(j + 1);
    const double rel = qd[J] - (j > 0 ? qd[J - 1] : 0.0);
    rhs[J] -= p.links[j].damping * rel;
    if (J > 1) rhs[J - 1] += p.links[j].damping * rel;
  }
  return M.ldlt().solve(rhs);
}

class CartPendulumLinks : public ::testing::TestWithParam<std::size_t> {};

TEST_P(CartPendulumLinks, AccelerationsMatchTheLagrangianOfTheBobPositions) {
  const std::size_t n = GetParam();
  CartPendulumParams p = paper_system(n, 0.3, 0.05);
  CartPendulumDynamics dyn(p);
  Eigen::VectorXd s(static_cast<Eigen::Index>(p.state_size())), ds(s.size());
  for (int trial = 0; trial < 5; ++trial) {
    for (Eigen::Index i = 0; i < s.size(); ++i)
      s[i] = std::sin(1.7 * static_cast<double>(i + 1) + trial) * (i % 2 ? 2.0 : 0.8);
    const double F = 3.0 * std::cos(trial);
    dyn.derivative(s, F, ds);
    const Eigen::VectorXd qdd = lagrange_acceleration(p, s, F);
    for (Eigen::Index i = 0; i < qdd.size(); ++i) {
      EXPECT_DOUBLE_EQ(ds[2 * i], s[2 * i + 1]);
      EXPECT_NEAR(ds[2 * i + 1], qdd[i], 1e-5 * (1.0 + std::abs(qdd[i])))
          << "n=" << n << " q''[" << i << "]";
    }
  }
}

TEST_P(CartPendulumLinks, UnforcedUndampedMotionConservesEnergy) {
  const std::size_t n = GetParam();
  CartPendulumParams p = paper_system(n);
  CartPendulumDynamics dyn(p);
  // The energy scale: the potential swing of the whole pendulum.
  double scale = 0.0;
  for (const Link& l : p.links) scale += l.mass * p.gravity * 2.0 * l.length;
  // The largest energy error over `seconds` of free motion (the uncontrolled links fall and swing).
  const auto drift = [&](double h, double seconds) {
    Eigen::VectorXd s = p.initial_state;
    s[1] = 0.3;  // a moving cart too
    const double E0 = dyn.energy(s);
    double worst = 0.0;
    for (int k = 0; k < static_cast<int>(std::lround(seconds / h)); ++k) {
      dyn.rk4_step(s, 0.0, h);
      worst = std::max(worst, std::abs(dyn.energy(s) - E0));
    }
    return worst / scale;
  };
  EXPECT_LT(drift(1e-3, 10.0), 1e-5) << "n=" << n;
  // RK4's error is fourth order: halving the step divides the drift by about 16. A wrong
  // derivative would not conserve energy at any step, so the drift would not fall this way.
  // Over the first 2 s only: later the multi-link motion is chaotic, and the two runs part.
  const double at_1ms = drift(1e-3, 2.0), at_half = drift(5e-4, 2.0);
  EXPECT_GT(at_1ms / at_half, 10.0) << "n=" << n << " drift " << at_1ms << " vs " << at_half;
  EXPECT_LT(at_1ms / at_half, 25.0) << "n=" << n << " drift " << at_1ms << " vs " << at_half;
}

TEST_P(CartPendulumLinks, EnergyChangesByTheWorkOfTheForceMinusDissipation) {
  const std::size_t n = GetParam();
  CartPendulumParams p = paper_system(n, 0.4, 0.02);
  CartPendulumDynamics dyn(p);
  Eigen::VectorXd s = p.initial_state;
  const double h = 1e-4;
  double work = 0.0;
  const auto power = [&](const Eigen::VectorXd& x, double F) {
    return F * x[1] - dyn.dissipation(x);
  };
  const double E0 = dyn.energy(s);
  for (int k = 0; k < 20000; ++k) {  // 2 s under a varying force
    const double F = 2.0 * std::sin(3.0 * k * h);
    const double before = power(s, F);
    dyn.rk4_step(s, F, h);
    work += 0.5 * h * (before + power(s, F));  // trapezoid, O(h^2)
  }
  EXPECT_NEAR(dyn.energy(s) - E0, work, 1e-5) << "n=" << n;
}

TEST_P(CartPendulumLinks, LinearizationEqualsTheFiniteDifferenceJacobian) {
  const std::size_t n = GetParam();
  CartPendulumParams p = paper_system(n, 0.2, 0.03);
  CartPendulumDynamics dyn(p);
  const LinearModel lin = dyn.linearize();
  const auto S = static_cast<Eigen::Index>(p.state_size());
  ASSERT_EQ(lin.A.rows(), S);
  ASSERT_EQ(lin.B.rows(), S);
  ASSERT_EQ(lin.state_names.size(), static_cast<std::size_t>(S));
  const double h = 1e-6;
  Eigen::VectorXd plus(S), minus(S);
  for (Eigen::Index j = 0; j < S; ++j) {
    Eigen::VectorXd a = Eigen::VectorXd::Zero(S), b = a;
    a[j] = h;
    b[j] = -h;
    dyn.derivative(a, 0.0, plus);
    dyn.derivative(b, 0.0, minus);
    for (Eigen::Index i = 0; i < S; ++i)
      EXPECT_NEAR(lin.A(i, j), (plus[i] - minus[i]) / (2 * h), 1e-6) << i << "," << j;
  }
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(S);
  dyn.derivative(zero, h, plus);
  dyn.derivative(zero, -h, minus);
  for (Eigen::Index i = 0; i < S; ++i)
    EXPECT_NEAR(lin.B(i, 0), (plus[i] - minus[i]) / (2 * h), 1e-6);
  EXPECT_TRUE(check_controllability(lin.A, lin.B).controllable) << "n=" << n;
}

INSTANTIATE_TEST_SUITE_P(OneToFourLinks, CartPendulumLinks, ::testing::Values(1, 2, 3, 4));

TEST(CartPendulum, CartpoleLinearizationIsTheHandDerivedOne) {
  // M (x'') = F - m g theta and M l theta'' = (M + m) g theta - F about upright, with theta
  // positive toward +x. (The paper prints -(m+M)g/(ml) and -1/(Ml) for the theta'' row: the
  // signs of an angle measured the other way, and m for M in the first.)
  CartPendulumParams p;
  p.cart_mass = 1.5;
  p.links = {Link{0.7, 2.0, 0.0}};
  p.gravity = 9.81;
  const LinearModel lin = CartPendulumDynamics(p).linearize();
  const double M = 1.5, m = 0.7, l = 2.0, g = 9.81;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4, 4);
  A(0, 1) = 1;
  A(1, 2) = -m * g / M;
  A(2, 3) = 1;
  A(3, 2) = (M + m) * g / (M * l);
  Eigen::Vector4d B(0, 1 / M, 0, -1 / (M * l));
  EXPECT_TRUE(lin.A.isApprox(A, 1e-14)) << lin.A;
  EXPECT_TRUE(lin.B.isApprox(B, 1e-14)) << lin.B;
  EXPECT_EQ(lin.state_names, (std::vector<std::string>{"x", "x_dot", "theta", "theta_dot"}));
}

// The cartpole's equations solved by hand (Cramer's rule on the paper's 2x2 mass matrix):
//   x''     = (m l s w^2 + F - m g s c) / (M + m s^2)
//   theta'' = ((M + m) g s - c (m l s w^2 + F)) / (l (M + m s^2)).
Eigen::Vector4d cartpole_closed_form(const Eigen::Vector4d& s, double F, double M, double m,
                                     double l, double g) {
  const double sn = std::sin(s[2]), c = std::cos(s[2]), w = s[3];
  const double d = M + m * sn * sn;
  return {s[1], (m * l * sn * w * w + F - m * g * sn * c) / d, w,
          ((M + m) * g * sn - c * (m * l * sn * w * w + F)) / (l * d)};
}

TEST(CartPendulum, CartpoleTrajectoryMatchesATightlyIntegratedClosedForm) {
  CartPendulumParams p;
  p.cart_mass = 1.0;
  p.links = {Link{1.0, 2.0, 0.0}};
  p.initial_state = Eigen::Vector4d(0.1, 0.0, 0.5, -0.2);
  p.fall_angle.reset();
  CartPendulum plant(p);
  Eigen::Vector4d ref = p.initial_state;
  const double hr = 1e-5;
  std::vector<double> out(4), force(1);
  for (int k = 1; k <= 3000; ++k) {  // 3 s at 1 ms, force varying step to step
    force[0] = 1.5 * std::sin(0.002 * k);
    plant.advance(k * 1e-3, force);
    for (int r = 0; r < 100; ++r) {
      const Eigen::Vector4d k1 = cartpole_closed_form(ref, force[0], 1, 1, 2, 9.81);
      const Eigen::Vector4d k2 = cartpole_closed_form(ref + 0.5 * hr * k1, force[0], 1, 1, 2, 9.81);
      const Eigen::Vector4d k3 = cartpole_closed_form(ref + 0.5 * hr * k2, force[0], 1, 1, 2, 9.81);
      const Eigen::Vector4d k4 = cartpole_closed_form(ref + hr * k3, force[0], 1, 1, 2, 9.81);
      ref += hr / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
  }
  plant.output(3.0, {}, out);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(out[static_cast<std::size_t>(i)], ref[i], 1e-8) << i;
}

TEST(CartPendulum, OutputIsTheStateAtTheStartOfTheStep) {
  CartPendulumParams p = paper_system(1);
  CartPendulum plant(p);
  EXPECT_FALSE(plant.direct_feedthrough());
  EXPECT_EQ(plant.size_in(), 1u);
  EXPECT_EQ(plant.size_out(), 4u);
  std::vector<double> out(4), force{0.0};
  plant.output(0.001, {}, out);
  EXPECT_EQ(out[2], 0.2);
  plant.advance(0.001, force);
  plant.output(0.002, {}, out);
  EXPECT_GT(out[2], 0.2);  // the pole fell a little further
  auto fresh = plant.clone();
  fresh->output(0.001, {}, out);
  EXPECT_EQ(out[2], 0.2);
}

TEST(CartPendulum, SubstepsAndTheForceLimitChangeTheIntegration) {
  CartPendulumParams p = paper_system(1);
  p.force_limit = 2.0;
  CartPendulum limited(p);
  p.force_limit.reset();
  CartPendulum free(p), exact2(p);
  std::vector<double> big{50.0}, two{2.0};
  limited.advance(0.01, big);
  exact2.advance(0.01, two);
  std::vector<double> a(4), b(4);
  limited.output(0, {}, a);
  exact2.output(0, {}, b);
  EXPECT_EQ(a, b);  // clipped to 2 N
  p.substeps = 10;
  CartPendulum fine(p);
  fine.advance(0.05, two);
  free.advance(0.05, two);
  fine.output(0, {}, a);
  free.output(0, {}, b);
  EXPECT_NE(a, b);
  EXPECT_NEAR(a[2], b[2], 1e-6);
}

TEST(CartPendulum, LeavingTheRailOrFallingFailsWithTheCause) {
  CartPendulumParams p = paper_system(2);
  p.rail_limit = 0.01;
  CartPendulum rail(p);
  std::vector<double> push{100.0};
  double t = 0;
  try {
    for (int k = 0; k < 1000; ++k) rail.advance(t += 0.001, push);
    FAIL() << "no failure";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("left the rail"), std::string::npos) << e.what();
  }
  p = paper_system(2);
  p.fall_angle = 0.5;
  CartPendulum falls(p);
  std::vector<double> none{0.0};
  t = 0;
  try {
    for (int k = 0; k < 10000; ++k) falls.advance(t += 0.001, none);
    FAIL() << "no failure";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("fell"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("fall_angle 0.5"), std::string::npos) << e.what();
  }
  std::vector<double> nan{std::nan("")};
  EXPECT_THROW(CartPendulum(paper_system(1)).advance(0.001, nan), SimulationError);
}

TEST(CartPendulum, AdvanceAllocatesNothing) {
  CartPendulum plant(paper_system(3));
  std::vector<double> out(plant.size_out()), force{0.5};
  const long before = test::allocations();
  for (int k = 1; k <= 100; ++k) {
    plant.output(k * 1e-3, {}, out);
    plant.advance(k * 1e-3, force);
  }
  EXPECT_EQ(test::allocations(), before);
}

TEST(CartPendulum, NonPhysicalParametersAreRefusedByName) {
  const auto field_of = [](CartPendulumParams p) -> std::string {
    try {
      CartPendulum plant(std::move(p));
    } catch (const ValidationError& e) {
      return e.attr();
    }
    return "";
  };
  CartPendulumParams p = paper_system(2);
  p.links[1].mass = 0;
  EXPECT_EQ(field_of(p), "links[1].mass");
  p = paper_system(2);
  p.links[0].length = -1;
  EXPECT_EQ(field_of(p), "links[0].length");
  p = paper_system(2);
  p.initial_state = Eigen::VectorXd::Zero(4);
  EXPECT_EQ(field_of(p), "initial_state");
  p = paper_system(1);
  p.cart_mass = 0;
  EXPECT_EQ(field_of(p), "cart_mass");
  p.cart_mass = 1;
  p.links.clear();
  EXPECT_EQ(field_of(p), "links");
}

}  // namespace
}  // namespace nefsim::models
