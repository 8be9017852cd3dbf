#pragma once
// The built model: everything a backend needs to run a network, as plain arrays and
// already-solved numbers. It knows no graph and no frontend types; the builder produces it
// and every backend consumes the same one.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include "nefsim/core/learning_rule.hpp"
#include "nefsim/core/neuron_types.hpp"
#include "nefsim/core/node_model.hpp"
#include "nefsim/core/solvers.hpp"
#include "nefsim/core/synapse.hpp"
#include "nefsim/core/value_function.hpp"

namespace nefsim {

struct BuiltEnsemble {
  std::string name;
  std::size_t n_neurons = 0, dimensions = 0;
  double radius = 1.0;
  NeuronTypePtr neuron;
  Eigen::MatrixXd encoders;         // n x d, unit length
  Eigen::MatrixXd scaled_encoders;  // n x d: encoders * gain / radius, so J = bias + E x
  Eigen::VectorXd gain, bias, max_rates, intercepts;
  Eigen::MatrixXd eval_points;  // m x d, in represented units (scaled by radius)
  std::uint64_t seed = 0;       // the ensemble's own seed, derived from the network's
  /// The neurons' given initial state (valid for the neuron type and n_neurons); the variables
  /// not in it start at the type's defaults.
  NeuronState initial_state;
  /// Its noise (Nengo's Ensemble.noise): the node, into nodes, whose output a connection with
  /// no synapse and unit weights adds to the neurons' input current each step.
  std::optional<std::size_t> noise_node;
};

struct BuiltNode {
  std::string name;
  std::size_t size_in = 0, size_out = 0;
  bool direct_feedthrough = true;
  NodeModelPtr model;  // cloned by each simulator
};

/// Where a connection writes to.
enum class SinkKind {
  ensemble,       // an ensemble's represented value (d dims), encoded into currents by the sink
  neurons,        // the input currents of an ensemble's neurons (n), already scaled by gain
  node,           // a node's input (size_in)
  probe,          // a probe's recorded value
  learning_rule,  // the error input of connection sink_index's learning rule (its post size)
};

struct SolveReport {
  Eigen::VectorXd rmses;  // per decoded dimension, over the eval points
  double seconds = 0.0;
  std::size_t n_eval_points = 0;
  std::string solver;  // "lstsq_l2(reg=0.1)"
  std::string method;
};

/// The problem a decoded connection's decoders solve, kept so that a backend whose neurons
/// have other tuning curves (Loihi's discretized ones) can solve it again with the same eval
/// points, targets and solver. Then weights = transform * decoders.
struct DecodeProblem {
  Eigen::MatrixXd eval_points;  // m x d_pre, in represented units
  Eigen::MatrixXd targets;      // m x d_function
  SolverPtr solver;
  // sink_size x d_function: post rows scattered, neuron sinks' gains applied
  Eigen::SparseMatrix<double> transform;
};

// The kinds of connection, by what feeds the weights. Each is its own record, and a backend
// dispatches on the kind once (std::visit on BuiltConnection::kind).

/// An ensemble's decoded value: its neurons' outputs through decoders solved at build time.
struct DecodedConnection {
  std::size_t ensemble = 0;
  Eigen::MatrixXd decoders;  // d_function x n, before the transform
  SolveReport solve;
  /// Shared, not copied, by the copies a backend keeps of the model (it is m x d eval points
  /// and targets: hundreds of MB for a high-dimensional ensemble).
  std::shared_ptr<const DecodeProblem> problem;
};

/// An ensemble's neurons (sliced) straight through the weights: `.neurons` endpoints.
struct NeuronConnection {
  std::size_t ensemble = 0;
};

/// A connection that learns, with its rule. The learned matrix L (rows x columns) multiplies
/// the pre ensemble's neuron outputs: through decoders (`source` a DecodedConnection: L is the
/// transform times the decoders, columns every neuron, PES), or straight (a NeuronConnection:
/// L is the transform, column c fed by pre neuron columns[c], the pre slice). Row r reaches
/// sink entry rows[r] scaled by row_scale[r] (the gain of a neuron sink, else 1); for BCM and
/// Oja the sink is the post ensemble's neurons and rows[r] is the post neuron that row r
/// reads. The connection's `weights` hold the same initial values, for backends that only
/// read them.
struct LearnedConnection {
  std::variant<DecodedConnection, NeuronConnection> source;
  LearningRule rule;
  std::vector<std::size_t> rows;
  std::vector<std::size_t> columns;  // the pre neuron feeding each column of L
  Eigen::VectorXd row_scale;
  Eigen::MatrixXd initial;

  const DecodedConnection* decoded() const { return std::get_if<DecodedConnection>(&source); }
  std::size_t ensemble() const {
    const DecodedConnection* d = decoded();
    return d ? d->ensemble : std::get<NeuronConnection>(source).ensemble;
  }
};

/// A connection whose rule (Voja) learns its post ensemble's scaled encoders, which the
/// ensemble then encodes its input with: E starts as the ensemble's scaled_encoders, and
/// scale[i] = gain[i] / radius.
struct LearnedEncoders {
  std::size_t ensemble = 0;
  Voja rule;
  Eigen::VectorXd scale;
};

/// A node's output: sliced, through `function` (empty: the identity), then the weights.
struct NodeConnection {
  std::size_t node = 0;
  std::vector<std::size_t> slice;  // the outputs fed to `function`
  ValueFunction function;
};

/// A linear map from a source vector to a sink vector, filtered and delayed:
///   sink += filter(delay(W s)), where s is the neuron output vector or f(node output[slice]).
struct BuiltConnection {
  std::string label;  // "a -> b", or the user's name
  std::variant<DecodedConnection, NeuronConnection, LearnedConnection, NodeConnection> kind;
  SinkKind sink = SinkKind::node;
  std::size_t sink_index = 0;  // into ensembles, nodes or probes
  /// sink_size x source_size, column-major: column j lists the sink entries that source entry
  /// j reaches (its fan-out) with their weights. Post slices are already scattered into rows.
  Eigen::SparseMatrix<double> weights;
  Synapse synapse;
  std::size_t delay_steps = 0;  // whole steps between emission and arrival
  /// Set when the connection's rule learns the post's encoders (its kind is then unchanged).
  std::optional<LearnedEncoders> learned_encoders;

  /// The decoders of a decoded connection or of a learned one that has them; nullptr for the
  /// other kinds.
  const DecodedConnection* decoded() const;
  const LearnedConnection* learned() const { return std::get_if<LearnedConnection>(&kind); }
  const NodeConnection* node_source() const { return std::get_if<NodeConnection>(&kind); }
  /// The ensemble whose neurons feed it; nullopt for a node's output.
  std::optional<std::size_t> pre_ensemble() const;
};

inline const DecodedConnection* BuiltConnection::decoded() const {
  if (const auto* d = std::get_if<DecodedConnection>(&kind)) return d;
  if (const auto* l = learned()) return l->decoded();
  return nullptr;
}

inline std::optional<std::size_t> BuiltConnection::pre_ensemble() const {
  if (const auto* d = decoded()) return d->ensemble;
  if (const auto* l = learned()) return l->ensemble();
  if (const auto* n = std::get_if<NeuronConnection>(&kind)) return n->ensemble;
  return std::nullopt;
}

struct BuiltProbe {
  std::string name;
  /// connection: fed by a connection into the probe (decoded values, node outputs, filtered
  /// spikes); voltage and current (the input current J): read from the neurons; spikes:
  /// unfiltered spikes, recorded sparsely straight from the neurons that fired; weights: a
  /// learning connection's matrix L,
  /// row-major (sample value r * columns + j is post row r, column j: pre neuron j of a
  /// decoded pre, entry j of the pre slice of a pre of neurons), or for a connection that
  /// learns encoders the post's scaled encoders, row-major (value i * d + j: neuron i, dim j).
  enum class Kind { connection, voltage, current, spikes, weights } kind = Kind::connection;
  std::size_t size = 0;                   // values per sample
  std::size_t period_steps = 1;           // sample every this many steps
  std::size_t ensemble_index = 0;         // neuron state probes: the ensemble
  std::vector<std::size_t> neuron_slice;  // neuron state probes: the neurons recorded
  std::size_t connection_index = 0;       // weights probes: the learning connection
  std::string target;                     // "b", "a.neurons", for headers and reports
  std::string attr;  // "decoded", "spikes", "voltage", "current", "output", "weights"
};

/// A control metric of a probed response, computed from the probes when a run ends.
struct BuiltMetric {
  std::string name;
  std::size_t signal = 0, index = 0;   // the probe (into probes) and which of its values
  std::optional<std::size_t> control;  // the control signal's probe, for ISC
  std::size_t control_index = 0;
  /// Unset: the metric's defaults (models::MetricOptions).
  std::optional<double> reference, band, steady_fraction;
};

struct BuiltModel {
  double dt = 0.001;
  std::uint64_t seed = 0;
  std::vector<BuiltEnsemble> ensembles;
  std::vector<BuiltNode> nodes;
  std::vector<BuiltConnection> connections;
  std::vector<BuiltProbe> probes;
  /// Ensembles and nodes in the order a step must evaluate them so that every connection
  /// without synapse or delay is computed before it is read.
  struct Unit {
    enum class Kind { ensemble, node } kind;
    std::size_t index;
  };
  std::vector<Unit> order;
  /// Feedback gains, by node name (controllers that report theirs) or connection label
  /// (designed transforms): K of u = -K x, or a sliding surface's C.
  std::vector<std::pair<std::string, Eigen::MatrixXd>> gains;
  std::vector<BuiltMetric> metrics;
  double build_seconds = 0.0;
};

}  // namespace nefsim
