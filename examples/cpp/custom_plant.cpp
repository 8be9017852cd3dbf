// A plant nefsim does not ship, balanced by a spiking LQR: a reaction-wheel pendulum (a
// pendulum hinged at its base, held upright by the torque of a motor spinning a wheel at its
// top). The class is a models::Plant; added to a NodeModelRegistry it is also a model-file
// type, so the same run is made twice, from a Network built in C++ and from YAML text, and
// must give the same numbers. Exit code 0 when both balance it.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "flagship.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"
#include "nefsim/core/node_model_registry.hpp"
#include "nefsim/models/lqr_controller.hpp"
#include "nefsim/models/node_model_types.hpp"
#include "nefsim/models/plant.hpp"
#include "nefsim/run/load.hpp"
#include "nefsim/run/simulation.hpp"

namespace {

struct WheelPendulumParams {
  double mass = 1.0;            // kg, pendulum and wheel
  double length = 0.5;          // m, pivot to centre of mass
  double inertia = 0.3;         // kg m^2, pendulum and wheel about the pivot
  double wheel_inertia = 0.01;  // kg m^2, the wheel about its axle
  double gravity = 9.81;
  double initial_angle = 0.1;  // rad from upright
};

/// State [theta, theta_dot, wheel speed relative to the pendulum]; input: the motor torque on
/// the wheel, whose reaction turns the pendulum back:
///   J theta'' = m g l sin(theta) - tau,   J_w (theta'' + phi'') = tau.
class WheelPendulum final : public nefsim::models::Plant {
 public:
  explicit WheelPendulum(WheelPendulumParams p) : p_(p), s_{p.initial_angle, 0.0, 0.0} {}
  std::size_t size_in() const override { return 1; }
  std::size_t size_out() const override { return 3; }
  void output(double, std::span<const double>, std::span<double> out) override {
    std::copy(s_.begin(), s_.end(), out.begin());
  }
  /// One RK4 step over the simulator's step, the torque held.
  void advance(double t, std::span<const double> in) override {
    const double h = t - time_, torque = in[0];
    time_ = t;
    const auto along = [&](const State& k, double f) {
      return State{s_[0] + f * k[0], s_[1] + f * k[1], s_[2] + f * k[2]};
    };
    const State k1 = derivative(s_, torque), k2 = derivative(along(k1, h / 2), torque),
                k3 = derivative(along(k2, h / 2), torque), k4 = derivative(along(k3, h), torque);
    for (int i = 0; i < 3; ++i) s_[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    // A SimulationError ends the run and keeps what was recorded.
    if (!(std::abs(s_[0]) < 1.0))
      throw nefsim::SimulationError("the pendulum fell: theta = " + nefsim::format_number(s_[0]));
  }
  std::unique_ptr<nefsim::NodeModel> clone() const override {
    return std::make_unique<WheelPendulum>(p_);
  }
  std::string describe() const override {
    using nefsim::format_number;
    return "wheel_pendulum(mass=" + format_number(p_.mass) +
           ", length=" + format_number(p_.length) + ", inertia=" + format_number(p_.inertia) +
           ", wheel_inertia=" + format_number(p_.wheel_inertia) + ")";
  }
  nefsim::SignalNames output_names() const override {
    return {{"theta", "theta_dot", "wheel_speed"}, {"rad", "rad/s", "rad/s"}};
  }
  nefsim::SignalNames input_names() const override { return {{"torque"}, {"N m"}}; }
  /// About upright and at rest (sin theta ~ theta).
  nefsim::models::LinearModel linearize() const override {
    const double a = p_.mass * p_.gravity * p_.length / p_.inertia;
    nefsim::models::LinearModel m;
    m.A = Eigen::MatrixXd::Zero(3, 3);
    m.A(0, 1) = 1;
    m.A(1, 0) = a;
    m.A(2, 0) = -a;
    m.B = Eigen::MatrixXd(3, 1);
    m.B << 0, -1 / p_.inertia, 1 / p_.wheel_inertia + 1 / p_.inertia;
    m.state_names = {"theta", "theta_dot", "wheel_speed"};
    return m;
  }

 private:
  using State = std::array<double, 3>;
  State derivative(const State& s, double torque) const {
    const double theta_dd =
        (p_.mass * p_.gravity * p_.length * std::sin(s[0]) - torque) / p_.inertia;
    return {s[1], theta_dd, torque / p_.wheel_inertia - theta_dd};
  }

  WheelPendulumParams p_;
  State s_;
  double time_ = 0;  // the time the state belongs to
};

/// `model: {type: wheel_pendulum, ...}` in a model file.
/// An absent parameter reads as its schema default, which here is WheelPendulumParams'.
nefsim::NodeModelType wheel_pendulum_type() {
  using K = nefsim::ParamKind;
  using nefsim::Default;
  const WheelPendulumParams d;
  return nefsim::node_model_type(
      "wheel_pendulum",
      "a reaction-wheel pendulum; output [theta, theta_dot, wheel_speed], input the wheel torque",
      {{"mass", K::number, Default{d.mass}, "kg"},
       {"length", K::number, Default{d.length}, "pivot to centre of mass, m"},
       {"inertia", K::number, Default{d.inertia}, "about the pivot, kg m^2"},
       {"wheel_inertia", K::number, Default{d.wheel_inertia}, "kg m^2"},
       {"initial_angle", K::number, Default{d.initial_angle}, "rad"}},
      [](const nefsim::ParamValues& p, const nefsim::NodeResolver&) -> nefsim::NodeModelPtr {
        WheelPendulumParams w;
        w.mass = p.positive("mass");
        w.length = p.positive("length");
        w.inertia = p.positive("inertia");
        w.wheel_inertia = p.positive("wheel_inertia");
        w.initial_angle = p.number("initial_angle");
        return std::make_shared<WheelPendulum>(w);
      });
}

// Q weighs theta, theta_dot and the wheel speed; the radius covers the largest torque.
const char* const model_text = R"(
seed: 3
dt: 0.001
duration: 5.0
nodes:
  - {name: pendulum, model: {type: wheel_pendulum, initial_angle: 0.1}}
ensembles:
  - {name: ctrl, n_neurons: 100, dimensions: 1, radius: 4}
connections:
  - {pre: pendulum, post: ctrl, transform: {lqr: {plant: pendulum, Q: [100, 1, 0.01], R: 1}}}
  - {pre: ctrl, post: pendulum, synapse: 0.005}
probes:
  - {name: state, target: pendulum}
  - {name: torque, target: ctrl, synapse: 0.005}
metrics:
  - {name: theta, signal: state, index: 0, control: torque}
)";

/// The same in C++.
nefsim::frontend::Network network() {
  using namespace nefsim;
  const auto pendulum = std::make_shared<const WheelPendulum>(WheelPendulumParams{});
  frontend::Network net(3);
  const frontend::Node& plant = net.node("pendulum", pendulum);
  const frontend::Ensemble& ctrl = net.ensemble("ctrl", 100, 1).radius(4);
  const Eigen::MatrixXd Q = Eigen::Vector3d(100, 1, 0.01).asDiagonal();
  net.connect(plant, ctrl)
      .transform(frontend::Transform::designed(
          models::lqr_transform(pendulum, Q, Eigen::MatrixXd::Identity(1, 1))));
  net.connect(ctrl, plant).synapse(Synapse::lowpass(0.005));
  net.probe("state", plant);
  net.probe("torque", ctrl).synapse(Synapse::lowpass(0.005));
  net.metric("theta", "state").index(0).control("torque");
  return net;
}

/// Prints the run's metric; true when it held the pendulum within 0.01 rad of upright over
/// its last second.
bool balanced(const char* how, const nefsim::RunReport& report) {
  std::vector<std::string> K;
  for (const auto& [connection, gains] : report.gains)
    for (Eigen::Index j = 0; j < gains.size(); ++j) K.push_back(nefsim::format_number(gains(j)));
  std::printf("%s: %s, K = [%s]\n", how, report.status.c_str(), nefsim::join(K).c_str());
  for (const nefsim::MetricReport& m : report.metrics)
    std::printf("  %s\n", nefsim::metric_line(m).c_str());
  const nefsim::ProbeData& state = report.probe("state");
  bool held = report.ok();
  for (std::size_t s = 0; s < state.samples(); ++s)
    if (state.t[s] > report.simulated_seconds - 1) held = held && std::abs(state.at(s, 0)) < 0.01;
  return held;
}

}  // namespace

int main() {
  try {
    nefsim::NodeModelRegistry registry;
    nefsim::models::add_shipped_node_models(registry);  // for the lqr transform
    registry.add(wheel_pendulum_type());
    const nefsim::frontend::ModelFile file =
        nefsim::frontend::parse_model_text(model_text, "wheel_pendulum.yaml", registry);
    const nefsim::RunReport from_yaml = nefsim::run(file.network, nefsim::run_options(file));

    nefsim::RunOptions options;
    options.duration = 5.0;
    const nefsim::RunReport from_cpp = nefsim::run(network(), options);

    const bool ok = balanced("from YAML", from_yaml) & balanced("from C++", from_cpp);
    // The same network and seed: the same spikes and states, to the bit.
    const bool same = from_yaml.probe("state").values == from_cpp.probe("state").values;
    if (!same) std::printf("the two runs differ\n");
    return ok && same ? 0 : 1;
  } catch (const nefsim::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
