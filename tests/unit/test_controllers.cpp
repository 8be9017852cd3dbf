// PID, sliding-mode control and MPC against independently derived numbers: hand-computed PID
// terms and the derivative filter's closed form; the double integrator's optimal sliding surface,
// the sliding motion's cost and the reaching law's closed form; an MPC QP condensed here from a
// cost rollout (not from the controller's matrices), its KKT conditions and closed loops on the
// linearized cartpole.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "../../models/src/box_qp.hpp"
#include "allocation_counter.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/models/controllers.hpp"
#include "nefsim/models/lqr.hpp"
#include "nefsim/models/plant.hpp"

namespace nefsim::models {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

VectorXd vec(std::initializer_list<double> v) {
  VectorXd x(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (const double e : v) x[i++] = e;
  return x;
}

MatrixXd diag(std::initializer_list<double> v) { return vec(v).asDiagonal(); }

// x' = A x + B u by RK4 with the input held over each step, the step inferred from t.
class LinearPlant final : public Plant {
 public:
  LinearPlant(MatrixXd A, MatrixXd B, VectorXd x0) : A_(std::move(A)), B_(std::move(B)), x0_(std::move(x0)), x_(x0_) {}
  std::size_t size_in() const override { return static_cast<std::size_t>(B_.cols()); }
  std::size_t size_out() const override { return static_cast<std::size_t>(A_.rows()); }
  void output(double, std::span<const double>, std::span<double> out) override {
    std::copy(x_.data(), x_.data() + x_.size(), out.begin());
  }
  void advance(double t, std::span<const double> in) override {
    const VectorXd Bu = B_ * Eigen::Map<const VectorXd>(in.data(), B_.cols());
    const double h = t - t_;
    const VectorXd k1 = A_ * x_ + Bu, k2 = A_ * (x_ + h / 2 * k1) + Bu, k3 = A_ * (x_ + h / 2 * k2) + Bu,
                   k4 = A_ * (x_ + h * k3) + Bu;
    x_ += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    t_ = t;
  }
  std::unique_ptr<NodeModel> clone() const override { return std::make_unique<LinearPlant>(A_, B_, x0_); }
  std::string describe() const override { return "linear_plant"; }
  LinearModel linearize() const override { return {A_, B_, {}}; }

 private:
  MatrixXd A_, B_;
  VectorXd x0_, x_;
  double t_ = 0;
};

// The cartpole linearized upright with M = 1, m = 1, l = 2, g = 9.81:
//   x'' = (F - m g theta) / M,  theta'' = ((M + m) g theta - F) / (M l).
LinearModel cartpole() {
  const double M = 1, m = 1, l = 2, g = 9.81;
  MatrixXd A = MatrixXd::Zero(4, 4);
  A(0, 1) = 1;
  A(1, 2) = -m * g / M;
  A(2, 3) = 1;
  A(3, 2) = (M + m) * g / (M * l);
  MatrixXd B(4, 1);
  B << 0, 1 / M, 0, -1 / (M * l);
  return {A, B, {"x", "x_dot", "theta", "theta_dot"}};
}

std::shared_ptr<LinearPlant> cartpole_plant(VectorXd x0 = VectorXd::Zero(4)) {
  const LinearModel c = cartpole();
  return std::make_shared<LinearPlant>(c.A, c.B, std::move(x0));
}

// Resolves names like the model-file loader: an unknown name fails at the parameter.
NodeResolver resolver(std::map<std::string, NodeModelPtr> nodes) {
  return [nodes](const std::string& name, const ParamValues& from, const std::string& param) -> NodeModelPtr {
    const auto it = nodes.find(name);
    if (it == nodes.end()) from.fail(param, "no node named '" + name + "'");
    return it->second;
  };
}

NodeResolver cartpole_resolver(VectorXd x0 = VectorXd::Zero(4)) {
  return resolver({{"cart", cartpole_plant(std::move(x0))}, {"relay", passthrough_node(4)}});
}

// The attribute of the ValidationError that making the node throws.
std::string invalid_attr(const NodeModelType& type, const ParamValues& p, const NodeResolver& r) {
  try {
    type.make(p, r);
  } catch (const ValidationError& e) {
    return e.attr();
  }
  ADD_FAILURE() << "no ValidationError";
  return {};
}

// Plant and controller in closed loop, in the reference simulator's order; each(k, x, u) sees
// the state at the start of step k (time k dt) and the control applied over the step.
template <class Each>
void close_loop(NodeModel& plant, NodeModel& controller, double dt, int steps, Each&& each) {
  std::vector<double> x(plant.size_out()), u(controller.size_out());
  for (int k = 0; k < steps; ++k) {
    const double t = (k + 1) * dt;
    plant.output(t, {}, x);
    controller.output(t, x, u);
    controller.advance(t, x);
    plant.advance(t, u);
    each(k, x, u);
  }
}

// ---------------------------------------------------------------- PID

std::unique_ptr<NodeModel> pid(ParamValues p) { return pid_node_type().make(p, resolver({})).model->clone(); }

ParamValues pid_params(std::initializer_list<std::pair<const char*, double>> numbers) {
  ParamValues p("pid");
  for (const auto& [name, v] : numbers) p.set(name, v);
  return p;
}

// u for y[k] given at t[k], one output and advance per sample.
std::vector<double> run_pid(NodeModel& c, const std::vector<double>& t, const std::vector<double>& y) {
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
  expect_near_all(run_pid(*pid(pid_params({{"kp", 2}, {"setpoint", 0.5}})), t, y), {-1, -5, -3}, 1e-12);
  // I: 0.5 sum(h e) including this step: 0.5 (-0.05), 0.5 (-0.3), 0.5 (-0.45).
  expect_near_all(run_pid(*pid(pid_params({{"ki", 0.5}, {"setpoint", 0.5}})), t, y), {-0.025, -0.15, -0.225}, 1e-12);
  // D without filter: 0.1 (e_k - e_{k-1}) / h, and 0 at the first sample: 0, 0.1 (-20), 0.1 (10).
  expect_near_all(run_pid(*pid(pid_params({{"kd", 0.1}, {"setpoint", 0.5}, {"derivative_filter", 0}})), t, y),
                  {0, -2, 1}, 1e-12);
  expect_near_all(
      run_pid(*pid(pid_params({{"kp", 2}, {"ki", 0.5}, {"kd", 0.1}, {"setpoint", 0.5}, {"derivative_filter", 0}})), t, y),
      {-1.025, -7.15, -2.225}, 1e-12);
  // Uneven steps (h = 0.1, 0.2, 0.05): the integral weights each error by its own step.
  expect_near_all(run_pid(*pid(pid_params({{"ki", 1}, {"setpoint", 0.5}})), {0.1, 0.3, 0.35}, y),
                  {-0.05, -0.05 - 0.5, -0.55 - 0.075}, 1e-12);
}

TEST(Pid, DerivativeFilterFollowsItsClosedFormOnARamp) {
  // e = r t: tau D' + D = r from D = 0 at the first sample t0 gives D = r (1 - exp(-(t - t0) / tau)),
  // which the filter reproduces at every sample, here with uneven steps.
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
  EXPECT_NE(run_pid(*c, {0.04}, {0.2})[0], first[0]);  // the original kept its integral and last error
}

TEST(Pid, StepsAllocateNothing) {
  ParamValues p = pid_params({{"kp", 1}, {"ki", 4}, {"kd", 0.5}, {"integral_limit", 2}, {"output_limit", 3}});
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
  close_loop(*plant, *c, 1e-3, 5000, [&](int k, const std::vector<double>& xk, const std::vector<double>& u) {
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

// ---------------------------------------------------------------- sliding mode

MadeNode sliding_mode(const NodeResolver& r, std::initializer_list<std::pair<const char*, double>> numbers,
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
  const MatrixXd Aeq = (MatrixXd::Identity(model.states(), model.states()) - model.B * C / (C * model.B)(0, 0)) * model.A;
  const MatrixXd N = Eigen::FullPivLU<MatrixXd>(C).kernel().householderQr().householderQ() *
                     MatrixXd::Identity(model.states(), model.states() - 1);
  return {N, N.transpose() * Aeq * N};
}

// Integral of x'Qx along the sliding motion from the surface point above z1 = w (the part of x
// orthogonal to B, in the basis Nb): x0 = Nb w + beta B with beta putting x0 on C x = 0.
double sliding_cost(const LinearModel& model, const Eigen::RowVectorXd& C, const MatrixXd& Q, const MatrixXd& Nb,
                    const VectorXd& w) {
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
  const NodeResolver r = resolver({{"cart", std::make_shared<LinearPlant>(A, B, VectorXd::Zero(2))}});
  const MadeNode made = sliding_mode(r, {}, diag({4, 1}));
  ASSERT_TRUE(made.gains);
  const MatrixXd C = *made.gains;
  ASSERT_EQ(C.rows(), 1);
  ASSERT_EQ(C.cols(), 2);
  EXPECT_NEAR(C(0, 0), 2, 1e-9);
  EXPECT_NEAR(C(0, 1), 1, 1e-12);
  EXPECT_EQ(made.model->size_in(), 2u);
  EXPECT_EQ(made.model->size_out(), 1u);
  EXPECT_TRUE(made.model->direct_feedthrough());
}

TEST(SlidingMode, ReducedDynamicsAreStable) {
  const MadeNode made = sliding_mode(cartpole_resolver(), {});
  const Eigen::RowVectorXd C = made.gains->row(0);
  EXPECT_NEAR((C * cartpole().B)(0, 0), cartpole().B.norm(), 1e-12);  // the scale of s
  const SlidingMotion s = sliding_motion(cartpole(), C);
  EXPECT_NEAR((s.N.transpose() * s.N - MatrixXd::Identity(3, 3)).norm(), 0, 1e-12);
  EXPECT_NEAR((C * s.N).norm(), 0, 1e-12);
  const Eigen::VectorXcd poles = s.Ar.eigenvalues();
  for (Eigen::Index i = 0; i < poles.size(); ++i) EXPECT_LT(poles[i].real(), -0.1) << poles.transpose();
}

TEST(SlidingMode, SurfaceMinimizesTheSlidingMotionsCost) {
  // Utkin-Young: the surface minimizes the integral of x'Qx along the sliding motion for every
  // start, here with weights that couple the coordinates across B; other surfaces cost more.
  const MatrixXd Q = diag({1, 2, 10, 3});
  const LinearModel model = cartpole();
  const Eigen::RowVectorXd C = sliding_mode(cartpole_resolver(), {}, Q).gains->row(0);
  const MatrixXd Nb = Eigen::FullPivLU<MatrixXd>(model.B.transpose()).kernel().householderQr().householderQ() *
                      MatrixXd::Identity(4, 3);
  // Small steps both ways along each axis and some random directions: at the optimum the cost's
  // slope is zero, so each costs more (by about the squared step, 1e-6 relative).
  std::vector<Eigen::RowVectorXd> directions;
  for (Eigen::Index i = 0; i < 4; ++i)
    for (const double sign : {-1.0, 1.0}) directions.push_back(sign * Eigen::RowVectorXd::Unit(4, i));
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
  const MadeNode made = sliding_mode(cartpole_resolver(), {{"eta", eta}, {"boundary_layer", phi}});
  const VectorXd C = made.gains->row(0).transpose();
  const VectorXd x0 = vec({0.1, 0, 0.3, 0});
  const double s0 = C.dot(x0);
  ASSERT_GT(std::abs(s0), 4 * phi) << "the start must lie well outside the boundary layer";
  const double sign = s0 > 0 ? 1 : -1, t1 = (std::abs(s0) - phi) / eta;
  const auto closed_form = [&](double t) {
    return t < t1 ? s0 - sign * eta * t : sign * phi * std::exp(-eta * (t - t1) / phi);
  };
  auto controller = made.model->clone();
  auto plant = cartpole_plant(x0)->clone();
  double worst = 0;
  VectorXd x;
  close_loop(*plant, *controller, dt, 100000, [&](int k, const std::vector<double>& xk, const std::vector<double>&) {
    x = Eigen::Map<const VectorXd>(xk.data(), 4);
    const double t = k * dt;
    if (t < t1 + 10 * phi / eta) worst = std::max(worst, std::abs(C.dot(x) - closed_form(t)));
  });
  EXPECT_LT(worst, 2 * eta * dt);  // one step of rate eta, where the step straddles |s| = phi
  EXPECT_LT(x.lpNorm<Eigen::Infinity>(), 1e-3) << x.transpose();  // after 10 s
}

TEST(SlidingMode, ForceLimitClipsTheControl) {
  const MadeNode made = sliding_mode(cartpole_resolver(), {{"force_limit", 0.5}});
  auto c = made.model->clone();
  std::vector<double> x{0, 0, 0.5, 0}, u(1);
  c->output(0.001, x, u);
  EXPECT_DOUBLE_EQ(std::abs(u[0]), 0.5);
  EXPECT_NE(c->describe().find("force_limit=0.5"), std::string::npos) << c->describe();
}

TEST(SlidingMode, OutputAllocatesNothing) {
  auto c = sliding_mode(cartpole_resolver(), {}).model->clone();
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
  const NodeResolver r = resolver({{"cart", cartpole_plant()},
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

// ---------------------------------------------------------------- MPC

// Zero-order hold by the exponential series, independently of the controller's augmented
// matrix exponential: Ad = sum (A h)^k / k!, Bd = sum A^k h^(k+1) / (k+1)! B.
void zoh_by_series(const MatrixXd& A, const MatrixXd& B, double h, MatrixXd& Ad, MatrixXd& Bd) {
  const Eigen::Index n = A.rows();
  Ad = MatrixXd::Identity(n, n);
  MatrixXd term = MatrixXd::Identity(n, n), integral = h * MatrixXd::Identity(n, n);
  for (int k = 1; k < 40; ++k) {
    term = (term * A * h / k).eval();  // (A h)^k / k!
    Ad += term;
    integral += term * h / (k + 1);    // A^k h^(k+1) / (k+1)!
  }
  Bd = integral * B;
}

// The MPC's QP, built from the cost it minimizes: J(U, x0) = sum_{k<N} h (x'Qx + u'Ru) + x_N'P x_N
// is 1/2 U'HU + x0'F'U + x0'G x0, so H and F follow from J at unit vectors (exact for a quadratic).
struct Condensed {
  MatrixXd H, F;
};
Condensed condensed_from_rollouts(const LinearModel& model, const MatrixXd& Q, const MatrixXd& R, int N, double h) {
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
  const auto e = [](Eigen::Index size, Eigen::Index i) { return VectorXd(VectorXd::Unit(size, i)); };
  const VectorXd U0 = VectorXd::Zero(nU), X0 = VectorXd::Zero(n);
  Condensed c{MatrixXd(nU, nU), MatrixXd(nU, n)};
  for (Eigen::Index i = 0; i < nU; ++i) {
    for (Eigen::Index j = 0; j < nU; ++j) c.H(i, j) = J(e(nU, i) + e(nU, j), X0) - J(e(nU, i), X0) - J(e(nU, j), X0);
    for (Eigen::Index j = 0; j < n; ++j) c.F(i, j) = J(e(nU, i), e(n, j)) - J(e(nU, i), X0) - J(U0, e(n, j));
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

MadeNode mpc(const ParamValues& p) { return mpc_node_type().make(p, cartpole_resolver()); }

double first_move(NodeModel& c, const VectorXd& x0, double t) {
  double u = 0;
  c.output(t, {x0.data(), static_cast<std::size_t>(x0.size())}, {&u, 1});
  return u;
}

// KKT of min 1/2 U'HU + g'U on lo <= U <= hi: the gradient is zero on free variables and pushes
// into the bound at active ones.
void expect_kkt(const MatrixXd& H, const VectorXd& g, const VectorXd& U, double lo, double hi, double tol) {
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
    const MadeNode made = mpc(p);
    auto c = made.model->clone();
    EXPECT_NEAR(first_move(*c, x0, 0.01), U[0], 1e-9 * std::abs(U[0]));
    ASSERT_TRUE(made.gains);  // the unconstrained first-move gain: u0 = -K x0
    EXPECT_NEAR(-(*made.gains * x0)(0), U[0], 1e-9 * std::abs(U[0]));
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
  auto c = mpc(mpc_params({{"force_limit", limit}, {"sample_time", h}})).model->clone();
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
  const NodeResolver r = resolver({{"both", std::make_shared<LinearPlant>(A, B, VectorXd::Zero(4))},
                                   {"one", std::make_shared<LinearPlant>(A1, B1, VectorXd::Zero(2))}});
  const auto make = [&](const std::string& plant, const MatrixXd& Q, const MatrixXd& R) {
    ParamValues p("mpc");
    p.set("plant", plant);
    p.set("Q", Q);
    p.set("R", R);
    p.set("force_limit", 1.0);
    return mpc_node_type().make(p, r).model->clone();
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
  auto c = mpc(mpc_params({{"force_limit", limit}})).model->clone();
  auto plant = cartpole_plant(vec({0, 0, 0.2, 0}))->clone();
  double peak = 0;
  std::vector<double> x;
  close_loop(*plant, *c, dt, 10000, [&](int, const std::vector<double>& xk, const std::vector<double>& u) {
    peak = std::max(peak, std::abs(u[0]));
    x = xk;
  });
  EXPECT_LE(peak, limit);
  EXPECT_EQ(peak, limit) << "the bound should be active at the start";
  EXPECT_LT(std::abs(x[0]), 1e-2);
  EXPECT_LT(std::abs(x[2]), 1e-3);
}

TEST(Mpc, HoldsItsInputBetweenSamples) {
  auto c = mpc(mpc_params({{"sample_time", 0.005}})).model->clone();
  auto plant = cartpole_plant(vec({0, 0, 0.1, 0}))->clone();
  std::vector<double> u;
  close_loop(*plant, *c, 0.001, 20, [&](int, const std::vector<double>&, const std::vector<double>& uk) { u.push_back(uk[0]); });
  for (int k = 0; k < 20; ++k) {
    if (k % 5) {
      EXPECT_EQ(u[k], u[k - 1]) << "k = " << k;
    } else if (k) {
      EXPECT_NE(u[k], u[k - 1]) << "k = " << k;
    }
  }
}

TEST(Mpc, ReplanWithHorizon20AllocatesNothing) {
  auto c = mpc(mpc_params({{"horizon", 20LL}, {"force_limit", 5.0}})).model->clone();
  auto plant = cartpole_plant(vec({0, 0, 0.2, 0}))->clone();
  close_loop(*plant, *c, 0.01, 5, [](int, const std::vector<double>&, const std::vector<double>&) {});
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
  auto odd = mpc(mpc_params({{"sample_time", 0.015}})).model->clone();
  EXPECT_THROW(first_move(*odd, x0, 0.01), SimulationError);
  auto shorter = mpc(mpc_params({{"sample_time", 0.005}})).model->clone();
  EXPECT_THROW(first_move(*shorter, x0, 0.01), SimulationError);
  auto three = mpc(mpc_params({{"sample_time", 0.03}})).model->clone();  // 0.03 / 0.01 is 2.9999999999999996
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
