#include "nefsim/frontend/network.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"
#include "nefsim/core/overloaded.hpp"

namespace nefsim::frontend {
namespace {

void require(bool ok, const std::string& object, const std::string& attr,
             const std::string& message) {
  if (!ok) throw ValidationError(object, attr, message);
}

template <class T>
void require_set(const std::shared_ptr<T>& p, const std::string& object, const std::string& attr) {
  require(p != nullptr, object, attr, "must be set (got null)");
}

/// Marks every proper prefix of a qualified name ("arm" and "arm.inner" of "arm.inner.a") as a
/// subnetwork's, so that no ensemble or node takes one of those names later.
void claim_prefixes(std::unordered_set<std::string>& subnetworks, const std::string& name) {
  for (std::size_t dot = name.find('.'); dot != std::string::npos; dot = name.find('.', dot + 1))
    subnetworks.insert(name.substr(0, dot));
}

}  // namespace

std::string SourceLocation::prefix() const {
  if (empty()) return {};
  std::string p = file + ":" + std::to_string(line) + ":" + std::to_string(col) + ": ";
  if (!path.empty()) p += path + ": ";
  return p;
}

Slice Slice::range(std::size_t start, std::size_t stop, std::size_t step) {
  if (step == 0) throw ValidationError("slice", "step", "must be >= 1 (got 0)");
  if (start >= stop)
    throw ValidationError(
        "slice", "range",
        "selects nothing (" + std::to_string(start) + ":" + std::to_string(stop) + ")");
  Slice s;
  s.interval = Range{start, stop, step};
  return s;
}

std::size_t Slice::last() const {
  if (interval)
    return interval->start +
           (interval->stop - 1 - interval->start) / interval->step * interval->step;
  return indices.empty() ? 0 : *std::max_element(indices.begin(), indices.end());
}

std::vector<std::size_t> Slice::expand() const {
  if (!interval) return indices;
  // Counted rather than stepped, so that a step near SIZE_MAX cannot wrap around.
  const std::size_t n = (interval->stop - 1 - interval->start) / interval->step + 1;
  std::vector<std::size_t> out(n);
  for (std::size_t k = 0; k < n; ++k) out[k] = interval->start + k * interval->step;
  return out;
}

std::string Slice::describe() const {
  if (all()) return {};
  if (interval)
    return "[" + std::to_string(interval->start) + ":" + std::to_string(interval->stop) +
           (interval->step == 1 ? "" : ":" + std::to_string(interval->step)) + "]";
  std::string out = "[";
  for (std::size_t i = 0; i < indices.size(); ++i) {
    if (i) out += ", ";
    out += std::to_string(indices[i]);
  }
  return out + "]";
}

std::string Endpoint::describe() const {
  const char* suffix = kind == Kind::neurons         ? ".neurons"
                       : kind == Kind::learning_rule ? ".learning_rule"
                                                     : "";
  return name + suffix + slice.describe();
}

Transform Transform::diag(Eigen::VectorXd d) {
  Transform t;
  t.kind = Kind::diagonal;
  t.diagonal = std::move(d);
  return t;
}

Transform Transform::matrix(Eigen::MatrixXd m) {
  Transform t;
  t.kind = Kind::dense;
  t.dense = std::move(m);
  return t;
}

Transform Transform::designed(TransformDesignPtr d) {
  require_set(d, "transform", "design");
  Transform t;
  t.kind = Kind::designed;
  t.design = std::move(d);
  return t;
}

Transform Transform::random_sparse(RandomSparse r) {
  require(r.p >= 0 && r.p <= 1, "random_sparse transform", "p",
          "must be a probability in [0, 1] (got " + format_number(r.p) + ")");
  require_set(r.weight, "random_sparse transform", "weight");
  Transform t;
  t.kind = Kind::random_sparse;
  t.random = std::make_shared<const RandomSparse>(std::move(r));
  return t;
}

Transform Transform::sparse_matrix(Eigen::SparseMatrix<double> m) {
  Transform t;
  t.kind = Kind::sparse;
  t.sparse.swap(m);  // Eigen 3.4's SparseMatrix has no move assignment
  return t;
}

std::optional<std::size_t> Transform::size_in() const {
  switch (kind) {
    case Kind::scalar: return std::nullopt;
    case Kind::diagonal: return static_cast<std::size_t>(diagonal.size());
    case Kind::dense: return static_cast<std::size_t>(dense.cols());
    case Kind::sparse: return static_cast<std::size_t>(sparse.cols());
    case Kind::designed: return design->size_in();
    case Kind::random_sparse: return std::nullopt;
  }
  return std::nullopt;
}

std::optional<std::size_t> Transform::size_out() const {
  switch (kind) {
    case Kind::scalar: return std::nullopt;
    case Kind::diagonal: return static_cast<std::size_t>(diagonal.size());
    case Kind::dense: return static_cast<std::size_t>(dense.rows());
    case Kind::sparse: return static_cast<std::size_t>(sparse.rows());
    case Kind::designed: return design->size_out();
    case Kind::random_sparse: return std::nullopt;
  }
  return std::nullopt;
}

std::string Transform::describe() const {
  switch (kind) {
    case Kind::scalar: return format_number(scalar);
    case Kind::diagonal: return "diagonal(" + std::to_string(diagonal.size()) + ")";
    case Kind::dense:
      return "matrix(" + std::to_string(dense.rows()) + "x" + std::to_string(dense.cols()) + ")";
    case Kind::sparse:
      return "sparse(" + std::to_string(sparse.rows()) + "x" + std::to_string(sparse.cols()) + ")";
    case Kind::designed: return design->describe();
    case Kind::random_sparse:
      return "random_sparse(p " + format_number(random->p) + ", weight " +
             random->weight->describe() + ")";
  }
  return {};
}

// ---------------------------------------------------------------------------------- Ensemble

template <class T>
Ensemble& Ensemble::set(std::shared_ptr<const T>& member, std::shared_ptr<const T> value,
                        const char* attr) {
  require_set(value, "ensemble '" + name_ + "'", attr);
  member = std::move(value);
  return *this;
}

Ensemble::Ensemble(std::string name, int n_neurons_value, int dimensions_value)
    : name_(std::move(name)),
      neuron_(std::make_shared<Lif>()),
      encoders_(std::make_shared<UniformHypersphere>(true)),
      intercepts_(std::make_shared<Uniform>(-1.0, 1.0)),
      max_rates_(std::make_shared<Uniform>(200.0, 400.0)),
      eval_points_(std::make_shared<UniformHypersphere>(false)) {
  require(!name_.empty(), "ensemble", "name", "must not be empty");
  n_neurons(n_neurons_value);
  dimensions(dimensions_value);
}

Ensemble& Ensemble::n_neurons(int n) {
  require(n >= 1, "ensemble '" + name_ + "'", "n_neurons",
          "must be >= 1 (got " + std::to_string(n) + ")");
  n_neurons_ = static_cast<std::size_t>(n);
  return *this;
}

Ensemble& Ensemble::dimensions(int d) {
  require(d >= 1, "ensemble '" + name_ + "'", "dimensions",
          "must be >= 1 (got " + std::to_string(d) + ")");
  dimensions_ = static_cast<std::size_t>(d);
  return *this;
}

Ensemble& Ensemble::radius(double r) {
  require(std::isfinite(r) && r > 0, "ensemble '" + name_ + "'", "radius",
          "must be > 0 and finite (got " + format_number(r) + ")");
  radius_ = r;
  return *this;
}

Ensemble& Ensemble::neuron(NeuronTypePtr t) { return set(neuron_, std::move(t), "neuron"); }

Ensemble& Ensemble::encoders(DistributionPtr d) { return set(encoders_, std::move(d), "encoders"); }

Ensemble& Ensemble::intercepts(DistributionPtr d) {
  set(intercepts_, std::move(d), "intercepts");
  tuning_set_ = true;
  return *this;
}

Ensemble& Ensemble::max_rates(DistributionPtr d) {
  set(max_rates_, std::move(d), "max_rates");
  tuning_set_ = true;
  return *this;
}

Ensemble& Ensemble::gain(DistributionPtr d) { return set(gain_, std::move(d), "gain"); }

Ensemble& Ensemble::bias(DistributionPtr d) { return set(bias_, std::move(d), "bias"); }

Ensemble& Ensemble::eval_points(DistributionPtr d) {
  return set(eval_points_, std::move(d), "eval_points");
}

Ensemble& Ensemble::n_eval_points(int n) {
  require(n >= 1, "ensemble '" + name_ + "'", "n_eval_points",
          "must be >= 1 (got " + std::to_string(n) + ")");
  n_eval_points_ = static_cast<std::size_t>(n);
  return *this;
}

Ensemble& Ensemble::initial_state(const std::string& variable, DistributionPtr d) {
  require(!variable.empty(), "ensemble '" + name_ + "'", "initial_state",
          "a state variable's name must not be empty");
  require_set(d, "ensemble '" + name_ + "'", "initial_state");
  initial_state_[variable] = std::move(d);
  return *this;
}

Ensemble& Ensemble::seed(std::uint64_t s) {
  seed_ = s;
  return *this;
}

Ensemble& Ensemble::noise(NodeModelPtr model) {
  const std::string obj = "ensemble '" + name_ + "'";
  require_set(model, obj, "noise");
  require(model->size_in() == 0, obj, "noise",
          "must take no input (" + model->describe() + " takes " +
              std::to_string(model->size_in()) + ")");
  require(model->size_out() == n_neurons_, obj, "noise",
          "must give one value per neuron, " + std::to_string(n_neurons_) + " (" +
              model->describe() + " gives " + std::to_string(model->size_out()) + ")");
  noise_ = std::move(model);
  return *this;
}

std::size_t Ensemble::n_eval_points() const {
  if (n_eval_points_) return *n_eval_points_;
  // Nengo's default_n_eval_points: enough points per dimension, and at least twice the
  // number of neurons so that the least-squares problem is overdetermined.
  const std::size_t per_dim = std::clamp<std::size_t>(500 * dimensions_, 750, 2500);
  return std::max(per_dim, 2 * n_neurons_);
}

// -------------------------------------------------------------------------------------- Node

Node::Node(std::string name, NodeModelPtr model)
    : name_(std::move(name)), model_(std::move(model)) {
  require(!name_.empty(), "node", "name", "must not be empty");
  require_set(model_, "node '" + name_ + "'", "output");
}

// -------------------------------------------------------------------------------- Connection

Connection::Connection(Endpoint pre, Endpoint post)
    : pre_(std::move(pre)),
      post_(std::move(post)),
      synapse_(Synapse::lowpass(0.005)),
      solver_(std::make_shared<LstsqL2>(0.1)) {}

std::string Connection::label() const {
  return name_.empty() ? pre_.describe() + " -> " + post_.describe() : name_;
}

Connection& Connection::name(std::string n) {
  name_ = std::move(n);
  return *this;
}

Connection& Connection::transform(Transform t) {
  const std::string obj = "connection '" + label() + "'";
  switch (t.kind) {
    case Transform::Kind::scalar:
      require(std::isfinite(t.scalar), obj, "transform",
              "must be finite (got " + format_number(t.scalar) + ")");
      break;
    case Transform::Kind::diagonal:
      require(t.diagonal.size() > 0 && t.diagonal.allFinite(), obj, "transform",
              "a diagonal transform must be non-empty and finite");
      break;
    case Transform::Kind::dense:
      require(t.dense.size() > 0 && t.dense.allFinite(), obj, "transform",
              "a matrix transform must be non-empty and finite");
      break;
    // Transform::designed refuses a null design, random_sparse a bad p; the build samples it
    case Transform::Kind::designed:
    case Transform::Kind::random_sparse: break;
    case Transform::Kind::sparse: {
      bool finite = true;
      for (int k = 0; k < t.sparse.outerSize(); ++k)
        for (Eigen::SparseMatrix<double>::InnerIterator it(t.sparse, k); it; ++it)
          finite = finite && std::isfinite(it.value());
      require(t.sparse.rows() > 0 && t.sparse.cols() > 0 && finite, obj, "transform",
              "a sparse transform must have a non-empty shape and finite values");
      break;
    }
  }
  transform_ = std::move(t);
  return *this;
}

Connection& Connection::function(ValueFunction f) {
  function_ = std::move(f);
  return *this;
}

Connection& Connection::synapse(Synapse s) {
  synapse_ = std::move(s);
  return *this;
}

Connection& Connection::solver(SolverPtr s) {
  require_set(s, "connection '" + label() + "'", "solver");
  solver_ = std::move(s);
  return *this;
}

Connection& Connection::decoders(Eigen::MatrixXd d) {
  const std::string obj = "connection '" + label() + "'";
  require(d.size() > 0, obj, "decoders",
          "must be a non-empty matrix (pre neurons x output values), got " +
              std::to_string(d.rows()) + "x" + std::to_string(d.cols()));
  require(d.allFinite(), obj, "decoders", "must be finite");
  decoders_ = std::move(d);
  return *this;
}

Connection& Connection::weights(bool full) {
  weights_ = full;
  return *this;
}

Connection& Connection::eval_points(DistributionPtr d) {
  require_set(d, "connection '" + label() + "'", "eval_points");
  eval_points_ = std::move(d);
  return *this;
}

Connection& Connection::delay_steps(int steps) {
  // A delay line holds every step in flight; ten million steps (hours at dt 1 ms) is more
  // than any model needs and still fits in memory for a small post.
  require(steps >= 0 && steps <= 10'000'000, "connection '" + label() + "'", "delay_steps",
          "must be between 0 and 10000000 (got " + std::to_string(steps) + ")");
  delay_steps_ = static_cast<std::size_t>(steps);
  return *this;
}

Connection& Connection::learning_rule(LearningRule rule) {
  const std::string obj = "connection '" + label() + "'";
  if (const char* why = learning_ends_problem(rule, pre_.kind, post_.kind))
    throw ValidationError(obj, "learning_rule", learning_ends_message(rule, why, pre_, post_));
  try {
    // Made again, so a rule built field by field is checked as one made by make().
    learning_rule_ = std::visit(
        Overloaded{
            [](const Pes& r) -> LearningRule { return Pes::make(r.learning_rate, r.pre_synapse); },
            [](const Bcm& r) -> LearningRule {
              return Bcm::make(r.learning_rate, r.pre_synapse, r.post_synapse, r.theta_synapse);
            },
            [](const Oja& r) -> LearningRule {
              return Oja::make(r.learning_rate, r.pre_synapse, r.post_synapse, r.beta);
            },
            [](const Voja& r) -> LearningRule {
              return Voja::make(r.learning_rate, r.post_synapse);
            }},
        rule);
  } catch (const ValidationError& e) {
    throw ValidationError(obj, "learning_rule." + e.attr(), e.message());
  }
  return *this;
}

const char* learning_ends_problem(const LearningRule& rule, Endpoint::Kind pre,
                                  Endpoint::Kind post) {
  if (learns_encoders(rule)) return post == Endpoint::Kind::ensemble ? nullptr : "post";
  if (takes_error(rule))
    return pre == Endpoint::Kind::ensemble || pre == Endpoint::Kind::neurons ? nullptr : "pre";
  if (pre != Endpoint::Kind::neurons) return "pre";
  if (post != Endpoint::Kind::neurons) return "post";
  return nullptr;
}

std::string learning_ends_message(const LearningRule& rule, const std::string& end,
                                  const Endpoint& pre, const Endpoint& post) {
  if (learns_encoders(rule))
    return "Voja learns the post ensemble's encoders, so post must be an ensemble (got '" +
           post.describe() + "')";
  if (takes_error(rule))
    return "PES learns decoders, so pre must be an ensemble's decoded value or its neurons "
           "(got '" +
           pre.describe() + "')";
  return rule_name(rule) + " learns neuron-to-neuron weights, so " + end +
         " must be an ensemble's neurons (got '" + (end == "pre" ? pre : post).describe() + "')";
}

// ------------------------------------------------------------------------------------- Probe

Probe::Probe(std::string name, Endpoint target)
    : name_(std::move(name)), target_(std::move(target)) {
  require(!name_.empty(), "probe", "name", "must not be empty");
  switch (target_.kind) {
    case Endpoint::Kind::ensemble: attr_ = Attr::decoded; break;
    case Endpoint::Kind::neurons: attr_ = Attr::spikes; break;
    case Endpoint::Kind::node: attr_ = Attr::output; break;
    case Endpoint::Kind::connection: attr_ = Attr::weights; break;
    case Endpoint::Kind::learning_rule:
      throw ValidationError(
          "probe '" + name_ + "'", "target",
          "'" + target_.describe() + "' is an error input; probe the error's source instead");
  }
  solver_ = std::make_shared<LstsqL2>(0.1);
}

const std::vector<Probe::Attr>& Probe::all_attrs() {
  static const std::vector<Attr> all{Attr::decoded, Attr::spikes, Attr::voltage,
                                     Attr::current, Attr::output, Attr::weights};
  return all;
}

std::string Probe::attr_name(Attr a) {
  switch (a) {
    case Attr::decoded: return "decoded";
    case Attr::spikes: return "spikes";
    case Attr::voltage: return "voltage";
    case Attr::current: return "current";
    case Attr::output: return "output";
    case Attr::weights: return "weights";
  }
  return {};
}

Probe& Probe::attr(Attr a) {
  const bool ok = (target_.kind == Endpoint::Kind::ensemble && a == Attr::decoded) ||
                  (target_.kind == Endpoint::Kind::neurons &&
                   (a == Attr::spikes || a == Attr::voltage || a == Attr::current)) ||
                  (target_.kind == Endpoint::Kind::node && a == Attr::output) ||
                  (target_.kind == Endpoint::Kind::connection && a == Attr::weights);
  require(
      ok, "probe '" + name_ + "'", "attr",
      std::string("'") + attr_name(a) + "' cannot be probed on '" + target_.describe() +
          "' (an ensemble has 'decoded', its .neurons 'spikes', 'voltage' and 'current', a node "
          "'output', "
          "a learning connection 'weights')");
  attr_ = a;
  return *this;
}

Probe& Probe::synapse(Synapse s) {
  synapse_ = std::move(s);
  return *this;
}

Probe& Probe::sample_every(double seconds) {
  require(std::isfinite(seconds) && seconds > 0, "probe '" + name_ + "'", "sample_every",
          "must be > 0 (got " + format_number(seconds) + ")");
  sample_every_ = seconds;
  return *this;
}

Probe& Probe::solver(SolverPtr s) {
  require_set(s, "probe '" + name_ + "'", "solver");
  solver_ = std::move(s);
  return *this;
}

// ------------------------------------------------------------------------------------ Metric

Metric::Metric(std::string name, std::string signal)
    : name_(std::move(name)), signal_(std::move(signal)) {
  if (signal_.empty()) throw ValidationError("metric '" + name_ + "'", "signal", "names no probe");
}

Metric& Metric::control(std::string probe, std::size_t index) {
  if (probe.empty()) throw ValidationError("metric '" + name_ + "'", "control", "names no probe");
  control_ = std::move(probe);
  control_index_ = index;
  return *this;
}

Metric& Metric::reference(double r) {
  if (!std::isfinite(r))
    throw ValidationError("metric '" + name_ + "'", "reference",
                          "must be finite (got " + format_number(r) + ")");
  reference_ = r;
  return *this;
}

Metric& Metric::band(double b) {
  if (!(b > 0 && b < 1))
    throw ValidationError("metric '" + name_ + "'", "band",
                          "must be in (0, 1), e.g. 0.05 for a 5 % band");
  band_ = b;
  return *this;
}

Metric& Metric::steady_fraction(double f) {
  if (!(f > 0 && f <= 1))
    throw ValidationError("metric '" + name_ + "'", "steady_fraction", "must be in (0, 1]");
  steady_fraction_ = f;
  return *this;
}

// ----------------------------------------------------------------------------------- Network

void Network::check_new_name(const std::string& kind, const std::string& name) const {
  if (!is_qualified_name(name))
    throw ValidationError(kind + " '" + name + "'", "name",
                          "must start with a letter or '_' and hold only letters, digits, '_' "
                          "and '-' ('.' joins a subnetwork's name to its objects' names)");
  if (kind == "probe") {
    if (probe_names_.count(name))
      throw ValidationError("probe '" + name + "'", "name",
                            "a probe with this name already exists");
    return;
  }
  if (kind == "metric") {
    if (metric_names_.count(name))
      throw ValidationError("metric '" + name + "'", "name",
                            "a metric with this name already exists");
    return;
  }
  if (ensemble_at_.count(name) || node_at_.count(name))
    throw ValidationError(kind + " '" + name + "'", "name",
                          "an ensemble or node with this name already exists");
  if (subnetworks_.count(name))
    throw ValidationError(kind + " '" + name + "'", "name",
                          "a subnetwork with this name already exists");
  // "a.noise" cannot be made beside an ensemble "a": the names under "a." are a subnetwork's
  // (or, for the builder, its ensemble noise's).
  for (std::size_t dot = name.find('.'); dot != std::string::npos; dot = name.find('.', dot + 1))
    if (const std::string part = name.substr(0, dot);
        ensemble_at_.count(part) || node_at_.count(part))
      throw ValidationError(
          kind + " '" + name + "'", "name",
          "'" + part + "' is an ensemble or node, so no name may start with '" + part + ".'");
}

Ensemble& Network::ensemble(std::string name, int n_neurons, int dimensions) {
  check_new_name("ensemble", name);
  Ensemble& e = ensembles_.emplace_back(name, n_neurons, dimensions);
  claim_prefixes(subnetworks_, name);
  ensemble_at_.emplace(std::move(name), ensembles_.size() - 1);
  return e;
}

Node& Network::node(std::string name, NodeModelPtr model) {
  check_new_name("node", name);
  Node& n = nodes_.emplace_back(name, std::move(model));
  claim_prefixes(subnetworks_, name);
  node_at_.emplace(std::move(name), nodes_.size() - 1);
  return n;
}

Connection& Network::connect(Endpoint pre, Endpoint post) {
  return connections_.emplace_back(std::move(pre), std::move(post));
}

Probe& Network::probe(std::string name, Endpoint target) {
  check_new_name("probe", name);
  probe_names_.insert(name);
  return probes_.emplace_back(std::move(name), std::move(target));
}

Metric& Network::metric(std::string name, std::string signal) {
  check_new_name("metric", name);
  metric_names_.insert(name);
  return metrics_.emplace_back(std::move(name), std::move(signal));
}

std::optional<std::size_t> Network::ensemble_index(const std::string& name) const {
  const auto it = ensemble_at_.find(name);
  return it == ensemble_at_.end() ? std::nullopt : std::optional(it->second);
}

std::optional<std::size_t> Network::node_index(const std::string& name) const {
  const auto it = node_at_.find(name);
  return it == node_at_.end() ? std::nullopt : std::optional(it->second);
}

const Ensemble* Network::find_ensemble(const std::string& name) const {
  const auto i = ensemble_index(name);
  return i ? &ensembles_[*i] : nullptr;
}

const Node* Network::find_node(const std::string& name) const {
  const auto i = node_index(name);
  return i ? &nodes_[*i] : nullptr;
}

}  // namespace nefsim::frontend
