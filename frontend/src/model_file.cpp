// The model-file loader: YAML (read by yaml-cpp) into a Network and run settings, one reader
// per object kind. The schema is documented in docs/model-files.md; typed reads that carry
// error locations are in yaml_values.cpp, the schema's value types in model_values.cpp.
// Values are checked by the frontend setters and core constructors, whose ValidationErrors
// are relocated to the offending field.

#include "nefsim/frontend/model_file.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <sstream>
#include <vector>

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>

#include "expression_values.hpp"
#include "model_values.hpp"
#include "node_params.hpp"
#include "process_values.hpp"
#include "yaml_overrides.hpp"
#include "yaml_values.hpp"

namespace nefsim::frontend {
namespace {

using yaml::Fields;
using yaml::Value;

/// The items of a top-level list; an empty key ("probes:") is an empty list.
std::vector<Value> section(const Fields& f, const std::string& key) {
  const auto v = f.get(key);
  if (!v || yaml::is_null(*v)) return {};
  return yaml::read_list(*v);
}

/// Names already used in one namespace, and where they were declared.
using Names = std::map<std::string, SourceLocation>;

/// Reads the required name, checks that it is new in `names` and makes the messages about
/// the object mention it ("ensemble 'a': ...").
std::string read_name(Fields& f, const std::string& kind, Names& names) {
  const Value v = f.require("name");
  std::string name = yaml::read_string(v);
  if (name.find('.') != std::string::npos)
    v.fail(
        "'.' joins a subnetwork's name to its objects' names ('arm.ctrl'), so a name written "
        "here cannot hold one");
  if (const auto it = names.find(name); it != names.end())
    v.fail("duplicate name '" + name + "' (already used at line " +
           std::to_string(it->second.line) + ", " + it->second.path + ")");
  names.emplace(name, f.self().location());
  f.set_owner(kind + " '" + name + "'");
  return name;
}

/// {sine: {frequency, amplitude, phase, offset}} or {step: {time, before, after}}.
NodeModelPtr time_function(const std::string& kind, const Value& arg) {
  const Fields p(arg);
  const auto optional = [&](const std::string& key, double fallback) {
    const auto x = p.get(key);
    return x ? yaml::read_double(*x) : fallback;
  };
  if (kind == "sine") {
    p.check_known({"frequency", "amplitude", "phase", "offset"});
    const double frequency = yaml::read_double(p.require("frequency"));
    const double amplitude = optional("amplitude", 1.0), phase = optional("phase", 0.0),
                 offset = optional("offset", 0.0);
    return p.guard([&] { return sine_node(frequency, amplitude, phase, offset); });
  }
  p.check_known({"time", "before", "after"});
  const double time = yaml::read_double(p.require("time"));
  const double before = optional("before", 0.0), after = optional("after", 1.0);
  return p.guard([&] { return step_node(time, before, after); });
}

/// What a node computes, from its `output` and `size_in` keys: a constant, a function of
/// time, a process (process_values.hpp), a named function of its input, an expression, or
/// (output omitted) a passthrough.
NodeModelPtr frontend_node_model(const Fields& f) {
  const auto size_in_value = f.get("size_in");
  std::optional<std::size_t> size_in;
  if (size_in_value) {
    const int n = yaml::read_int(*size_in_value);
    if (n < 1) size_in_value->fail("must be >= 1 (got " + std::to_string(n) + ")");
    size_in = static_cast<std::size_t>(n);
  }
  const auto output = f.get("output");
  if (!output) {
    if (!size_in) f.self().fail("needs an 'output' or, for a passthrough node, a 'size_in'");
    return f.self().guard([&] { return passthrough_node(*size_in); });
  }
  const Value& v = *output;
  // Constants and functions of time take no input, so a size_in there is a mistake.
  const auto without_input = [&] {
    if (size_in)
      size_in_value->fail("only a function output or a passthrough node (no output) takes input");
  };
  if (v.node.IsScalar() || v.node.IsSequence()) {
    without_input();
    const Eigen::VectorXd value = v.node.IsScalar()
                                      ? Eigen::VectorXd::Constant(1, yaml::read_double(v))
                                      : yaml::read_vector(v);
    return v.guard([&] { return constant_node(value); });
  }
  std::vector<std::string> kinds{"sine", "step", "function", "expr"};
  const std::vector<std::string>& processes = yaml::process_kinds();
  kinds.insert(kinds.end(), processes.begin(), processes.end());
  if (!v.node.IsMap())
    v.fail("expected a number, a list of numbers or a mapping with one key (" + join(kinds) +
           "), got " + yaml::describe(v.node));
  if (yaml::is_expression(v)) return yaml::read_expression_node(v, size_in_value);
  const auto [kind, arg] = yaml::single_entry(v, kinds, "node output");
  if (kind != "function") {
    without_input();
    if (kind == "sine" || kind == "step") return time_function(kind, arg);
    return yaml::read_process(kind, arg);
  }
  if (!size_in) f.self().fail("a function output needs 'size_in', the size of its input");
  const ValueFunction fn = yaml::read_function(arg);
  return arg.guard([&] {
    return function_node(
        *size_in, fn.size_out(*size_in),
        [fn](double, std::span<const double> in, std::span<double> out) { fn.fn(in, out); },
        fn.name);
  });
}

/// {pes: {learning_rate: 1.0e-4, pre_synapse: 0.005}},
/// {bcm: {learning_rate: 1.0e-9, pre_synapse: 0.005, post_synapse: 0.005, theta_synapse: 1.0}}
/// {oja: {learning_rate: 1.0e-6, beta: 1.0, pre_synapse: 0.005, post_synapse: 0.005}} or
/// {voja: {learning_rate: 1.0e-2, post_synapse: 0.005}}, every
/// field optional (Nengo's defaults; an unset post_synapse is the pre_synapse).
LearningRule read_learning_rule(const Value& v) {
  const auto [kind, arg] = yaml::single_entry(v, {"pes", "bcm", "oja", "voja"}, "learning rule");
  if (kind == "voja") {
    Voja rule;
    if (yaml::is_null(arg)) return rule;
    const Fields p(arg);
    p.check_known({"learning_rate", "post_synapse"});
    double rate = rule.learning_rate;
    if (const auto x = p.get("learning_rate")) rate = yaml::read_double(*x);
    if (const auto x = p.get("post_synapse")) rule.post_synapse = yaml::read_synapse(*x);
    return p.guard([&]() -> LearningRule { return Voja::make(rate, rule.post_synapse); });
  }
  if (kind == "pes") {
    Pes rule;
    if (yaml::is_null(arg)) return rule;
    const Fields p(arg);
    p.check_known({"learning_rate", "pre_synapse"});
    double rate = rule.learning_rate;
    if (const auto x = p.get("learning_rate")) rate = yaml::read_double(*x);
    if (const auto x = p.get("pre_synapse")) rule.pre_synapse = yaml::read_synapse(*x);
    return p.guard([&] { return Pes::make(rate, rule.pre_synapse); });
  }
  const bool bcm = kind == "bcm";
  const Bcm bcm_defaults;
  const Oja oja_defaults;
  double rate = bcm ? bcm_defaults.learning_rate : oja_defaults.learning_rate;
  double beta = oja_defaults.beta;
  Synapse pre = bcm_defaults.pre_synapse, theta = bcm_defaults.theta_synapse;
  std::optional<Synapse> post;
  if (!yaml::is_null(arg)) {
    const Fields p(arg);
    if (bcm) p.check_known({"learning_rate", "pre_synapse", "post_synapse", "theta_synapse"});
    else p.check_known({"learning_rate", "beta", "pre_synapse", "post_synapse"});
    if (const auto x = p.get("learning_rate")) rate = yaml::read_double(*x);
    if (const auto x = p.get("pre_synapse")) pre = yaml::read_synapse(*x);
    if (const auto x = p.get("post_synapse")) post = yaml::read_synapse(*x);
    if (const auto x = p.get("theta_synapse")) theta = yaml::read_synapse(*x);
    if (const auto x = p.get("beta")) beta = yaml::read_double(*x);
    return p.guard([&]() -> LearningRule {
      if (bcm) return Bcm::make(rate, pre, post, theta);
      return Oja::make(rate, pre, post, beta);
    });
  }
  if (bcm) return Bcm::make(rate, pre, post, theta);
  return Oja::make(rate, pre, post, beta);
}

Probe::Attr read_attr(const Value& v) {
  const std::vector<Probe::Attr>& attrs = Probe::all_attrs();
  std::vector<std::string> names;
  names.reserve(attrs.size());
  for (const auto a : attrs) names.push_back(Probe::attr_name(a));
  const std::string text = yaml::read_string(v);
  yaml::check_choice(v, text, names, "probe attribute");
  return attrs[static_cast<std::size_t>(std::find(names.begin(), names.end(), text) -
                                        names.begin())];
}

/// The whole file; throws nefsim::Error naming it when it cannot be read.
std::string read_text(const std::string& path);
/// parse_model_text for a file that `including` (outermost first) include.
ModelFile parse_model(const std::string& text, const std::string& file_name,
                      const NodeModelRegistry& registry, std::vector<Override> overrides,
                      std::vector<std::string> including);

class Loader {
 public:
  /// `including`: the files that include this one, outermost first (a cycle is refused);
  /// `forwarded`: overrides for its subnetworks' files, by include entry.
  Loader(const std::string& file, const NodeModelRegistry& registry,
         std::vector<std::string> including, std::map<std::size_t, std::vector<Override>> forwarded)
      : file_(file),
        registry_(registry),
        including_(std::move(including)),
        forwarded_(std::move(forwarded)) {}

  ModelFile load(const YAML::Node& root) {
    const Fields f(Value{root, &file_, root.Mark(), "", ""});
    refuse_sweep_spec(f);
    f.check_known({"seed", "dt", "duration", "networks", "nodes", "ensembles", "connections",
                   "probes", "metrics"});
    ModelFile out;
    out.path = file_;
    if (const auto v = f.get("seed")) network_.set_seed(yaml::read_uint64(*v));
    if (const auto v = f.get("dt")) out.run.dt = yaml::read_positive(*v);
    if (const auto v = f.get("duration")) out.run.duration = yaml::read_positive(*v);
    // Subnetworks first, so that everything in this file may name their objects.
    const std::vector<Value> networks = section(f, "networks");
    for (std::size_t i = 0; i < networks.size(); ++i) subnetwork(networks[i], i);
    // Connections and probes name nodes and ensembles, so those come first whatever the
    // order of the keys in the file.
    // Node models may name other nodes (an LQR names its plant), so every node is declared
    // before any is made, and each is made when first needed.
    const std::vector<Value> nodes = section(f, "nodes");
    for (const Value& v : nodes) declare_node(v);
    for (const auto& name : make_order()) node_model(name);
    for (const auto& name : node_order_)
      network_.node(name, made_.at(name)).location(declared_.at(name).self().location());
    for (const Value& v : section(f, "ensembles")) ensemble(v);
    largest_ = largest_object();
    for (const Value& v : section(f, "connections")) connection(v);
    check_learning_rule_posts();
    for (const Value& v : section(f, "probes")) probe(v);
    for (const Value& v : section(f, "metrics")) metric(v);
    out.network = std::move(network_);
    return out;
  }

 private:
  /// A sweep spec given where a model file belongs gets a message that says so, rather than
  /// "unknown key 'model'".
  void refuse_sweep_spec(const Fields& f) const {
    if (!f.get("model") || !(f.get("axes") || f.get("zip") || f.get("seeds") || f.get("backends")))
      return;
    f.require("model").fail(
        "this is a sweep spec (it has 'model' and 'axes'), not a model file; run it with `nefsim "
        "sweep " +
        file_ + "`");
  }

  /// One `networks` entry, {name, file, set}: the model file `file` (relative to this file's
  /// folder) read as a subnetwork named `name`, with the overrides of `set` and those forwarded
  /// from outside applied to it, its objects added under qualified names ("name.ctrl").
  void subnetwork(const Value& v, std::size_t index) {
    Fields f(v);
    const std::string name = read_name(f, "subnetwork", objects_);
    f.check_known({"name", "file", "set"});
    const Value file_value = f.require("file");
    const std::filesystem::path written(yaml::read_string(file_value));
    const std::string path =
        (written.is_absolute() ? written : std::filesystem::path(file_).parent_path() / written)
            .lexically_normal()
            .string();
    std::vector<std::string> including = including_;
    including.push_back(file_);
    std::error_code error;
    const std::filesystem::path canonical = std::filesystem::weakly_canonical(path, error);
    for (const std::string& outer : including) {
      std::error_code other_error;
      if (!error && std::filesystem::weakly_canonical(outer, other_error) == canonical &&
          !other_error)
        file_value.fail("'" + path + "' includes itself (through " + join(including) + ")");
    }
    std::vector<Override> overrides;
    if (const auto set = f.get("set")) {
      const Fields entries(*set);
      for (const auto& [key, value] : entries.entries()) {
        YAML::Emitter out;
        out << YAML::Flow << value.node;
        // Named as --set is, at the entry: "top.yaml:5:39: set ensembles.a.radius=-1".
        const SourceLocation at = key.location();
        const std::string path = yaml::read_string(key);
        overrides.push_back({path, out.c_str(),
                             at.file + ":" + std::to_string(at.line) + ":" +
                                 std::to_string(at.col) + ": set " + path + "=" + out.c_str()});
      }
    }
    if (const auto it = forwarded_.find(index); it != forwarded_.end())
      overrides.insert(overrides.end(), it->second.begin(), it->second.end());
    // A device or a pipe (/dev/zero, /dev/stdin) as an included file would never end.
    if (std::filesystem::exists(path, error) && !std::filesystem::is_regular_file(path, error))
      file_value.fail("'" + path + "' is not a regular file");
    const std::string text = file_value.guard([&] { return read_text(path); });
    ModelFile sub = parse_model(text, path, registry_, overrides, including);
    const std::size_t connections = network_.connections().size(),
                      probes = network_.probes().size(), metrics = network_.metrics().size();
    f.guard([&] { network_.include(name, sub.network); });
    // The loader's own lookups learn the names just added (the objects after those already
    // there), so that this file can name them.
    const auto learn = [](const auto& added, std::size_t from, Names& names) {
      for (std::size_t i = from; i < added.size(); ++i)
        if (!added[i].name().empty()) names.emplace(added[i].name(), added[i].location());
    };
    learn(network_.connections(), connections, connection_names_);
    learn(network_.probes(), probes, probe_names_);
    learn(network_.metrics(), metrics, metric_names_);
  }

  /// "a", "a.neurons", "stim[0]", "a[0:2]", "a.neurons[1:10:2]", "learned.learning_rule"
  /// (a connection's error input) and, for probes, "learned" (a connection's weights). The
  /// kind comes from the declared nodes and ensembles, so an unknown name fails here, where it
  /// is written; learning rules are checked once every connection is read.
  Endpoint read_endpoint(const Value& v, bool probe_target = false) {
    const std::string text = yaml::read_string(v);
    const std::size_t bracket = std::min(text.find('['), text.size());
    std::string name = text.substr(0, bracket);
    const std::string suffix = ".neurons", rule_suffix = ".learning_rule";
    if (name.size() > rule_suffix.size() && name.ends_with(rule_suffix)) {
      if (bracket != text.size()) v.fail("a learning rule takes the whole error; remove the slice");
      name.resize(name.size() - rule_suffix.size());
      rule_posts_.emplace_back(v, name);
      return {Endpoint::Kind::learning_rule, name, {}};
    }
    const bool neurons = name.size() > suffix.size() && name.ends_with(suffix);
    if (neurons) name.resize(name.size() - suffix.size());
    Endpoint e{Endpoint::Kind::ensemble, name, yaml::read_slice(v, text.substr(bracket))};
    if (probe_target && !neurons && !network_.find_node(name) && !network_.find_ensemble(name) &&
        connection_names_.count(name)) {
      if (bracket != text.size())
        v.fail("a weights probe records the whole matrix; remove the slice");
      return {Endpoint::Kind::connection, name, {}};
    }
    if (network_.find_node(name)) {
      if (neurons) v.fail("'" + name + "' is a node; only ensembles have .neurons");
      e.kind = Endpoint::Kind::node;
    } else if (network_.find_ensemble(name)) {
      e.kind = neurons ? Endpoint::Kind::neurons : Endpoint::Kind::ensemble;
    } else {
      std::vector<std::string> known;
      for (const auto& n : network_.nodes()) known.push_back(n.name());
      for (const auto& en : network_.ensembles()) known.push_back(en.name());
      if (connection_names_.count(name))
        v.fail("'" + name + "' is a connection; connect an error to '" + name +
               ".learning_rule', or probe its weights with a probe target '" + name + "'");
      v.fail("unknown object " + yaml::with_suggestion(name, known) +
             (known.empty() ? " (no nodes or ensembles are declared)"
                            : " (known: " + join(known) + ")"));
    }
    return e;
  }

  void declare_node(const Value& v) {
    Fields f(v);
    const std::string name = read_name(f, "node", objects_);
    f.check_known({"name", "output", "size_in", "model"});
    if (f.get("model") && (f.get("output") || f.get("size_in")))
      f.require("model").fail("a node has either a 'model' or an 'output'/'size_in', not both");
    node_order_.push_back(name);
    declared_.emplace(name, std::move(f));
  }

  /// The nodes a declared node's model names in its text parameters (an LQR's plant), which
  /// must be made before it.
  std::vector<std::string> named_nodes(const std::string& name) const {
    std::vector<std::string> out;
    const auto spec = declared_.at(name).get("model");
    if (!spec || !spec->node.IsMap() || !spec->node["type"] || !spec->node["type"].IsScalar())
      return out;
    const NodeModelType* t = registry_.find_node_model(spec->node["type"].Scalar());
    if (!t) return out;
    for (const ParamSpec& p : t->schema) {
      const YAML::Node v = spec->node[p.name];
      if (p.kind == ParamKind::text && v && v.IsScalar() && declared_.count(v.Scalar()))
        out.push_back(v.Scalar());
    }
    return out;
  }

  /// Every declared node after the nodes its model names, found without recursion, so that a
  /// chain of references of any length costs no stack; a cycle is refused at a node on it.
  std::vector<std::string> make_order() const {
    std::vector<std::string> order;
    std::map<std::string, int> state;  // absent: unseen, 1: on the path, 2: ordered
    for (const std::string& root : node_order_) {
      if (state.count(root)) continue;
      std::vector<std::pair<std::string, std::vector<std::string>>> path{{root, named_nodes(root)}};
      state[root] = 1;
      while (!path.empty()) {
        auto& [node, pending] = path.back();
        if (pending.empty()) {
          state[node] = 2;
          order.push_back(node);
          path.pop_back();
          continue;
        }
        const std::string next = pending.back();
        pending.pop_back();
        const auto it = state.find(next);
        if (it != state.end() && it->second == 1)
          declared_.at(next).self().fail("node models name each other in a cycle through node '" +
                                         next + "'");
        if (it != state.end()) continue;
        state[next] = 1;
        path.emplace_back(next, named_nodes(next));
      }
    }
    return order;
  }

  /// The model of declared node `name`, made on first use.
  NodeModelPtr node_model(const std::string& name) {
    if (const auto it = made_.find(name); it != made_.end()) return it->second;
    const Fields& f = declared_.at(name);
    if (!making_.insert(name).second)
      f.self().fail("node models name each other in a cycle through node '" + name + "'");
    NodeModelPtr model;
    if (const auto spec = f.get("model")) {
      const Fields m(*spec);
      const std::string type = yaml::read_string(m.require("type"));
      yaml::check_choice(m.require("type"), type, registry_.node_model_names(), "node model type");
      const NodeModelType& t = *registry_.find_node_model(type);
      const ParamValues params = yaml::read_params(*spec, type, t.schema, {"type"});
      model = yaml::with_params_located(*spec, [&] { return t.make(params, resolver()); });
    } else {
      model = frontend_node_model(f);
    }
    making_.erase(name);
    return made_[name] = model;
  }

  /// Resolves node names for node-model factories, reporting unknown ones at the parameter.
  NodeResolver resolver() {
    return [this](const std::string& name, const ParamValues& from, const std::string& param) {
      if (const Node* included = network_.find_node(name); included && !declared_.count(name))
        return included->model();
      if (!declared_.count(name)) {
        if (network_.find_ensemble(name))
          from.fail(param, "'" + name + "' is an ensemble; a node is needed");
        from.fail(param, "unknown node " + yaml::with_suggestion(name, node_order_) +
                             (node_order_.empty() ? "" : " (nodes: " + join(node_order_) + ")"));
      }
      return node_model(name);
    };
  }

  // gain and bias come together and replace max_rates and intercepts.
  static void check_gain_bias_pair(Fields& f) {
    const auto gain = f.get("gain"), bias = f.get("bias");
    if (gain && !bias)
      gain->fail("needs 'bias' too (gain and bias replace max_rates and intercepts)");
    if (bias && !gain)
      bias->fail("needs 'gain' too (gain and bias replace max_rates and intercepts)");
    if (!gain) return;
    for (const char* tuning : {"max_rates", "intercepts"})
      if (const auto x = f.get(tuning))
        x->fail(std::string("cannot be given with gain and bias, which replace it; remove one"));
  }

  void ensemble(const Value& v) {
    Fields f(v);
    const std::string name = read_name(f, "ensemble", objects_);
    f.check_known({"name", "n_neurons", "dimensions", "ensemble_array", "radius", "neuron",
                   "max_rates", "intercepts", "gain", "bias", "encoders", "eval_points",
                   "n_eval_points", "initial_state", "seed", "noise"});
    check_gain_bias_pair(f);
    if (const auto array = f.get("ensemble_array")) {
      ensemble_array(f, name, *array);
      return;
    }
    const int n = yaml::read_int(f.require("n_neurons"));
    const int d = yaml::read_int(f.require("dimensions"));
    f.guard([&] { ensemble_fields(network_.ensemble(name, n, d), f); });
  }

  /// {ensemble_array: {n_ensembles, n_neurons, dimensions}} (Nengo's EnsembleArray; dimensions
  /// per ensemble, default 1, as Nengo's ens_dimensions), the entry's other fields given to
  /// every ensemble of it.
  void ensemble_array(const Fields& f, const std::string& name, const Value& array) {
    for (const char* key : {"n_neurons", "dimensions"})
      if (const auto x = f.get(key))
        x->fail("an ensemble array gives it inside 'ensemble_array' (per ensemble)");
    if (const auto x = f.get("seed"))
      x->fail("each ensemble of an array is seeded by its own name; an array takes no seed");
    const Fields a(array);
    a.check_known({"n_ensembles", "n_neurons", "dimensions"});
    const int count = yaml::read_int(a.require("n_ensembles"));
    const int n = yaml::read_int(a.require("n_neurons"));
    const int d = a.get("dimensions") ? yaml::read_int(*a.get("dimensions")) : 1;
    const EnsembleArray made = a.guard([&] { return network_.ensemble_array(name, count, n, d); });
    f.guard([&] {
      for (Ensemble* e : made.ensembles) ensemble_fields(*e, f);
    });
  }

  /// An ensemble entry's fields other than its name and sizes.
  static void ensemble_fields(Ensemble& e, const Fields& f) {
    e.location(f.self().location());
    if (const auto x = f.get("radius")) e.radius(yaml::read_double(*x));
    if (const auto x = f.get("neuron")) e.neuron(yaml::read_neuron(*x));
    if (const auto x = f.get("max_rates")) e.max_rates(yaml::read_distribution(*x));
    if (const auto x = f.get("intercepts")) e.intercepts(yaml::read_distribution(*x));
    if (const auto x = f.get("gain")) e.gain(yaml::read_distribution(*x));
    if (const auto x = f.get("bias")) e.bias(yaml::read_distribution(*x));
    if (const auto x = f.get("encoders")) e.encoders(yaml::read_distribution(*x));
    if (const auto x = f.get("eval_points")) e.eval_points(yaml::read_distribution(*x));
    if (const auto x = f.get("n_eval_points")) e.n_eval_points(yaml::read_int(*x));
    if (const auto x = f.get("initial_state")) initial_state(e, *x);
    if (const auto x = f.get("seed")) e.seed(yaml::read_uint64(*x));
    if (const auto x = f.get("noise")) e.noise(yaml::read_process(*x, e.n_neurons()));
  }

  // {variable: distribution, ...}, each variable one of the neuron type's (checked here, for
  // the line; the builder checks the sampled values).
  static void initial_state(Ensemble& e, const Value& v) {
    const Fields f(v);
    const std::vector<std::string> names = e.neuron()->state_names();
    for (const auto& [key, value] : f.entries()) {
      const std::string variable = key.node.Scalar();
      if (std::find(names.begin(), names.end(), variable) == names.end())
        key.fail("unknown state variable '" + variable + "' of neuron type '" + e.neuron()->name() +
                 "'; it has " + (names.empty() ? "none" : join(names)));
      e.initial_state(variable, yaml::read_distribution(value));
    }
  }

  void connection(const Value& v) {
    Fields f(v);
    // The name is optional; without one, messages name the connection by its ends.
    const std::string name = f.get("name") ? read_name(f, "connection", connection_names_) : "";
    if (name.empty()) f.set_owner("connection");
    f.check_known({"pre", "post", "name", "transform", "function", "synapse", "solver", "decoders",
                   "weights", "eval_points", "delay_steps", "learning_rule"});
    const Endpoint pre = read_endpoint(f.require("pre"));
    if (pre.kind == Endpoint::Kind::learning_rule)
      f.require("pre").fail("a learning rule is an error input; it can only be a post");
    const Endpoint post = read_endpoint(f.require("post"));
    Connection& c = network_.connect(pre, post);
    c.location(v.location());
    if (name.empty()) f.set_owner("connection '" + c.label() + "'");
    else c.name(name);
    f.guard([&] {
      if (const auto x = f.get("transform")) c.transform(transform(*x));
      if (const auto x = f.get("function")) c.function(yaml::read_function(*x));
      if (const auto x = f.get("synapse")) c.synapse(yaml::read_synapse(*x));
      if (const auto x = f.get("solver")) c.solver(yaml::read_solver(*x));
      if (const auto x = f.get("decoders")) {
        if (f.get("solver"))
          x->fail("explicit decoders replace the solve; give solver or decoders");
        c.decoders(yaml::read_matrix(*x));
      }
      if (const auto x = f.get("weights")) c.weights(yaml::read_bool(*x));
      if (const auto x = f.get("eval_points")) c.eval_points(yaml::read_distribution(*x));
      if (const auto x = f.get("delay_steps")) c.delay_steps(yaml::read_int(*x));
      if (const auto x = f.get("learning_rule")) {
        // The error connection names the rule as "<name>.learning_rule".
        if (name.empty())
          x->fail(
              "a learning connection needs a name (its error arrives at '<name>.learning_rule')");
        c.learning_rule(read_learning_rule(*x));
      }
    });
  }

  /// Every "<name>.learning_rule" post names a connection that learns (in any order).
  void check_learning_rule_posts() const {
    std::vector<std::string> learning;
    for (const Connection& c : network_.connections())
      if (c.learning_rule()) learning.push_back(c.name());
    const std::string known = learning.empty() ? " (no connection has a learning_rule)"
                                               : " (learning connections: " + join(learning) + ")";
    for (const auto& [v, name] : rule_posts_) {
      if (!connection_names_.count(name)) {
        std::vector<std::string> names;
        for (const auto& [n, unused] : connection_names_) names.push_back(n);
        v.fail("unknown connection " + yaml::with_suggestion(name, names) + known);
      }
      if (std::find(learning.begin(), learning.end(), name) == learning.end())
        v.fail("connection '" + name + "' has no learning_rule" + known);
    }
  }

  /// A transform, or one the registry designs at build time, such as {lqr: {plant, Q, R}}: the
  /// gains -K designed on a plant, so that the connection's post receives u = -K x.
  Transform transform(const Value& v) {
    const std::vector<std::string> designs = registry_.transform_design_names();
    if (!v.node.IsMap() || v.node.size() != 1 ||
        std::find(designs.begin(), designs.end(), v.node.begin()->first.Scalar()) == designs.end())
      return yaml::read_transform(v, largest_);
    const auto [kind, arg] = yaml::single_entry(v, designs, "computed transform");
    const TransformDesignType& t = *registry_.find_transform_design(kind);
    const ParamValues params = yaml::read_params(arg, kind, t.schema);
    return Transform::designed(
        yaml::with_params_located(arg, [&] { return t.make(params, resolver()); }));
  }

  void probe(const Value& v) {
    Fields f(v);
    const std::string name = read_name(f, "probe", probe_names_);
    f.check_known({"name", "target", "attr", "synapse", "sample_every", "solver"});
    const Endpoint target = read_endpoint(f.require("target"), true);
    f.guard([&] {
      Probe& p = network_.probe(name, target);
      p.location(v.location());
      if (const auto x = f.get("attr")) p.attr(read_attr(*x));
      if (const auto x = f.get("synapse")) p.synapse(yaml::read_synapse(*x));
      if (const auto x = f.get("sample_every")) p.sample_every(yaml::read_double(*x));
      if (const auto x = f.get("solver")) p.solver(yaml::read_solver(*x));
    });
  }

  void metric(const Value& v) {
    Fields f(v);
    const std::string name = read_name(f, "metric", metric_names_);
    f.check_known({"name", "type", "signal", "index", "control", "control_index", "reference",
                   "band", "steady_fraction"});
    if (const auto x = f.get("type"))
      yaml::check_choice(*x, yaml::read_string(*x), {"control"}, "metric type");
    const auto probe_name = [&](const Value& x) {
      std::string p = yaml::read_string(x);
      if (!probe_names_.count(p)) {
        std::vector<std::string> known;
        for (const auto& [n, unused] : probe_names_) known.push_back(n);
        x.fail("unknown probe " + yaml::with_suggestion(p, known) +
               (known.empty() ? " (no probes are declared)" : " (probes: " + join(known) + ")"));
      }
      return p;
    };
    const auto index = [&](const char* key) -> std::size_t {
      const auto x = f.get(key);
      if (!x) return 0;
      const int i = yaml::read_int(*x);
      if (i < 0) x->fail("must be >= 0 (got " + std::to_string(i) + ")");
      return static_cast<std::size_t>(i);
    };
    const std::string signal = probe_name(f.require("signal"));
    const std::size_t signal_index = index("index");
    const std::optional<std::string> control =
        f.get("control") ? std::optional(probe_name(*f.get("control"))) : std::nullopt;
    const std::size_t control_index = index("control_index");
    f.guard([&] {
      Metric& m = network_.metric(name, signal);
      m.location(v.location());
      m.index(signal_index);
      if (control) m.control(*control, control_index);
      if (const auto x = f.get("reference")) m.reference(yaml::read_double(*x));
      if (const auto x = f.get("band")) m.band(yaml::read_double(*x));
      if (const auto x = f.get("steady_fraction")) m.steady_fraction(yaml::read_double(*x));
    });
  }

  /// The most values any declared object has (neurons, dimensions, a node's input or output).
  std::size_t largest_object() const {
    std::size_t n = 1;
    for (const Ensemble& e : network_.ensembles()) n = std::max({n, e.n_neurons(), e.dimensions()});
    for (const Node& node : network_.nodes()) n = std::max({n, node.size_in(), node.size_out()});
    return n;
  }
  std::size_t largest_ = 1;  // largest_object(), once nodes and ensembles are read

  const std::string& file_;
  const NodeModelRegistry& registry_;
  const std::vector<std::string> including_;
  const std::map<std::size_t, std::vector<Override>> forwarded_;
  Network network_;
  // Ensembles and nodes share one namespace, since both are connection ends; probes and
  // named connections have their own.
  Names objects_, connection_names_, probe_names_, metric_names_;
  std::vector<std::string> node_order_;
  // "<name>.learning_rule" posts, checked at the end
  std::vector<std::pair<Value, std::string>> rule_posts_;
  std::map<std::string, Fields> declared_;
  std::map<std::string, NodeModelPtr> made_;
  std::set<std::string> making_;
};

// Where documents and their top nodes start, and nothing else.
class DocumentMarks : public YAML::EventHandler {
 public:
  struct Document {
    YAML::Mark start, root;
  };
  std::vector<Document> documents;

  void OnDocumentStart(const YAML::Mark& mark) override {
    documents.push_back({mark, mark});
    root_pending_ = true;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { node(mark); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { node(mark); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                const std::string&) override {
    node(mark);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    node(mark);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    node(mark);
  }
  void OnMapEnd() override {}

 private:
  void node(const YAML::Mark& mark) {
    if (root_pending_) documents.back().root = mark;
    root_pending_ = false;
  }
  bool root_pending_ = false;
};

/// The text's first two documents (fewer when it has fewer). Not YAML::LoadAll, which never
/// returns on a ',' outside a flow collection: yaml-cpp 0.7 reads an empty document at it and
/// again at it, forever, without moving on. Stopping at two documents ends that, and a second
/// document that starts where the first did is that token.
std::vector<DocumentMarks::Document> first_documents(const std::string& text) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentMarks marks;
  while (marks.documents.size() < 2 && parser.HandleNextDocument(marks)) {
  }
  return marks.documents;
}

std::string read_text(const std::string& path) {
  const auto cannot_read = [&](int error) {
    return Error("cannot read model file '" + path + "': " + std::strerror(error));
  };
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (!file) throw cannot_read(errno);
  std::string text;
  char buffer[65536];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, file)) > 0) text.append(buffer, n);
  const int error = std::ferror(file) ? errno : 0;  // e.g. EISDIR: fopen accepts a directory
  std::fclose(file);
  if (error) throw cannot_read(error);
  return text;
}

ModelFile parse_model(const std::string& text, const std::string& file_name,
                      const NodeModelRegistry& registry, std::vector<Override> overrides,
                      std::vector<std::string> including) {
  std::vector<DocumentMarks::Document> documents;
  YAML::Node root;
  try {
    documents = first_documents(text);
    root = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    throw ModelFileError(file_name, e.mark.line + 1, e.mark.column + 1, "",
                         "YAML error: lists and mappings nested " + std::to_string(e.depth()) +
                             " deep, more than the YAML reader takes");
  } catch (const YAML::Exception& e) {
    // yaml-cpp marks are 0-based; an exception without a position reports 0:0.
    const bool known = !e.mark.is_null();
    throw ModelFileError(file_name, known ? e.mark.line + 1 : 0, known ? e.mark.column + 1 : 0, "",
                         "YAML syntax error: " + e.msg);
  }
  if (documents.size() > 1 && documents[1].start.pos == documents[0].start.pos) {
    const YAML::Mark m = documents[0].start;
    throw ModelFileError(file_name, m.line + 1, m.column + 1, "",
                         std::string("YAML syntax error: unexpected '") +
                             text[static_cast<std::size_t>(m.pos)] +
                             "' outside a flow collection ([...] or {...})");
  }
  if (documents.empty() || root.IsNull())
    throw ModelFileError(file_name, 1, 1, "",
                         "the model file is empty; expected a mapping with 'ensembles', "
                         "'nodes', 'connections', 'probes', ...");
  if (documents.size() > 1) {
    const YAML::Mark m = documents[1].root;
    throw ModelFileError(file_name, m.line + 1, m.column + 1, "",
                         "a model file holds one YAML document, but a second one starts here");
  }
  const std::vector<Override> given = overrides;
  std::map<std::size_t, std::vector<Override>> forwarded =
      take_subnetwork_overrides(root, overrides);
  const yaml::OverrideOrigins origins(apply_overrides(root, overrides));
  const yaml::SourceText source(text, file_name);
  ModelFile file =
      Loader(file_name, registry, std::move(including), std::move(forwarded)).load(root);
  file.overrides = given;
  return file;
}

}  // namespace

ModelFile parse_model_text(const std::string& text, const std::string& file_name,
                           const NodeModelRegistry& registry,
                           const std::vector<Override>& overrides) {
  return parse_model(text, file_name, registry, overrides, {});
}

ModelFile load_model_file(const std::string& path, const NodeModelRegistry& registry,
                          const std::vector<Override>& overrides) {
  return parse_model(read_text(path), path, registry, overrides, {});
}

}  // namespace nefsim::frontend
