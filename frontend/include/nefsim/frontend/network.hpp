#pragma once
// The frontend: a Network describes a model (ensembles, nodes, connections, probes) and holds
// no computed numbers. Setters validate at once and throw nefsim::ValidationError naming the
// object and the field, so a C++ user and a YAML file get the same checks. Defaults follow
// Nengo: LIF(tau_rc 0.02, tau_ref 0.002), max rates U(200, 400), intercepts U(-1, 1),
// encoders on the unit sphere, eval points in the unit ball, connections Lowpass(0.005) and
// LstsqL2(reg 0.1), probes unfiltered.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include "nefsim/core/distributions.hpp"
#include "nefsim/core/learning_rule.hpp"
#include "nefsim/core/neuron_types.hpp"
#include "nefsim/core/node_model.hpp"
#include "nefsim/core/solvers.hpp"
#include "nefsim/core/synapse.hpp"
#include "nefsim/core/transform_design.hpp"
#include "nefsim/core/value_function.hpp"

namespace nefsim::frontend {

/// Where an object was declared (a model file position), for error messages. Empty for
/// objects made in C++.
struct SourceLocation {
  std::string file;
  int line = 0, col = 0;
  std::string path;  // e.g. "connections[1]"
  bool empty() const { return file.empty(); }
  /// "model.yaml:12:5: connections[1]: " or "".
  std::string prefix() const;
};

/// A selection of indices (Nengo's ens[0:2]); empty means all.
struct Slice {
  /// start:stop:step, kept unexpanded until it is checked against the size of what it
  /// slices: a range such as [0:4000000000] costs nothing before it is refused.
  struct Range {
    std::size_t start = 0, stop = 0, step = 1;
  };
  std::vector<std::size_t> indices;  // an explicit list
  std::optional<Range> interval;     // or a range
  bool all() const { return indices.empty() && !interval; }
  /// Throws ValidationError on step 0 or an empty range.
  static Slice range(std::size_t start, std::size_t stop, std::size_t step = 1);
  /// The largest index selected (not for all()).
  std::size_t last() const;
  /// The selected indices, in order (empty for all()).
  std::vector<std::size_t> expand() const;
  /// "", "[0]", "[0, 2, 3]", "[0:10]", "[1:10:2]".
  std::string describe() const;
};

/// What a connection end or a probe refers to, by name. A connection's learning rule is a
/// post (the error input); a connection itself is a probe target (its learned weights).
struct Endpoint {
  enum class Kind { ensemble, neurons, node, learning_rule, connection };
  Kind kind = Kind::node;
  std::string name;
  Slice slice;
  /// "a", "a.neurons", "stim[1]", "learned.learning_rule".
  std::string describe() const;
  /// The same endpoint restricted to some indices.
  Endpoint operator[](Slice s) const {
    Endpoint e = *this;
    e.slice = std::move(s);
    return e;
  }
};

/// Random neuron-to-neuron connectivity, sampled when the model is built: each (post, pre)
/// pair of neurons is connected with probability p, with a weight drawn from `weight`.
struct RandomSparse {
  double p = 0;
  DistributionPtr weight;
  /// The seed of the draw; by default derived from the network seed and the connection label.
  std::optional<std::uint64_t> seed;
  /// Whether a neuron may connect to itself when pre and post are the same ensemble's neurons.
  bool allow_self = false;
};

/// A linear transform: a scalar, a diagonal (vector), a dense matrix, a sparse matrix
/// (post x pre), one designed when the model is built (LQR gains on a plant), or random sparse
/// connectivity sampled when the model is built (its shape is that of the ends).
struct Transform {
  enum class Kind { scalar, diagonal, dense, sparse, designed, random_sparse };
  Kind kind = Kind::scalar;
  double scalar = 1.0;
  Eigen::VectorXd diagonal;
  Eigen::MatrixXd dense;
  Eigen::SparseMatrix<double> sparse;
  TransformDesignPtr design;
  std::shared_ptr<const RandomSparse> random;

  static Transform identity() { return {}; }
  static Transform of(double s) {
    Transform t;
    t.scalar = s;
    return t;
  }
  static Transform diag(Eigen::VectorXd d);
  static Transform matrix(Eigen::MatrixXd m);
  static Transform sparse_matrix(Eigen::SparseMatrix<double> m);
  /// Throws ValidationError on a null design.
  static Transform designed(TransformDesignPtr d);
  /// Throws ValidationError on p outside [0, 1] or a null weight.
  static Transform random_sparse(RandomSparse r);
  /// Input and output sizes; for scalar and diagonal the input size is that of the output,
  /// for random_sparse both are those of the ends.
  std::optional<std::size_t> size_in() const;
  std::optional<std::size_t> size_out() const;
  std::string describe() const;
};

class Ensemble {
 public:
  Ensemble(std::string name, int n_neurons, int dimensions);
  const std::string& name() const { return name_; }

  Ensemble& n_neurons(int n);   // >= 1
  Ensemble& dimensions(int d);  // >= 1
  Ensemble& radius(double r);   // > 0
  Ensemble& neuron(NeuronTypePtr t);
  Ensemble& encoders(DistributionPtr d);
  Ensemble& intercepts(DistributionPtr d);
  Ensemble& max_rates(DistributionPtr d);
  /// Explicit gains and biases (Nengo's Ensemble.gain and .bias), for neurons described by
  /// their currents rather than their tuning, such as the paper's two rate-coded neurons.
  /// Set both or neither; they replace max_rates and intercepts, so setting those too is an
  /// error at build time.
  Ensemble& gain(DistributionPtr d);
  Ensemble& bias(DistributionPtr d);
  Ensemble& eval_points(DistributionPtr d);
  Ensemble& n_eval_points(int n);  // >= 1
  /// The initial values of the neurons' state variable `variable` (Nengo's name, e.g. "voltage"
  /// or "refractory_time": NeuronType::state_names), sampled n_neurons x 1 at build time from
  /// the ensemble's seeded stream, instead of the neuron type's default (Nengo's
  /// neuron_type.initial_state). Explicit values are a Samples of n_neurons rows. The name is
  /// checked against the neuron type when the model is built.
  Ensemble& initial_state(const std::string& variable, DistributionPtr d);
  Ensemble& seed(std::uint64_t s);
  /// Noise added to the neurons' input currents each step (Nengo's Ensemble.noise): a model
  /// with no input and one output per neuron, such as white_noise_node (processes.hpp).
  Ensemble& noise(NodeModelPtr model);
  Ensemble& location(SourceLocation loc) {
    loc_ = std::move(loc);
    return *this;
  }

  std::size_t n_neurons() const { return n_neurons_; }
  std::size_t dimensions() const { return dimensions_; }
  double radius() const { return radius_; }
  const NeuronTypePtr& neuron() const { return neuron_; }
  const DistributionPtr& encoders() const { return encoders_; }
  const DistributionPtr& intercepts() const { return intercepts_; }
  const DistributionPtr& max_rates() const { return max_rates_; }
  /// Null unless set.
  const DistributionPtr& gain() const { return gain_; }
  const DistributionPtr& bias() const { return bias_; }
  /// Whether max_rates or intercepts were set, rather than left at Nengo's defaults.
  bool tuning_set() const { return tuning_set_; }
  const DistributionPtr& eval_points() const { return eval_points_; }
  /// Set by the user, or Nengo's default max(clip(500 d, 750, 2500), 2 n).
  std::size_t n_eval_points() const;
  bool n_eval_points_set() const { return n_eval_points_.has_value(); }
  const std::map<std::string, DistributionPtr>& initial_state() const { return initial_state_; }
  const std::optional<std::uint64_t>& seed() const { return seed_; }
  const NodeModelPtr& noise() const { return noise_; }
  const SourceLocation& location() const { return loc_; }

  /// The ensemble as a decoded-value endpoint, and its neurons as an endpoint.
  // Implicit, so that an ensemble is an endpoint wherever one is asked for (net.connect(a, b)).
  operator Endpoint() const {  // NOLINT(google-explicit-constructor)
    return {Endpoint::Kind::ensemble, name_, {}};
  }
  Endpoint operator[](Slice s) const { return static_cast<Endpoint>(*this)[std::move(s)]; }
  Endpoint neurons() const { return {Endpoint::Kind::neurons, name_, {}}; }

 private:
  friend class Network;  // include() renames a subnetwork's copies
  /// Sets a shared-pointer member, refusing null (a ValidationError naming attr).
  template <class T>
  Ensemble& set(std::shared_ptr<const T>& member, std::shared_ptr<const T> value, const char* attr);

  std::string name_;
  std::size_t n_neurons_ = 1, dimensions_ = 1;
  double radius_ = 1.0;
  NeuronTypePtr neuron_;
  DistributionPtr encoders_, intercepts_, max_rates_, eval_points_, gain_, bias_;
  bool tuning_set_ = false;
  std::optional<std::size_t> n_eval_points_;
  std::map<std::string, DistributionPtr> initial_state_;
  std::optional<std::uint64_t> seed_;
  NodeModelPtr noise_;
  SourceLocation loc_;
};

class Node {
 public:
  /// A node computing `model` (constant, time function, passthrough, plant, ...).
  Node(std::string name, NodeModelPtr model);
  const std::string& name() const { return name_; }
  const NodeModelPtr& model() const { return model_; }
  std::size_t size_in() const { return model_->size_in(); }
  std::size_t size_out() const { return model_->size_out(); }
  Node& location(SourceLocation loc) {
    loc_ = std::move(loc);
    return *this;
  }
  const SourceLocation& location() const { return loc_; }

  // Implicit, as the ensemble's.
  operator Endpoint() const {  // NOLINT(google-explicit-constructor)
    return {Endpoint::Kind::node, name_, {}};
  }
  Endpoint operator[](Slice s) const { return static_cast<Endpoint>(*this)[std::move(s)]; }

 private:
  friend class Network;  // include() renames a subnetwork's copies
  std::string name_;
  NodeModelPtr model_;
  SourceLocation loc_;
};

class Connection {
 public:
  Connection(Endpoint pre, Endpoint post);
  Connection& name(std::string n);
  Connection& transform(Transform t);
  /// A function of the decoded value (ensemble pre) or of the node output (node pre).
  Connection& function(ValueFunction f);
  Connection& synapse(Synapse s);
  Connection& solver(SolverPtr s);
  /// Explicit decoders (Nengo's NoSolver(values)): pre.n_neurons x the values the function
  /// (or the pre slice) gives, used instead of a solve, so no eval points are drawn and the
  /// solver is not consulted. Non-empty and finite; the shape is checked at build.
  Connection& decoders(Eigen::MatrixXd d);
  /// Full weights (Nengo's solver weights=True), for a decoded connection into an ensemble:
  /// it feeds the post's neurons through post.n_neurons x pre.n_neurons weights instead of
  /// the post's decoded input. A compositional solver's (and explicit decoders') weights are
  /// the post's scaled encoders times the transform times the decoders; a non-compositional
  /// solver (NNLS, LstsqDrop) solves for them directly, its targets the post neurons' input
  /// currents (targets x transform^T x scaled encoders^T), as Nengo's build_decoders.
  Connection& weights(bool full);
  /// Eval points for the decoder solve instead of the pre ensemble's.
  Connection& eval_points(DistributionPtr d);
  /// Whole steps between a value leaving pre and reaching post.
  Connection& delay_steps(int steps);  // 0 to 10,000,000
  /// Learn online (nefsim/core/learning_rule.hpp), and (checked at build) a name. PES learns
  /// the decoders of an ensemble pre or the weights of a pre of neurons; its error arrives
  /// through connections whose post is learning_rule_input(). BCM and Oja learn the weights of
  /// a connection from an ensemble's neurons to an ensemble's neurons, and take no error. Voja
  /// learns the post ensemble's encoders; its learning signal arrives at
  /// learning_rule_input().
  Connection& learning_rule(LearningRule rule);
  Connection& location(SourceLocation loc) {
    loc_ = std::move(loc);
    return *this;
  }

  const Endpoint& pre() const { return pre_; }
  const Endpoint& post() const { return post_; }
  /// The user's name, or "pre -> post".
  std::string label() const;
  const std::string& name() const { return name_; }
  const Transform& transform() const { return transform_; }
  const ValueFunction& function() const { return function_; }
  const Synapse& synapse() const { return synapse_; }
  const SolverPtr& solver() const { return solver_; }
  /// Unset: solved.
  const std::optional<Eigen::MatrixXd>& decoders() const { return decoders_; }
  bool weights() const { return weights_; }
  const DistributionPtr& eval_points() const { return eval_points_; }
  std::size_t delay_steps() const { return delay_steps_; }
  const std::optional<LearningRule>& learning_rule() const { return learning_rule_; }
  const SourceLocation& location() const { return loc_; }
  /// The post for this connection's error signal, and the probe target for its weights.
  Endpoint learning_rule_input() const { return {Endpoint::Kind::learning_rule, name_, {}}; }
  // Implicit, as the ensemble's: a connection is a weights probe's target.
  operator Endpoint() const {  // NOLINT(google-explicit-constructor)
    return {Endpoint::Kind::connection, name_, {}};
  }

 private:
  friend class Network;  // include() renames a subnetwork's copies
  Endpoint pre_, post_;
  std::string name_;
  Transform transform_;
  ValueFunction function_;
  Synapse synapse_;
  SolverPtr solver_;
  std::optional<Eigen::MatrixXd> decoders_;
  bool weights_ = false;
  DistributionPtr eval_points_;
  std::size_t delay_steps_ = 0;
  std::optional<LearningRule> learning_rule_;
  SourceLocation loc_;
};

/// Which end of a connection with these end kinds cannot take `rule` ("pre" or "post"), or
/// nullptr: PES needs an ensemble or its neurons as pre, BCM and Oja neurons at both ends,
/// Voja an ensemble as post.
const char* learning_ends_problem(const LearningRule& rule, Endpoint::Kind pre,
                                  Endpoint::Kind post);
/// The message for learning_ends_problem's answer `end`.
std::string learning_ends_message(const LearningRule& rule, const std::string& end,
                                  const Endpoint& pre, const Endpoint& post);

class Probe {
 public:
  /// current: the neurons' input current J (bias, encoded input and direct neuron input), as
  /// Nengo's Neurons.input.
  enum class Attr { decoded, spikes, voltage, current, output, weights };
  /// Every attribute, in the order of the enum.
  static const std::vector<Attr>& all_attrs();
  /// The default attribute follows the target: decoded for an ensemble, spikes for neurons,
  /// output for a node, weights for a (learning) connection.
  Probe(std::string name, Endpoint target);
  const std::string& name() const { return name_; }
  Probe& attr(Attr a);
  Probe& synapse(Synapse s);
  Probe& sample_every(double seconds);  // > 0; a whole number of steps at build
  Probe& solver(SolverPtr s);
  Probe& location(SourceLocation loc) {
    loc_ = std::move(loc);
    return *this;
  }

  const Endpoint& target() const { return target_; }
  Attr attr() const { return attr_; }
  const Synapse& synapse() const { return synapse_; }
  const std::optional<double>& sample_every() const { return sample_every_; }
  const SolverPtr& solver() const { return solver_; }
  const SourceLocation& location() const { return loc_; }
  static std::string attr_name(Attr a);

 private:
  friend class Network;  // include() renames a subnetwork's copies
  std::string name_;
  Endpoint target_;
  Attr attr_;
  Synapse synapse_;
  std::optional<double> sample_every_;
  SolverPtr solver_;
  SourceLocation loc_;
};

/// A control metric of a probed response (the paper's rise time, overshoot, settling time,
/// steady-state error, IAE, ITAE and ISC; README "Control metrics"), computed from the probes
/// when a run ends and reported under `metrics.<name>`. Probe names and indices are checked
/// when the model is built.
class Metric {
 public:
  Metric(std::string name, std::string signal);
  const std::string& name() const { return name_; }
  /// Which value of the signal probe is the regulated response (default 0).
  Metric& index(std::size_t i) {
    index_ = i;
    return *this;
  }
  /// The probe holding the control signal, for the integral of squared control (ISC).
  Metric& control(std::string probe, std::size_t index = 0);
  Metric& reference(double r);  // finite; default 0
  Metric& band(double b);       // settling band, a fraction in (0, 1); default 0.05
  // the final fraction for the steady-state error, (0, 1]; default 0.1
  Metric& steady_fraction(double f);
  Metric& location(SourceLocation loc) {
    loc_ = std::move(loc);
    return *this;
  }

  const std::string& signal() const { return signal_; }
  std::size_t index() const { return index_; }
  const std::optional<std::string>& control() const { return control_; }
  std::size_t control_index() const { return control_index_; }
  /// Unset: the metric's own default (models::MetricOptions).
  const std::optional<double>& reference() const { return reference_; }
  const std::optional<double>& band() const { return band_; }
  const std::optional<double>& steady_fraction() const { return steady_fraction_; }
  const SourceLocation& location() const { return loc_; }

 private:
  friend class Network;  // include() renames a subnetwork's copies
  std::string name_, signal_;
  std::size_t index_ = 0;
  std::optional<std::string> control_;
  std::size_t control_index_ = 0;
  std::optional<double> reference_, band_, steady_fraction_;
  SourceLocation loc_;
};

/// What Network::ensemble_array made (Nengo's EnsembleArray): n_ensembles ensembles named
/// "<name>.0", "<name>.1", ... (Nengo's labels), fed by the passthrough node "<name>.input"
/// (ensemble i reads its values [i d, (i + 1) d)) and decoded into the passthrough node
/// "<name>.output", every one of those connections without a synapse, as Nengo's. The pointers
/// stay valid as the network grows; set the ensembles' parameters through them.
struct EnsembleArray {
  Endpoint input, output;
  std::vector<Ensemble*> ensembles;
};

/// Whether `name` is an object name: an identifier (a letter or '_', then letters, digits, '_'
/// or '-'), or identifiers joined by '.' whose parts after the first may start with a digit.
bool is_qualified_name(const std::string& name);

/// A model description. Object names are unique per kind (ensembles and nodes share one
/// namespace, since both can be connection ends); adding a duplicate throws. A name is an
/// identifier (a letter or '_', then letters, digits, '_' or '-'), or a qualified name such as
/// "arm.ctrl" or "ea.0" for an object of a subnetwork: identifiers joined by '.', where the
/// parts after the first may start with a digit.
class Network {
 public:
  explicit Network(std::uint64_t seed = 0) : seed_(seed) {}
  std::uint64_t seed() const { return seed_; }
  void set_seed(std::uint64_t s) { seed_ = s; }

  Ensemble& ensemble(std::string name, int n_neurons, int dimensions);
  Node& node(std::string name, NodeModelPtr model);
  /// Defaults: synapse Lowpass(0.005), transform 1, solver LstsqL2(0.1).
  Connection& connect(Endpoint pre, Endpoint post);
  Probe& probe(std::string name, Endpoint target);
  /// A control metric of the probe named `signal`.
  Metric& metric(std::string name, std::string signal);
  /// Adds a copy of every object of `sub` (Nengo's subnetwork), each named "<prefix>.<its
  /// name>", with the connections, probes and metrics renamed to match, so that the rest of
  /// the model refers to them by those qualified names. `sub`'s seed is not used: an object
  /// is seeded by its qualified name, so including a network never changes the numbers of the
  /// objects outside it. `prefix` is a name as above, unused by any ensemble, node or other
  /// subnetwork.
  void include(const std::string& prefix, const Network& sub);
  /// Nengo's EnsembleArray of n_ensembles ensembles of n_neurons neurons and `dimensions`
  /// dimensions each (see EnsembleArray).
  EnsembleArray ensemble_array(const std::string& name, int n_ensembles, int n_neurons,
                               int dimensions);
  /// The prefixes of the included subnetworks (and ensemble arrays).
  const std::unordered_set<std::string>& subnetworks() const { return subnetworks_; }

  const std::deque<Ensemble>& ensembles() const { return ensembles_; }
  const std::deque<Node>& nodes() const { return nodes_; }
  const std::deque<Connection>& connections() const { return connections_; }
  const std::deque<Probe>& probes() const { return probes_; }
  const std::deque<Metric>& metrics() const { return metrics_; }
  std::deque<Ensemble>& ensembles() { return ensembles_; }
  std::deque<Node>& nodes() { return nodes_; }
  std::deque<Connection>& connections() { return connections_; }
  std::deque<Probe>& probes() { return probes_; }
  std::deque<Metric>& metrics() { return metrics_; }

  /// By name, in constant time (a model of 100,000 nodes builds in linear time).
  const Ensemble* find_ensemble(const std::string& name) const;
  const Node* find_node(const std::string& name) const;
  std::optional<std::size_t> ensemble_index(const std::string& name) const;
  std::optional<std::size_t> node_index(const std::string& name) const;

 private:
  void check_new_name(const std::string& kind, const std::string& name) const;

  std::uint64_t seed_;
  std::deque<Ensemble> ensembles_;
  std::deque<Node> nodes_;
  std::deque<Connection> connections_;
  std::deque<Probe> probes_;
  std::deque<Metric> metrics_;
  // Name lookups; objects are added only through ensemble(), node(), probe() and metric().
  std::unordered_map<std::string, std::size_t> ensemble_at_, node_at_;
  std::unordered_set<std::string> probe_names_, metric_names_, subnetworks_;
};

}  // namespace nefsim::frontend
