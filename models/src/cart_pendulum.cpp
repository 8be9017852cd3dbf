// The n-link pendulum on a cart. Generalized coordinates q = (x, theta_1..theta_n); bob i at
//   X_i = x + sum_{j<=i} l_j sin(theta_j),  Y_i = sum_{j<=i} l_j cos(theta_j).
// With mu_j = sum_{i>=j} m_i (the mass carried by link j), the Lagrangian L = T - V gives
//   T = 1/2 q'^T M(q) q',  V = g sum_j mu_j l_j cos(theta_j),
//   M_00 = M_cart + mu_1,  M_0j = mu_j l_j cos(theta_j),  M_jk = mu_max(j,k) l_j l_k cos(theta_j -
//   theta_k),
// and the equations of motion M(q) q'' = r(q, q', F) with
//   r_0 = F + sum_j mu_j l_j sin(theta_j) theta_j'^2 - b_cart x'
//   r_j = -sum_k mu_max(j,k) l_j l_k sin(theta_j - theta_k) theta_k'^2 + mu_j g l_j sin(theta_j) +
//   d_j,
// where d_j = -dR/dtheta_j' comes from Rayleigh's dissipation R = 1/2 sum_j b_j (theta_j' -
// theta_{j-1}')^2 (theta_0' = 0: the first joint turns against the cart). These are the paper's
// rows multiplied by l_j, which makes M symmetric positive definite, so a Cholesky solves it.

#include "nefsim/models/cart_pendulum.hpp"

#include <algorithm>
#include <cmath>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"
#include "small_cholesky.hpp"

namespace nefsim::models {
namespace {

void require(bool ok, const std::string& field, const std::string& message) {
  if (!ok) throw ValidationError("cart_pendulum", field, message);
}

}  // namespace

void CartPendulumParams::validate() const {
  require(std::isfinite(cart_mass) && cart_mass > 0, "cart_mass",
          "must be > 0 kg (got " + format_number(cart_mass) + ")");
  require(std::isfinite(cart_damping) && cart_damping >= 0, "cart_damping",
          "must be >= 0 (got " + format_number(cart_damping) + ")");
  require(std::isfinite(gravity) && gravity >= 0, "gravity",
          "must be >= 0 m/s^2 (got " + format_number(gravity) + ")");
  require(!links.empty(), "links", "needs at least one link");
  for (std::size_t i = 0; i < links.size(); ++i) {
    const std::string at = "links[" + std::to_string(i) + "].";
    const Link& l = links[i];
    require(std::isfinite(l.mass) && l.mass > 0, at + "mass",
            "must be > 0 kg (got " + format_number(l.mass) + ")");
    require(std::isfinite(l.length) && l.length > 0, at + "length",
            "must be > 0 m (got " + format_number(l.length) + ")");
    require(std::isfinite(l.damping) && l.damping >= 0, at + "damping",
            "must be >= 0 (got " + format_number(l.damping) + ")");
  }
  if (initial_state.size() != 0) {
    require(static_cast<std::size_t>(initial_state.size()) == state_size(), "initial_state",
            "needs " + std::to_string(state_size()) +
                " values [x, x_dot, theta1, theta1_dot, ...] for " + std::to_string(links.size()) +
                " link(s), got " + std::to_string(initial_state.size()));
    require(initial_state.allFinite(), "initial_state", "must be finite");
  }
  require(substeps >= 1 && substeps <= 100000, "substeps",
          "must be in 1..100000 (got " + std::to_string(substeps) + ")");
  require(!force_limit || *force_limit > 0, "force_limit", "must be > 0 N");
  require(!rail_limit || *rail_limit > 0, "rail_limit", "must be > 0 m");
  require(!fall_angle || *fall_angle > 0, "fall_angle", "must be > 0 rad");
}

CartPendulumDynamics::CartPendulumDynamics(CartPendulumParams p) : p_(std::move(p)) {
  p_.validate();
  const std::size_t n = p_.links.size(), N = n + 1;
  links_ = n;
  cart_mass_ = p_.cart_mass;
  cart_damping_ = p_.cart_damping;
  gravity_ = p_.gravity;
  mu_.assign(n, 0.0);
  for (std::size_t j = n; j-- > 0;) mu_[j] = p_.links[j].mass + (j + 1 < n ? mu_[j + 1] : 0.0);
  for (const Link& l : p_.links) {
    length_.push_back(l.length);
    damping_.push_back(l.damping);
  }
  // The paper's systems (1 to 4 links) get kernels with the size fixed at compile time.
  switch (n) {
    case 1: kernel_ = &CartPendulumDynamics::derivative_n<1>; break;
    case 2: kernel_ = &CartPendulumDynamics::derivative_n<2>; break;
    case 3: kernel_ = &CartPendulumDynamics::derivative_n<3>; break;
    case 4: kernel_ = &CartPendulumDynamics::derivative_n<4>; break;
    default: kernel_ = &CartPendulumDynamics::derivative_n<0>; break;
  }
  mass_.assign(N * N, 0.0);
  rhs_.assign(N, 0.0);
  sin_.assign(n, 0.0);
  cos_.assign(n, 0.0);
  const auto S = static_cast<Eigen::Index>(p_.state_size());
  for (Eigen::VectorXd* k : {&k1_, &k2_, &k3_, &k4_, &tmp_}) k->setZero(S);
}

template <std::size_t NL>
void CartPendulumDynamics::derivative_n(const double* s, double force, double* ds) {
  const std::size_t n = NL ? NL : links_, N = n + 1;
  const double* mu = mu_.data();
  const double* len = length_.data();
  const double* damp = damping_.data();
  double* M = mass_.data();
  double* r = rhs_.data();
  double* sn = sin_.data();
  double* cs = cos_.data();
  for (std::size_t j = 0; j < n; ++j)
    ::sincos(s[2 * (j + 1)], &sn[j], &cs[j]);  // glibc: one call for both
  M[0] = cart_mass_ + mu[0];
  double r0 = force - cart_damping_ * s[1];
  for (std::size_t j = 0; j < n; ++j) {
    const double lj = len[j], wj = s[2 * (j + 1) + 1];
    M[j + 1] = M[(j + 1) * N] = mu[j] * lj * cs[j];
    r0 += mu[j] * lj * sn[j] * wj * wj;
    double rj = mu[j] * gravity_ * lj * sn[j];
    for (std::size_t k = 0; k < n; ++k) {
      // cos and sin of theta_j - theta_k by the angle-difference identities: no more trig.
      const double c = cs[j] * cs[k] + sn[j] * sn[k];
      const double sjk = sn[j] * cs[k] - cs[j] * sn[k];
      const double a = mu[std::max(j, k)] * lj * len[k];
      M[(j + 1) * N + k + 1] = a * c;
      const double wk = s[2 * (k + 1) + 1];
      rj -= a * sjk * wk * wk;
    }
    // Joint j turns at wj - w_{j-1}; joint j+1 pushes back on link j at w_{j+1} - wj.
    const double w_prev = j > 0 ? s[2 * j + 1] : 0.0;
    rj -= damp[j] * (wj - w_prev);
    if (j + 1 < n) rj += damp[j + 1] * (s[2 * (j + 2) + 1] - wj);
    r[j + 1] = rj;
  }
  r[0] = r0;
  // M is positive definite for positive masses and lengths (validated), so the solve succeeds.
  detail::cholesky_solve<NL ? NL + 1 : 0>(M, r, N);
  for (std::size_t i = 0; i < N; ++i) {
    ds[2 * i] = s[2 * i + 1];
    ds[2 * i + 1] = r[i];
  }
}

void CartPendulumDynamics::derivative(const Eigen::VectorXd& state, double force,
                                      Eigen::VectorXd& ds) {
  (this->*kernel_)(state.data(), force, ds.data());
}

void CartPendulumDynamics::rk4_step(Eigen::VectorXd& s, double force, double h) {
  derivative(s, force, k1_);
  tmp_ = s + (0.5 * h) * k1_;
  derivative(tmp_, force, k2_);
  tmp_ = s + (0.5 * h) * k2_;
  derivative(tmp_, force, k3_);
  tmp_ = s + h * k3_;
  derivative(tmp_, force, k4_);
  s += (h / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
}

double CartPendulumDynamics::energy(const Eigen::VectorXd& s) const {
  // Recomputed here rather than through mass_matrix(), so that energy() stays const and is an
  // independent reading of the same Lagrangian for the tests.
  const std::size_t n = p_.links.size();
  double vx = s[1], vy = 0.0, py = 0.0;
  double kinetic = 0.5 * p_.cart_mass * s[1] * s[1], potential = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double th = s[static_cast<Eigen::Index>(2 * (i + 1))],
                 w = s[static_cast<Eigen::Index>(2 * (i + 1) + 1)];
    const double l = p_.links[i].length;
    vx += l * std::cos(th) * w;
    vy -= l * std::sin(th) * w;
    py += l * std::cos(th);
    kinetic += 0.5 * p_.links[i].mass * (vx * vx + vy * vy);
    potential += p_.links[i].mass * p_.gravity * py;
  }
  return kinetic + potential;
}

double CartPendulumDynamics::dissipation(const Eigen::VectorXd& s) const {
  double power = p_.cart_damping * s[1] * s[1];
  for (std::size_t j = 0; j < p_.links.size(); ++j) {
    const double rel = s[static_cast<Eigen::Index>(2 * (j + 1) + 1)] -
                       (j > 0 ? s[static_cast<Eigen::Index>(2 * j + 1)] : 0.0);
    power += p_.links[j].damping * rel * rel;
  }
  return power;
}

LinearModel CartPendulumDynamics::linearize() const {
  // About q = 0, q' = 0, F = 0: the velocity-squared terms vanish to first order, sin(theta) ~
  // theta and cos ~ 1, so M(0) q'' = G q + D q' + e_0 F with G the gravity stiffness diag(0, mu_j g
  // l_j) and D the damping matrix of the r above.
  const std::size_t n = p_.links.size();
  const auto N = static_cast<Eigen::Index>(n + 1);
  Eigen::MatrixXd M0(N, N), G = Eigen::MatrixXd::Zero(N, N), D = Eigen::MatrixXd::Zero(N, N);
  M0(0, 0) = p_.cart_mass + mu_[0];
  for (std::size_t j = 0; j < n; ++j) {
    const auto J = static_cast<Eigen::Index>(j + 1);
    M0(0, J) = M0(J, 0) = mu_[j] * p_.links[j].length;
    for (std::size_t k = 0; k < n; ++k)
      M0(J, static_cast<Eigen::Index>(k + 1)) =
          mu_[std::max(j, k)] * p_.links[j].length * p_.links[k].length;
    G(J, J) = mu_[j] * p_.gravity * p_.links[j].length;
    D(J, J) -= p_.links[j].damping;
    if (j > 0) D(J, J - 1) += p_.links[j].damping;
    if (j + 1 < n) {
      D(J, J) -= p_.links[j + 1].damping;
      D(J, J + 1) += p_.links[j + 1].damping;
    }
  }
  D(0, 0) = -p_.cart_damping;
  const Eigen::LLT<Eigen::MatrixXd> llt(M0);
  const Eigen::MatrixXd Ginv = llt.solve(G), Dinv = llt.solve(D);
  const Eigen::VectorXd Binv = llt.solve(Eigen::VectorXd::Unit(N, 0));
  LinearModel m;
  m.A = Eigen::MatrixXd::Zero(2 * N, 2 * N);
  m.B = Eigen::MatrixXd::Zero(2 * N, 1);
  for (Eigen::Index i = 0; i < N; ++i) {
    m.A(2 * i, 2 * i + 1) = 1.0;
    for (Eigen::Index j = 0; j < N; ++j) {
      m.A(2 * i + 1, 2 * j) = Ginv(i, j);
      m.A(2 * i + 1, 2 * j + 1) = Dinv(i, j);
    }
    m.B(2 * i + 1, 0) = Binv(i);
  }
  m.state_names = {"x", "x_dot"};
  for (std::size_t j = 1; j <= n; ++j) {
    const std::string theta = n == 1 ? "theta" : "theta" + std::to_string(j);
    m.state_names.push_back(theta);
    m.state_names.push_back(theta + "_dot");
  }
  return m;
}

CartPendulum::CartPendulum(CartPendulumParams p)
    : dynamics_(std::move(p)),
      state_(
          dynamics_.params().initial_state.size()
              ? dynamics_.params().initial_state
              : Eigen::VectorXd::Zero(static_cast<Eigen::Index>(dynamics_.params().state_size()))) {
}

void CartPendulum::output(double, std::span<const double>, std::span<double> out) {
  for (Eigen::Index i = 0; i < state_.size(); ++i) out[static_cast<std::size_t>(i)] = state_[i];
}

void CartPendulum::advance(double t, std::span<const double> in) {
  const CartPendulumParams& p = dynamics_.params();
  double force = in[0];
  if (!std::isfinite(force))
    throw SimulationError("the cart force is not finite (" + format_number(force) + ")");
  if (p.force_limit) force = std::clamp(force, -*p.force_limit, *p.force_limit);
  const double h = (t - time_) / p.substeps;
  for (int i = 0; i < p.substeps; ++i) dynamics_.rk4_step(state_, force, h);
  time_ = t;
  if (!state_.allFinite())
    throw SimulationError(
        "the state is no longer finite (the integration diverged; try more substeps)");
  if (p.rail_limit && std::abs(state_[0]) > *p.rail_limit)
    throw SimulationError("the cart left the rail: |x| = " + format_number(std::abs(state_[0])) +
                          " m > rail_limit " + format_number(*p.rail_limit) + " m");
  if (p.fall_angle)
    for (std::size_t j = 1; j <= p.links.size(); ++j) {
      const double th = state_[static_cast<Eigen::Index>(2 * j)];
      if (std::abs(th) > *p.fall_angle)
        throw SimulationError("link " + std::to_string(j) + " fell: |theta" + std::to_string(j) +
                              "| = " + format_number(std::abs(th)) + " rad > fall_angle " +
                              format_number(*p.fall_angle) + " rad");
    }
}

std::unique_ptr<NodeModel> CartPendulum::clone() const {
  return std::make_unique<CartPendulum>(params());
}

SignalNames CartPendulum::output_names() const {
  SignalNames n{{"x", "x_dot"}, {"m", "m/s"}};
  for (std::size_t i = 1; i <= params().links.size(); ++i) {
    n.labels.insert(n.labels.end(),
                    {"theta" + std::to_string(i), "theta" + std::to_string(i) + "_dot"});
    n.units.insert(n.units.end(), {"rad", "rad/s"});
  }
  return n;
}

std::string CartPendulum::describe() const {
  const CartPendulumParams& p = params();
  std::string s = "cart_pendulum(links=" + std::to_string(p.links.size()) +
                  ", cart_mass=" + format_number(p.cart_mass) + ", masses=[";
  for (std::size_t i = 0; i < p.links.size(); ++i)
    s += (i ? ", " : "") + format_number(p.links[i].mass);
  s += "], lengths=[";
  for (std::size_t i = 0; i < p.links.size(); ++i)
    s += (i ? ", " : "") + format_number(p.links[i].length);
  return s + "], gravity=" + format_number(p.gravity) + ")";
}

namespace {

NodeModelPtr make_cart_pendulum(const ParamValues& p, const NodeResolver&) {
  CartPendulumParams c;
  c.cart_mass = p.number("cart_mass");
  c.cart_damping = p.number("cart_damping");
  c.gravity = p.number("gravity");
  c.links.clear();
  for (const ParamValues& l : p.records("links"))
    c.links.push_back({l.number("mass"), l.number("length"), l.number("damping")});
  const std::size_t n = c.links.size();
  if (p.has("initial_state") && (p.has("initial_angles") || p.has("initial_position")))
    p.fail("initial_state",
           "give either initial_state or initial_angles/initial_position, not both");
  if (p.has("initial_state")) {
    c.initial_state = p.vector("initial_state");
  } else {
    c.initial_state = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(c.state_size()));
    c.initial_state[0] = p.number("initial_position");
    if (const auto angles = p.optional_vector("initial_angles")) {
      if (static_cast<std::size_t>(angles->size()) != n)
        p.fail("initial_angles", "needs one angle per link (" + std::to_string(n) + "), got " +
                                     std::to_string(angles->size()));
      for (std::size_t j = 0; j < n; ++j)
        c.initial_state[static_cast<Eigen::Index>(2 * (j + 1))] =
            (*angles)[static_cast<Eigen::Index>(j)];
    }
  }
  const long long substeps = p.integer("substeps");
  if (substeps < 1 || substeps > 100000)
    p.fail("substeps", "must be in 1..100000 (got " + std::to_string(substeps) + ")");
  c.substeps = static_cast<int>(substeps);
  if (p.has("force_limit")) c.force_limit = p.positive("force_limit");
  if (p.has("rail_limit")) c.rail_limit = p.positive("rail_limit");
  c.fall_angle = p.positive("fall_angle");
  return std::make_shared<CartPendulum>(std::move(c));
}

}  // namespace

NodeModelType cart_pendulum_node_type() {
  using K = ParamKind;
  // The defaults are CartPendulumParams' and Link's, which a C++ program gets.
  const CartPendulumParams d;
  const Link link;
  return node_model_type(
      "cart_pendulum",
      "an n-link pendulum on a cart (n = 1: the cartpole), RK4; output [x, x_dot, theta1, "
      "theta1_dot, ...], input the cart force",
      {{"cart_mass", K::number, Default{d.cart_mass}, "cart mass in kg"},
       {"cart_damping", K::number, Default{d.cart_damping}, "viscous friction of the cart, N s/m"},
       {"gravity", K::number, Default{d.gravity}, "m/s^2"},
       {"links",
        K::records,
        true,
        "one {mass, length, damping} per link, from the cart outward",
        {{"mass", K::number, Default{link.mass}, "bob mass in kg"},
         {"length", K::number, Default{link.length}, "link length in m"},
         {"damping", K::number, Default{link.damping}, "viscous joint damping, N m s/rad"}}},
       {"initial_angles", K::vector, WhenAbsent{"all 0"}, "one angle per link in rad, 0 upright"},
       {"initial_position", K::number, Default{0.0}, "initial cart position in m"},
       {"initial_state", K::vector, WhenAbsent{"from initial_angles and initial_position"},
        "the whole initial state instead of initial_angles"},
       {"substeps", K::integer, Default{static_cast<long long>(d.substeps)},
        "RK4 steps per simulator step"},
       {"force_limit", K::number, WhenAbsent{"no limit"}, "the force is clipped to +-this (N)"},
       {"rail_limit", K::number, WhenAbsent{"no limit"}, "|x| beyond this (m) fails the run"},
       {"fall_angle", K::number, Default{*d.fall_angle},
        "|theta_i| beyond this (rad) fails the run"}},
      &make_cart_pendulum);
}

}  // namespace nefsim::models
