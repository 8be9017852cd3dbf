#pragma once
// What a node computes each step. Every node (a constant, a function of time, a passthrough,
// a plant or a controller) is a NodeModel; the simulator runs them all through this one
// interface, in graph order.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace nefsim {

/// Names and units of a node's input or output values, for run outputs and figures ("x", "m").
struct SignalNames {
  std::vector<std::string> labels, units;  // both empty, or one of each per value
};

class NodeModel {
 public:
  virtual ~NodeModel() = default;
  virtual std::size_t size_in() const = 0;
  virtual std::size_t size_out() const = 0;
  /// True when the output at a step depends on the input of that same step. A model without
  /// direct feedthrough (a plant whose output is its state) breaks an algebraic loop.
  virtual bool direct_feedthrough() const = 0;
  /// Output at time t (the end of the step). `in` holds this step's input when the model has
  /// direct feedthrough and is empty otherwise. Must not allocate.
  virtual void output(double t, std::span<const double> in, std::span<double> out) = 0;
  /// Called once at the end of every step with that step's input, to advance internal
  /// state. Stateless models keep the default.
  virtual void advance(double /*t*/, std::span<const double> /*in*/) {}
  /// Whether advance() changes what output() gives (a plant's state does; a function of time
  /// does not). A probe of a model with state and no direct feedthrough records its output
  /// after it advances, so that the sample at t holds the state at t, while connections keep
  /// reading the output of the step's start (the state at t - dt). output() must therefore not
  /// change the model.
  virtual bool stateful() const { return true; }
  /// A fresh copy in its initial state: each simulator runs its own instance.
  virtual std::unique_ptr<NodeModel> clone() const = 0;
  /// The copy a run with step `dt` uses, for a model whose output depends on the step or on
  /// random numbers (Nengo's processes, processes.hpp): `seed` starts its random stream unless
  /// the model was given its own. The builder calls it once per node (seed derived from the
  /// network seed and the node's name); null means the model runs as it is, as most do.
  virtual std::unique_ptr<NodeModel> for_run(std::uint64_t /*seed*/, double /*dt*/) const {
    return nullptr;
  }
  /// A short description such as "sine(frequency=1, amplitude=1)".
  virtual std::string describe() const = 0;
  /// What the outputs and inputs are, where the model knows (a plant's state and force).
  virtual SignalNames output_names() const { return {}; }
  virtual SignalNames input_names() const { return {}; }
  /// The feedback gains the model applies, where it has them (K of an LQR's u = -K x, a
  /// sliding surface's C), for the run report's `gains`.
  virtual std::optional<Eigen::MatrixXd> feedback_gains() const { return std::nullopt; }
};
using NodeModelPtr = std::shared_ptr<const NodeModel>;

/// A function of time only: out = f(t).
using TimeFunction = std::function<void(double t, std::span<double> out)>;
/// A function of time and input: out = f(t, in).
using InputFunction =
    std::function<void(double t, std::span<const double> in, std::span<double> out)>;

/// Constant output.
NodeModelPtr constant_node(Eigen::VectorXd value);
/// out = f(t) with size_out outputs; `label` describes it in reports.
NodeModelPtr time_function_node(std::size_t size_out, TimeFunction f, std::string label);
/// amplitude * sin(2 pi frequency t + phase) + offset.
NodeModelPtr sine_node(double frequency, double amplitude, double phase = 0.0, double offset = 0.0);
/// `before` while t < time, `after` from then on.
NodeModelPtr step_node(double time, double before, double after);
/// out = in, with direct feedthrough.
NodeModelPtr passthrough_node(std::size_t size);
/// out = f(t, in), with direct feedthrough.
NodeModelPtr function_node(std::size_t size_in, std::size_t size_out, InputFunction f,
                           std::string label);

}  // namespace nefsim
