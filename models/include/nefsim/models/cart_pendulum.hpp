#pragma once
// An n-link pendulum on a cart (n = 1 is the cartpole): point masses at the ends of massless
// links, the first hinged on the cart, each next one on the previous bob. Angles are measured
// from the upright vertical, positive toward +x (bob i sits at x + sum_{j<=i} l_j sin(theta_j)),
// so theta = 0 is the unstable equilibrium. State [x, x_dot, theta1, theta1_dot, ...]; input:
// the horizontal force on the cart. Equations of motion from the Lagrangian, M(q) q'' = f(q, q', F)
// (the paper's mass-matrix form, derived in cart_pendulum.cpp), integrated with RK4.

#include <cstddef>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "nefsim/models/plant.hpp"

namespace nefsim::models {

struct Link {
  double mass = 1.0;     // kg, the bob at the link's end
  double length = 1.0;   // m
  double damping = 0.0;  // N m s / rad, viscous, on the joint's relative angular velocity
};

struct CartPendulumParams {
  double cart_mass = 1.0;     // kg
  double cart_damping = 0.0;  // N s / m, viscous friction of the cart on its rail
  double gravity = 9.81;      // m / s^2
  std::vector<Link> links{Link{}};
  Eigen::VectorXd initial_state;      // 2(n+1) values; zeros when empty
  int substeps = 1;                   // RK4 steps per simulator step
  std::optional<double> force_limit;  // |F| is clipped to this (N)
  std::optional<double> rail_limit;   // |x| beyond this (m) fails the run
  // |theta_i| beyond this (rad) fails the run
  std::optional<double> fall_angle = std::numbers::pi / 2;

  std::size_t links_count() const { return links.size(); }
  std::size_t state_size() const { return 2 * (links.size() + 1); }
  /// Throws ValidationError("cart_pendulum", field, ...) on a non-physical value.
  void validate() const;
};

/// The equations of motion, allocation-free after construction (each instance owns its
/// workspace, so one instance must not be used from two threads at once).
class CartPendulumDynamics {
 public:
  explicit CartPendulumDynamics(CartPendulumParams p);
  const CartPendulumParams& params() const { return p_; }
  /// ds/dt at state s under cart force F (already limited).
  void derivative(const Eigen::VectorXd& s, double force, Eigen::VectorXd& ds);
  /// One classical RK4 step of h seconds with the force held.
  void rk4_step(Eigen::VectorXd& s, double force, double h);
  /// Kinetic plus potential energy (potential zero with every bob at the cart's height).
  double energy(const Eigen::VectorXd& s) const;
  /// Rate of energy loss to viscous damping, 2 x Rayleigh's dissipation function.
  double dissipation(const Eigen::VectorXd& s) const;
  /// The linearization about upright and at rest, from the mass matrix and gravity terms.
  LinearModel linearize() const;

 private:
  /// ds/dt for NL links (0: any number, read at run time).
  template <std::size_t NL>
  void derivative_n(const double* s, double force, double* ds);

  CartPendulumParams p_;
  void (CartPendulumDynamics::*kernel_)(const double*, double, double*) = nullptr;
  // The parameters as flat arrays for the kernel.
  std::size_t links_ = 0;
  double cart_mass_ = 0, cart_damping_ = 0, gravity_ = 0;
  std::vector<double> mu_;  // mu_j = sum of the bob masses from link j outward
  std::vector<double> length_, damping_;
  // Workspace: the mass matrix (row-major), right-hand side, and sin and cos of the angles.
  std::vector<double> mass_, rhs_, sin_, cos_;
  Eigen::VectorXd k1_, k2_, k3_, k4_, tmp_;
};

/// The plant node: output is the state at the start of the step; advance() integrates the
/// step with the force held, then checks rail, fall angle and finiteness (a SimulationError
/// stops the run, keeping what was recorded).
class CartPendulum final : public Plant {
 public:
  explicit CartPendulum(CartPendulumParams p);
  std::size_t size_in() const override { return 1; }
  std::size_t size_out() const override { return state_.size(); }
  void output(double t, std::span<const double> in, std::span<double> out) override;
  void advance(double t, std::span<const double> in) override;
  std::unique_ptr<NodeModel> clone() const override;
  std::string describe() const override;
  /// x, x_dot, theta1, theta1_dot, ... in m, m/s, rad, rad/s; the input is the force F in N.
  SignalNames output_names() const override;
  SignalNames input_names() const override { return {{"F"}, {"N"}}; }
  LinearModel linearize() const override { return dynamics_.linearize(); }
  const Eigen::VectorXd& state() const { return state_; }
  const CartPendulumParams& params() const { return dynamics_.params(); }

 private:
  CartPendulumDynamics dynamics_;
  Eigen::VectorXd state_;
  double time_ = 0.0;  // the time the state belongs to
};

NodeModelType cart_pendulum_node_type();

}  // namespace nefsim::models
