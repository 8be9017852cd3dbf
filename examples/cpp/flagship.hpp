#pragma once
// What the examples share: examples/cartpole_spiking_lqr.yaml as a Network built in C++.

#include <cstdint>
#include <memory>

#include "nefsim/frontend/network.hpp"
#include "nefsim/models/cart_pendulum.hpp"
#include "nefsim/models/lqr_controller.hpp"

namespace examples {

/// The flagship: a cartpole balanced by LQR computed by `n_neurons` spiking LIF neurons. Every
/// value is the model file's, so with seed 0 and 100 neurons the run is the same, bit for bit.
inline nefsim::frontend::Network cartpole_spiking_lqr(std::uint64_t seed = 0, int n_neurons = 100) {
  using namespace nefsim;
  models::CartPendulumParams params;
  params.cart_mass = 1.0;
  params.links = {models::Link{.mass = 1.0, .length = 2.0}};
  params.gravity = 9.81;
  params.initial_state = Eigen::Vector4d(0.0, 0.0, 0.2, 0.0);  // [x, x_dot, theta, theta_dot]
  const auto cartpole = std::make_shared<const models::CartPendulum>(params);

  frontend::Network net(seed);
  const frontend::Node& plant = net.node("plant", cartpole);
  // The radius (15 N) covers the largest command; the model file says why.
  const frontend::Ensemble& ctrl = net.ensemble("ctrl", n_neurons, 1).radius(15);
  const Eigen::MatrixXd Q = Eigen::Vector4d(1, 1, 1.0e4, 1.0e3).asDiagonal();
  const Eigen::MatrixXd R = Eigen::MatrixXd::Constant(1, 1, 20);
  // ctrl receives u = -K x and represents it; its decoded, filtered value drives the cart.
  net.connect(plant, ctrl)
      .transform(frontend::Transform::designed(models::lqr_transform(cartpole, Q, R)));
  net.connect(ctrl, plant).synapse(Synapse::lowpass(0.005));
  net.probe("state", plant);
  net.probe("force", ctrl).synapse(Synapse::lowpass(0.005));
  net.probe("ctrl_spikes", ctrl.neurons()).attr(frontend::Probe::Attr::spikes);
  net.metric("theta", "state").index(2).control("force").reference(0.0).band(0.05);
  return net;
}

}  // namespace examples
