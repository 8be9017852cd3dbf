// Subnetworks and ensemble arrays: ways of adding many objects at once, under qualified names
// ("arm.ctrl", "ea.0"). Both only add ordinary objects, so the builder and the backends know
// nothing of them; a name's seed is derived from its qualified name, like any other's.

#include <cctype>
#include <string>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/memory.hpp"
#include "nefsim/frontend/network.hpp"

namespace nefsim::frontend {
namespace {

bool name_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
}

}  // namespace

bool is_qualified_name(const std::string& name) {
  if (name.empty() || !(std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_'))
    return false;
  bool part_empty = false;  // the part after the last '.' has no character yet
  for (const char c : name) {
    if (c == '.') {
      if (part_empty) return false;
      part_empty = true;
    } else if (name_char(c)) {
      part_empty = false;
    } else {
      return false;
    }
  }
  return !part_empty;
}

void Network::include(const std::string& prefix, const Network& sub) {
  if (!is_qualified_name(prefix))
    throw ValidationError("subnetwork '" + prefix + "'", "name",
                          "must start with a letter or '_' and hold only letters, digits, '_' "
                          "and '-'");
  if (ensemble_at_.count(prefix) || node_at_.count(prefix) || subnetworks_.count(prefix))
    throw ValidationError("subnetwork '" + prefix + "'", "name",
                          "an ensemble, node or subnetwork with this name already exists");
  const auto qualified = [&](const std::string& name) { return prefix + "." + name; };
  const auto endpoint = [&](Endpoint e) {
    e.name = qualified(e.name);
    return e;
  };
  subnetworks_.insert(prefix);
  for (const std::string& s : sub.subnetworks_) subnetworks_.insert(qualified(s));
  // Ensembles and nodes: copies under their qualified names, in the shared namespace.
  const auto add_named = [&](const auto& from, auto& to, auto& index_of, const char* kind) {
    for (const auto& object : from) {
      const std::string name = qualified(object.name_);
      check_new_name(kind, name);
      to.emplace_back(object).name_ = name;
      index_of.emplace(name, to.size() - 1);
    }
  };
  add_named(sub.ensembles_, ensembles_, ensemble_at_, "ensemble");
  add_named(sub.nodes_, nodes_, node_at_, "node");
  for (const Connection& c : sub.connections_) {
    Connection& copy = connections_.emplace_back(c);
    copy.pre_ = endpoint(c.pre_);
    copy.post_ = endpoint(c.post_);
    if (!c.name_.empty()) copy.name_ = qualified(c.name_);
  }
  for (const Probe& p : sub.probes_) {
    const std::string name = qualified(p.name_);
    check_new_name("probe", name);
    Probe& copy = probes_.emplace_back(p);
    copy.name_ = name;
    copy.target_ = endpoint(p.target_);
    probe_names_.insert(name);
  }
  for (const Metric& m : sub.metrics_) {
    const std::string name = qualified(m.name_);
    check_new_name("metric", name);
    Metric& copy = metrics_.emplace_back(m);
    copy.name_ = name;
    copy.signal_ = qualified(m.signal_);
    if (m.control_) copy.control_ = qualified(*m.control_);
    metric_names_.insert(name);
  }
}

EnsembleArray Network::ensemble_array(const std::string& name, int n_ensembles, int n_neurons,
                                      int dimensions) {
  const std::string obj = "ensemble array '" + name + "'";
  if (n_ensembles < 1)
    throw ValidationError(obj, "n_ensembles",
                          "must be >= 1 (got " + std::to_string(n_ensembles) + ")");
  if (dimensions < 1)
    throw ValidationError(obj, "dimensions",
                          "must be >= 1 (got " + std::to_string(dimensions) + ")");
  if (!is_qualified_name(name))
    throw ValidationError(obj, "name",
                          "must start with a letter or '_' and hold only letters, digits, '_' "
                          "and '-'");
  if (ensemble_at_.count(name) || node_at_.count(name) || subnetworks_.count(name))
    throw ValidationError(obj, "name",
                          "an ensemble, node or subnetwork with this name already exists");
  // Each member costs an ensemble, two connections and their names before anything is built,
  // so a mistyped count is refused here rather than by the out-of-memory killer.
  require_memory(static_cast<double>(n_ensembles) *
                     static_cast<double>(sizeof(Ensemble) + 2 * sizeof(Connection)),
                 obj + " of " + std::to_string(n_ensembles) + " ensembles");
  // Ensemble i's values are input[i d : (i + 1) d]; the sizes are checked above, so the
  // product fits the int sizes the ensembles are made with.
  const auto d = static_cast<std::size_t>(dimensions);
  const std::size_t size = static_cast<std::size_t>(n_ensembles) * d;
  EnsembleArray out;
  out.input = node(name + ".input", passthrough_node(size));
  out.output = node(name + ".output", passthrough_node(size));
  subnetworks_.insert(name);
  for (std::size_t i = 0; i < static_cast<std::size_t>(n_ensembles); ++i) {
    Ensemble& e = ensemble(name + "." + std::to_string(i), n_neurons, dimensions);
    const Slice part = Slice::range(i * d, (i + 1) * d);
    connect(out.input[part], e).synapse(Synapse::none());
    connect(e, out.output[part]).synapse(Synapse::none());
    out.ensembles.push_back(&e);
  }
  return out;
}

}  // namespace nefsim::frontend
