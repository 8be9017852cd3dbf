// PID against hand-computed P, I and D terms, the derivative filter's closed form, anti-windup
// and a balanced cartpole angle.

#include <cmath>
#include <map>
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

std::unique_ptr<NodeModel> pid(const ParamValues& p) {
  return pid_node_type().make(p, resolver({}))->clone();
}

ParamValues pid_params(std::initializer_list<std::pair<const char*, double>> numbers) {
  ParamValues p("pid");
  for (const auto& [name, v] : numbers) p.set(name, v);
  return p;
}

// u for y[k] given at t[k], one output and advance per sample.
std::vector<double> run_pid(NodeModel& c, const std::vector<double>& t,
                            const std::vector<double>& y) {
  std::vector<double> u;
  for (std::size_t k = 0; k < t.size(); ++k) {
    double out = 0;
    c.output(t[k], {&y[k], 1}, {&out, 1});
    c.advance(t[k], {&y[k], 1});
    u.push_back(out);
  }
  return u;
}

void expect_near_all(const std::vector<double>& got, const std::vector<double>& want, double tol) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t k = 0; k < got.size(); ++k) EXPECT_NEAR(got[k], want[k], tol) << "sample " << k;
}

TEST(Pid, ProportionalIntegralAndDerivativeTermsMatchHandValues) {
  // e = 0.5 - y = -0.5, -2.5, -1.5 at t = 0.1, 0.2, 0.3 (h = 0.1 each, the first from t = 0).
  const std::vector<double> t{0.1, 0.2, 0.3}, y{1, 3, 2};
  // P: 2 e.
  expect_near_all(run_pid(*pid(pid_params({{"kp", 2}, {"setpoint", 0.5}})), t, y), {-1, -5, -3},
                  1e-12);
  // I: 0.5 sum(h e) including this step: 0.5 (-0.05), 0.5 (-0.3), 0.5 (-0.45).
  expect_near_all(run_pid(*pid(pid_params({{"ki", 0.5}, {"setpoint", 0.5}})), t, y),
                  {-0.025, -0.15, -0.225}, 1e-12);
  // D without filter: 0.1 (e_k - e_{k-1}) / h, and 0 at the first sample: 0, 0.1 (-20), 0.1 (10).
  expect_near_all(
      run_pid(*pid(pid_params({{"kd", 0.1}, {"setpoint", 0.5}, {"derivative_filter", 0}})), t, y),
      {0, -2, 1}, 1e-12);
  expect_near_all(
      run_pid(
          *pid(pid_params(
              {{"kp", 2}, {"ki", 0.5}, {"kd", 0.1}, {"setpoint", 0.5}, {"derivative_filter", 0}})),
          t, y),
      {-1.025, -7.15, -2.225}, 1e-12);
  // Uneven steps (h = 0.1, 0.2, 0.05): the integral weights each error by its own step.
  expect_near_all(run_pid(*pid(pid_params({{"ki", 1}, {"setpoint", 0.5}})), {0.1, 0.3, 0.35}, y),
                  {-0.05, -0.05 - 0.5, -0.55 - 0.075}, 1e-12);
}

TEST(Pid, DerivativeFilterFollowsItsClosedFormOnARamp) {
  // e = r t: tau D' + D = r from D = 0 at the first sample t0 gives D = r (1 - exp(-(t - t0) /
  // tau)), which the filter reproduces at every sample, here with uneven steps.
  const double r = 3, tau = 0.05;
  auto c = pid(pid_params({{"kd", 1}, {"derivative_filter", tau}}));
  std::vector<double> t, y;
  double time = 0;
  for (int k = 0; k < 200; ++k) {
    time += k % 2 ? 0.003 : 0.001;
    t.push_back(time);
    y.push_back(-r * time + 1);
  }
  const std::vector<double> u = run_pid(*c, t, y);
  for (std::size_t k = 0; k < t.size(); ++k)
    EXPECT_NEAR(u[k], r * (1 - std::exp(-(t[k] - t[0]) / tau)), 1e-12) << "sample " << k;
}

TEST(Pid, RateIndexUsesTheMeasuredRate) {
  ParamValues p = pid_params({{"kp", 2}, {"kd", 3}, {"derivative_filter", 0.5}});
  p.set("size_in", 3LL);
  p.set("index", 2LL);
  p.set("rate_index", 0LL);
  auto c = pid(p);
  EXPECT_EQ(c->size_in(), 3u);
  double time = 0;
  for (const auto& in : std::vector<std::vector<double>>{{0.5, 9, 1}, {-2, 7, 4}, {0.25, -3, -1}}) {
    time += 0.01;
    double u = 0;
    c->output(time, in, {&u, 1});
    c->advance(time, in);
    EXPECT_DOUBLE_EQ(u, 2 * (0 - in[2]) + 3 * -in[0]);  // no differencing of y, no filter
  }
}

TEST(Pid, OutputLimitStopsTheIntegratorWindingUp) {
  // e = 2 for 10 s with u = e + I clipped at 3: the integrator holds once u saturates, at
  // I <= 1, instead of reaching 2 * 10 = 20. A step with e = 0 reads I out: u = ki I.
  const double dt = 0.01;
  auto limited = pid(pid_params({{"kp", 1}, {"ki", 1}, {"setpoint", 2}, {"output_limit", 3}}));
  auto unlimited = pid(pid_params({{"kp", 1}, {"ki", 1}, {"setpoint", 2}}));
  std::vector<double> t, y;
  for (int k = 0; k < 1000; ++k) {
    t.push_back((k + 1) * dt);
    y.push_back(0);
  }
  for (const double u : run_pid(*limited, t, y)) EXPECT_LE(u, 3.0);
  run_pid(*unlimited, t, y);
  const double probe_t = 1001 * dt;
  const double held = run_pid(*limited, {probe_t}, {2})[0];
  EXPECT_GE(held, 1 - 2 * dt - 1e-9);
  EXPECT_LE(held, 1 + 1e-9);
  EXPECT_NEAR(run_pid(*unlimited, {probe_t}, {2})[0], 20, 1e-9);
  // Leaving saturation integrates again at once: e = -1 lowers I by dt.
  EXPECT_NEAR(run_pid(*limited, {probe_t + dt}, {3})[0], -1 + held - dt, 1e-9);
}

TEST(Pid, IntegralLimitClampsTheIntegralTerm) {
  const double dt = 0.01;
  auto c = pid(pid_params({{"ki", 2}, {"setpoint", 1}, {"integral_limit", 0.5}}));
  std::vector<double> t, y;
  for (int k = 0; k < 100; ++k) {
    t.push_back((k + 1) * dt);
    y.push_back(0);
  }
  EXPECT_NEAR(run_pid(*c, t, y).back(), 0.5, 1e-12);  // unclamped, 2 * 1 * 1 s = 2
  EXPECT_NEAR(run_pid(*c, {1.01}, {2})[0], 2 * (0.25 - dt), 1e-12);
}

TEST(Pid, CloneRestartsFromTheInitialState) {
  auto c = pid(pid_params({{"kp", 1}, {"ki", 4}, {"kd", 0.5}, {"setpoint", 1}}));
  const std::vector<double> t{0.01, 0.02, 0.03}, y{0.2, 0.7, -0.4};
  const std::vector<double> first = run_pid(*c, t, y);
  auto fresh = c->clone();
  EXPECT_EQ(run_pid(*fresh, t, y), first);
  // the original kept its integral and last error
  EXPECT_NE(run_pid(*c, {0.04}, {0.2})[0], first[0]);
}

TEST(Pid, StepsAllocateNothing) {
  ParamValues p =
      pid_params({{"kp", 1}, {"ki", 4}, {"kd", 0.5}, {"integral_limit", 2}, {"output_limit", 3}});
  p.set("size_in", 4LL);
  p.set("index", 2LL);
  auto c = pid(p);
  std::vector<double> in{0.1, 0.2, 0.3, 0.4}, out(1);
  const long before = nefsim::test::allocations();
  for (int k = 0; k < 100; ++k) {
    in[2] = std::sin(0.1 * k);
    c->output(0.001 * (k + 1), in, out);
    c->advance(0.001 * (k + 1), in);
  }
  EXPECT_EQ(nefsim::test::allocations(), before);
}

TEST(Pid, BalancesTheCartpoleAngleWithTheLqrSignConvention) {
  // theta > 0 needs F > 0, so with e = -theta the gains on theta and theta_dot are negative, as
  // the LQR gains are; PD on theta alone then keeps the pole up (the cart drifts).
  const LqrDesign lqr = design_lqr(cartpole(), MatrixXd::Identity(4, 4), MatrixXd::Identity(1, 1));
  EXPECT_LT(lqr.K(0, 2), 0);
  EXPECT_LT(lqr.K(0, 3), 0);
  ParamValues p = pid_params({{"kp", -40}, {"kd", -10}});
  p.set("size_in", 4LL);
  p.set("index", 2LL);
  p.set("rate_index", 3LL);
  auto c = pid(p);
  auto plant = cartpole_plant(vec({0, 0, 0.1, 0}))->clone();
  std::vector<double> x;
  close_loop(*plant, *c, 1e-3, 5000,
             [&](int k, const std::vector<double>& xk, const std::vector<double>& u) {
               if (k == 0) {
                 EXPECT_GT(u[0], 0);
               }
               x = xk;
             });
  EXPECT_LT(std::abs(x[2]), 1e-4);
  EXPECT_LT(std::abs(x[3]), 1e-3);
}

TEST(Pid, FactoryRejectsBadParametersNamingThem) {
  const NodeModelType type = pid_node_type();
  const NodeResolver none = resolver({});
  const auto with = [](const char* name, ParamValue v) {
    ParamValues p("pid");
    p.set("size_in", 2LL);
    p.set(name, std::move(v));
    return p;
  };
  EXPECT_EQ(invalid_attr(type, with("index", 2LL), none), "index");
  EXPECT_EQ(invalid_attr(type, with("index", -1LL), none), "index");
  EXPECT_EQ(invalid_attr(type, with("rate_index", 5LL), none), "rate_index");
  EXPECT_EQ(invalid_attr(type, with("rate_index", 0LL), none), "rate_index");  // the same as index
  EXPECT_EQ(invalid_attr(type, with("derivative_filter", -0.1), none), "derivative_filter");
  EXPECT_EQ(invalid_attr(type, with("integral_limit", 0.0), none), "integral_limit");
  EXPECT_EQ(invalid_attr(type, with("output_limit", -1.0), none), "output_limit");
  EXPECT_EQ(invalid_attr(type, with("kp", std::string("big")), none), "kp");
  ParamValues empty("pid");
  empty.set("size_in", 0LL);
  EXPECT_EQ(invalid_attr(type, empty, none), "size_in");
}

}  // namespace
}  // namespace nefsim::models
