// The Network builder, as the C++ one: ensembles, nodes (node models by their registered
// name, Python callables, constants, passthroughs), connections with transforms (designed ones
// too), probes and metrics. Keyword arguments are checked by the same setters, so errors name
// the object and field as they do from C++ and YAML; an unknown keyword is one too.

#include <optional>

#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "callables.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/models/node_model_types.hpp"
#include "node_params.hpp"

namespace nefsim::python {
namespace {

using frontend::Connection;
using frontend::Endpoint;
using frontend::Ensemble;
using frontend::Metric;
using frontend::Network;
using frontend::Node;
using frontend::Probe;
using frontend::Slice;

/// An endpoint with the number of values it has where that is known, for slices such as
/// ens[1:] and ens.neurons[-2:].
// A nefsim.PES, BCM, Oja or Voja, or a ValidationError naming the keyword.
LearningRule learning_rule(const py::object& v, const std::string& object) {
  if (py::isinstance<Pes>(v)) return v.cast<Pes>();
  if (py::isinstance<Bcm>(v)) return v.cast<Bcm>();
  if (py::isinstance<Oja>(v)) return v.cast<Oja>();
  if (py::isinstance<Voja>(v)) return v.cast<Voja>();
  throw ValidationError(object, "learning_rule",
                        "expected a nefsim.PES, nefsim.BCM, nefsim.Oja or nefsim.Voja, got " +
                            std::string(py::str(py::repr(v))));
}

struct PyEndpoint {
  Endpoint e;
  std::optional<std::size_t> length;
};

// Takes the keyword arguments one by one, so that the ones left over are refused by name.
class Kwargs {
 public:
  Kwargs(const py::kwargs& kwargs, std::string object) : object_(std::move(object)) {
    for (const auto& [k, v] : kwargs) left_[py::str(k)] = py::reinterpret_borrow<py::object>(v);
  }
  std::optional<py::object> take(const std::string& name) {
    const auto it = left_.find(name);
    if (it == left_.end()) return std::nullopt;
    py::object v = it->second;
    left_.erase(it);
    return v;
  }
  /// The keyword as T, or a ValidationError naming it and what it must be.
  template <class T>
  std::optional<T> take_as(const std::string& name, const char* expected) {
    const auto v = take(name);
    if (!v) return std::nullopt;
    try {
      return v->cast<T>();
    } catch (const py::cast_error&) {
    }
    throw ValidationError(
        object_, name,
        std::string("expected ") + expected + ", got " + std::string(py::str(py::repr(*v))));
  }
  /// Fails on the first keyword nobody took.
  void done() const {
    if (!left_.empty())
      throw ValidationError(object_, left_.begin()->first, "unknown keyword argument");
  }
  py::dict rest() {
    py::dict d;
    for (const auto& [k, v] : left_) d[py::str(k)] = v;
    left_.clear();
    return d;
  }
  const std::string& object() const { return object_; }

 private:
  std::string object_;
  std::map<std::string, py::object> left_;
};

std::size_t count(py::handle v, const std::string& object, const std::string& attr) {
  if (py::isinstance<py::bool_>(v) || !py::isinstance<py::int_>(v) || v.cast<long long>() < 0)
    throw ValidationError(object, attr, "expected a whole number >= 0");
  return v.cast<std::size_t>();
}

Slice to_slice(py::handle key, const std::optional<std::size_t>& length, const std::string& what) {
  if (py::isinstance<py::slice>(key)) {
    const auto s = key.cast<py::slice>();
    const auto negative = [](py::handle x) { return !x.is_none() && x.cast<long long>() < 0; };
    if (!length &&
        (s.attr("stop").is_none() || negative(s.attr("start")) || negative(s.attr("stop"))))
      throw ValidationError(what, "slice",
                            "give the slice's start and stop as indices >= 0: the size is not "
                            "known here");
    py::ssize_t start = 0, stop = 0, step = 1, n = 0;
    const auto size = static_cast<py::ssize_t>(length.value_or(PY_SSIZE_T_MAX));
    if (!s.compute(size, &start, &stop, &step, &n)) throw py::error_already_set();
    if (step < 0) throw ValidationError(what, "slice", "a negative step is not supported");
    return Slice::range(static_cast<std::size_t>(start), static_cast<std::size_t>(stop),
                        static_cast<std::size_t>(step));
  }
  Slice s;
  const auto index = [&](py::handle i) {
    long long k = i.cast<long long>();
    if (k < 0 && length) k += static_cast<long long>(*length);
    if (k < 0) throw ValidationError(what, "index", "a negative index needs a known size");
    return static_cast<std::size_t>(k);
  };
  if (py::isinstance<py::int_>(key)) {
    s.indices.push_back(index(key));
  } else {
    for (const py::handle i : key.cast<py::sequence>()) s.indices.push_back(index(i));
  }
  return s;
}

Endpoint to_endpoint(py::handle v, const std::string& what) {
  if (py::isinstance<PyEndpoint>(v)) return v.cast<const PyEndpoint&>().e;
  if (py::isinstance<Ensemble>(v)) return v.cast<const Ensemble&>();
  if (py::isinstance<Node>(v)) return v.cast<const Node&>();
  if (py::isinstance<Connection>(v)) return v.cast<const Connection&>();
  throw ValidationError(what, "target",
                        "expected an ensemble, node, connection or a slice of one, got " +
                            std::string(py::str(py::repr(v))));
}

// A node's slices index its output, or its input for a node without output.
std::size_t length(const Node& n) { return n.size_out() ? n.size_out() : n.size_in(); }

NodeResolver resolver(const Network& net) {
  return [&net](const std::string& name, const ParamValues& from, const std::string& param) {
    const Node* n = net.find_node(name);
    if (!n) from.fail(param, "there is no node '" + name + "' in the network");
    return n->model();
  };
}

frontend::Transform designed(const PyDesign& d, const Network& net, const std::string& what) {
  return frontend::Transform::designed(make_design(d, resolver(net), what));
}

/// Sets an ensemble's parameters from the keywords of Network.ensemble (all but seed).
void set_ensemble_kwargs(Ensemble& e, Kwargs& k) {
  const auto dist = [&](const char* attr, Ensemble& (Ensemble::*set)(DistributionPtr)) {
    if (auto v = k.take(attr)) (e.*set)(to_distribution(*v, k.object(), attr));
  };
  if (auto v = k.take_as<double>("radius", "a number")) e.radius(*v);
  if (auto v = k.take_as<PyNeuronType>("neuron", "a NeuronType such as nefsim.LIF()"))
    e.neuron(v->ptr);
  dist("encoders", &Ensemble::encoders);
  dist("intercepts", &Ensemble::intercepts);
  dist("max_rates", &Ensemble::max_rates);
  dist("gain", &Ensemble::gain);
  dist("bias", &Ensemble::bias);
  dist("eval_points", &Ensemble::eval_points);
  if (auto v = k.take("n_eval_points"))
    e.n_eval_points(static_cast<int>(count(*v, k.object(), "n_eval_points")));
  if (auto v = k.take("initial_state")) {
    if (!py::isinstance<py::dict>(*v))
      throw ValidationError(k.object(), "initial_state",
                            "expected a dict of state variable -> values or distribution, got " +
                                std::string(py::str(py::repr(*v))));
    for (const auto& [key, value] : v->cast<py::dict>()) {
      if (!py::isinstance<py::str>(key))
        throw ValidationError(
            k.object(), "initial_state",
            "a state variable's name must be a str, got " + std::string(py::str(py::repr(key))));
      const std::string variable = py::str(key);
      e.initial_state(variable, to_distribution(value, k.object(), "initial_state." + variable));
    }
  }
}

Ensemble& add_ensemble(Network& net, const std::string& name, int n_neurons, int dimensions,
                       const py::kwargs& kwargs) {
  // Made and checked before the network holds it, so that a failed call adds nothing.
  Ensemble e(name, n_neurons, dimensions);
  Kwargs k(kwargs, "ensemble '" + name + "'");
  set_ensemble_kwargs(e, k);
  if (auto v = k.take_as<std::uint64_t>("seed", "a whole number >= 0")) e.seed(*v);
  if (auto v = k.take_as<PyNodeModel>("noise", "a nefsim.NodeModel such as nefsim.WhiteNoise()"))
    e.noise(v->ptr);
  k.done();
  return net.ensemble(name, n_neurons, dimensions) = std::move(e);
}

/// Network.ensemble_array: the array's input and output nodes and its ensembles, as Python
/// references into the network.
py::object add_ensemble_array(const py::object& self, const std::string& name, int n_ensembles,
                              int n_neurons, int dimensions, const py::kwargs& kwargs) {
  Network& net = self.cast<Network&>();
  const std::string what = "ensemble array '" + name + "'";
  {
    // The keywords are checked on one ensemble first, so that a failed call adds nothing.
    Ensemble like(name, n_neurons, dimensions);
    Kwargs k(kwargs, what);
    set_ensemble_kwargs(like, k);
    k.done();
  }
  const frontend::EnsembleArray made = net.ensemble_array(name, n_ensembles, n_neurons, dimensions);
  const auto ref = [&](auto& object) {
    return py::cast(object, py::return_value_policy::reference_internal, self);
  };
  py::list ensembles;
  for (Ensemble* e : made.ensembles) {
    Kwargs k(kwargs, what);
    set_ensemble_kwargs(*e, k);
    ensembles.append(ref(*e));
  }
  const py::object ns = py::module_::import("types").attr("SimpleNamespace");
  return ns(py::arg("input") = ref(*net.find_node(made.input.name)),
            py::arg("output") = ref(*net.find_node(made.output.name)),
            py::arg("ensembles") = ensembles);
}

NodeModelPtr node_model(const Network& net, const std::string& name, const py::object& model,
                        Kwargs& k) {
  const std::string what = k.object();
  const auto output = k.take("output");
  const auto size_in = k.take("size_in");
  const auto size_out = k.take("size_out");
  if (py::isinstance<PyNodeModel>(model)) {  // made before, with its parameters
    if (output || size_in || size_out || !k.rest().empty())
      throw ValidationError(what, "model", "a nefsim.NodeModel comes with its parameters");
    return model.cast<const PyNodeModel&>().ptr;
  }
  if (!model.is_none()) {
    if (!py::isinstance<py::str>(model))
      throw ValidationError(what, "model", "expected a node model's name (nefsim.node_models())");
    const std::string type_name = model.cast<std::string>();
    const NodeModelType* type = registry().find_node_model(type_name);
    if (!type) {
      std::string known;
      for (const auto& n : registry().node_model_names()) known += (known.empty() ? "" : ", ") + n;
      throw ValidationError(what, "model",
                            "no node model '" + type_name + "' (known: " + known + ")");
    }
    if (output || size_in || size_out)
      throw ValidationError(what, "model",
                            "a node model takes its parameters, not output or sizes");
    return type->make(read_params(k.rest(), what, type->schema), resolver(net));
  }
  const std::size_t in = size_in ? count(*size_in, what, "size_in") : 0;
  if (output && py::isinstance<PyExpr>(*output)) {
    NodeModelPtr m = expression_node_of(output->cast<const PyExpr&>(), in, what);
    if (size_out && count(*size_out, what, "size_out") != m->size_out())
      throw ValidationError(what, "size_out",
                            "the expression gives " + std::to_string(m->size_out()) + " values");
    return m;
  }
  if (output && py::isinstance<py::function>(*output)) {
    const auto f = output->cast<py::function>();
    const std::size_t out =
        size_out ? count(*size_out, what, "size_out") : python_output_size(f, in, name);
    return python_node(f, in, out, name);
  }
  if (output && !output->is_none()) {
    if (in) throw ValidationError(what, "size_in", "a constant output takes no input");
    return constant_node(to_vector(*output, what, "output"));
  }
  if (!in)
    throw ValidationError(what, "output",
                          "give a node model's name, an output (a function or values) or size_in "
                          "(a passthrough)");
  return passthrough_node(in);
}

Probe::Attr probe_attr(const std::string& name, const std::string& what) {
  std::string known;
  for (const Probe::Attr a : Probe::all_attrs()) {
    if (Probe::attr_name(a) == name) return a;
    known += (known.empty() ? "" : ", ") + Probe::attr_name(a);
  }
  throw ValidationError(what, "attr", "no probe attribute '" + name + "' (known: " + known + ")");
}

}  // namespace

void bind_network(py::module_& m) {
  py::class_<PyEndpoint>(m, "Endpoint", "A connection end or probe target, maybe sliced.")
      .def("__getitem__",
           [](const PyEndpoint& p, const py::object& key) {
             const Slice s = to_slice(key, p.length, p.e.describe());
             return PyEndpoint{p.e[s], std::nullopt};
           })
      .def("__repr__", [](const PyEndpoint& p) { return p.e.describe(); });

  py::class_<Ensemble>(m, "Ensemble")
      .def_property_readonly("name", &Ensemble::name)
      .def_property_readonly("n_neurons", py::overload_cast<>(&Ensemble::n_neurons, py::const_))
      .def_property_readonly("dimensions", py::overload_cast<>(&Ensemble::dimensions, py::const_))
      .def_property_readonly("neurons",
                             [](const Ensemble& e) {
                               return PyEndpoint{e.neurons(), e.n_neurons()};
                             })
      .def("__getitem__",
           [](const Ensemble& e, const py::object& key) {
             return PyEndpoint{e[to_slice(key, e.dimensions(), e.name())], std::nullopt};
           })
      .def("__repr__", [](const Ensemble& e) {
        return "<Ensemble '" + e.name() + "' " + std::to_string(e.n_neurons()) + " neurons, " +
               std::to_string(e.dimensions()) + "-D>";
      });

  py::class_<Node>(m, "Node")
      .def_property_readonly("name", &Node::name)
      .def_property_readonly("size_in", &Node::size_in)
      .def_property_readonly("size_out", &Node::size_out)
      .def("__getitem__",
           [](const Node& n, const py::object& key) {
             return PyEndpoint{n[to_slice(key, length(n), n.name())], std::nullopt};
           })
      .def("__repr__",
           [](const Node& n) { return "<Node '" + n.name() + "' " + n.model()->describe() + ">"; });

  py::class_<Connection>(m, "Connection")
      .def_property_readonly("label", &Connection::label)
      .def_property_readonly("learning_rule",
                             [](const Connection& c) {
                               return PyEndpoint{c.learning_rule_input(), std::nullopt};
                             })
      .def("__repr__", [](const Connection& c) { return "<Connection '" + c.label() + "'>"; });

  py::class_<Probe>(m, "Probe")
      .def_property_readonly("name", &Probe::name)
      .def_property_readonly("attr", [](const Probe& p) { return Probe::attr_name(p.attr()); })
      .def("__repr__", [](const Probe& p) {
        return "<Probe '" + p.name() + "' of " + p.target().describe() + ">";
      });

  py::class_<Metric>(m, "Metric")
      .def_property_readonly("name", &Metric::name)
      .def_property_readonly("signal", &Metric::signal);

  py::class_<Network>(m, "Network",
                      "A model description: ensembles, nodes, connections, probes, metrics.")
      .def(py::init<std::uint64_t>(), py::arg("seed") = 0)
      .def_property("seed", &Network::seed, &Network::set_seed)
      .def("ensemble", &add_ensemble, py::arg("name"), py::arg("n_neurons"), py::arg("dimensions"),
           py::return_value_policy::reference_internal,
           "Adds an ensemble. Keywords: radius, neuron, encoders, intercepts, max_rates, gain, "
           "bias, eval_points, n_eval_points, initial_state (a dict of the neuron type's state "
           "variables, e.g. {'voltage': array}, to arrays of n_neurons values or distributions), "
           "seed, noise (added to the neurons' input currents: a NodeModel with one value per "
           "neuron, e.g. nefsim.WhiteNoise(size=n_neurons)).")
      .def(
          "node",
          [](Network& net, const std::string& name, const py::object& model,
             const py::kwargs& kwargs) -> Node& {
            Kwargs k(kwargs, "node '" + name + "'");
            NodeModelPtr nm = node_model(net, name, model, k);
            k.done();
            return net.node(name, std::move(nm));
          },
          py::arg("name"), py::arg("model") = py::none(),
          py::return_value_policy::reference_internal,
          "Adds a node: a node model by name with its parameters (net.node('cart', "
          "'cart_pendulum', ...)), output=f(t) or f(t, x) with size_in, output=nefsim.expr(...), "
          "output=values (a "
          "constant), or size_in alone (a passthrough).")
      .def(
          "connect",
          [](Network& net, const py::object& pre, const py::object& post,
             const py::kwargs& kwargs) -> Connection& {
            const Endpoint a = to_endpoint(pre, "connection"), b = to_endpoint(post, "connection");
            Kwargs k(kwargs, "connection '" + a.describe() + " -> " + b.describe() + "'");
            Connection c(a, b);  // added once checked: a failed call adds nothing
            if (auto v = k.take_as<std::string>("name", "a string")) c.name(*v);
            const std::string what = "connection '" + c.label() + "'";
            if (auto v = k.take("transform")) {
              c.transform(py::isinstance<PyDesign>(*v)
                              ? designed(v->cast<const PyDesign&>(), net, what)
                              : to_transform(*v, what));
            }
            if (auto v = k.take("function")) {
              if (py::isinstance<py::str>(*v)) c.function(named_function(v->cast<std::string>()));
              else if (py::isinstance<py::function>(*v))
                c.function(python_function(v->cast<py::function>(), c.label()));
              else if (py::isinstance<PyExpr>(*v))
                c.function(expression_function_of(v->cast<const PyExpr&>(), what));
              else if (!v->is_none())
                throw ValidationError(what, "function",
                                      "expected a function, its name or a nefsim.expr");
            }
            if (auto v = k.take("synapse")) c.synapse(to_synapse(*v, what));
            const bool has_solver = kwargs.contains("solver");
            if (auto v = k.take_as<PySolver>("solver", "a nefsim.Solver")) c.solver(v->ptr);
            if (auto v = k.take("decoders")) {
              // Nengo's NoSolver(values): pre neurons x decoded values, always 2-D.
              if (has_solver)
                throw ValidationError(what, "decoders",
                                      "explicit decoders replace the solve; give solver or "
                                      "decoders");
              const int ndim = py::module_::import("numpy").attr("ndim")(*v).cast<int>();
              if (ndim != 2)
                throw ValidationError(what, "decoders",
                                      "expected a 2-D array (pre neurons x decoded values), got " +
                                          std::to_string(ndim) + " dimensions");
              c.decoders(to_matrix(*v, what, "decoders"));
            }
            if (auto v = k.take("weights")) {
              const py::object numpy_bool = py::module_::import("numpy").attr("bool_");
              if (!py::isinstance<py::bool_>(*v) && !py::isinstance(*v, numpy_bool))
                throw ValidationError(
                    what, "weights",
                    "expected True or False, got " + std::string(py::str(py::repr(*v))));
              c.weights(v->cast<bool>());
            }
            if (auto v = k.take("eval_points"))
              c.eval_points(to_distribution(*v, what, "eval_points"));
            if (auto v = k.take("delay_steps"))
              c.delay_steps(static_cast<int>(count(*v, what, "delay_steps")));
            if (auto v = k.take("learning_rule")) c.learning_rule(learning_rule(*v, what));
            k.done();
            return net.connect(a, b) = std::move(c);
          },
          py::arg("pre"), py::arg("post"), py::return_value_policy::reference_internal,
          "Connects pre to post. Keywords: name, transform (a number, array, scipy.sparse matrix, "
          "nefsim.RandomSparse "
          "or nefsim.Design), function (a callable, a named function or a nefsim.expr), synapse "
          "(default "
          "Lowpass(0.005); None: none), solver, decoders (explicit, pre neurons x decoded "
          "values, instead of solver), weights (True: full post x pre neuron weights), "
          "eval_points, delay_steps, learning_rule (a nefsim.PES, BCM, Oja or Voja).")
      .def(
          "probe",
          [](Network& net, const std::string& name, const py::object& target,
             const py::kwargs& kwargs) -> Probe& {
            Kwargs k(kwargs, "probe '" + name + "'");
            Probe p(name, to_endpoint(target, k.object()));  // added once checked
            if (auto v = k.take_as<std::string>("attr", "a string"))
              p.attr(probe_attr(*v, k.object()));
            if (auto v = k.take("synapse")) p.synapse(to_synapse(*v, k.object()));
            if (auto v = k.take_as<double>("sample_every", "a number")) p.sample_every(*v);
            if (auto v = k.take_as<PySolver>("solver", "a nefsim.Solver")) p.solver(v->ptr);
            k.done();
            return net.probe(name, p.target()) = std::move(p);
          },
          py::arg("name"), py::arg("target"), py::return_value_policy::reference_internal,
          "Records target. Keywords: attr (decoded, spikes, voltage, output, weights), synapse "
          "(default none), sample_every, solver.")
      .def(
          "metric",
          [](Network& net, const std::string& name, const std::string& signal,
             const py::kwargs& kwargs) -> Metric& {
            Kwargs k(kwargs, "metric '" + name + "'");
            Metric mt(name, signal);  // added once checked
            if (auto v = k.take("index")) mt.index(count(*v, k.object(), "index"));
            const auto control_index = k.take("control_index");
            if (auto v = k.take_as<std::string>("control", "a probe's name"))
              mt.control(*v,
                         control_index ? count(*control_index, k.object(), "control_index") : 0);
            else if (control_index)
              throw ValidationError(k.object(), "control_index", "needs control");
            if (auto v = k.take_as<double>("reference", "a number")) mt.reference(*v);
            if (auto v = k.take_as<double>("band", "a number")) mt.band(*v);
            if (auto v = k.take_as<double>("steady_fraction", "a number")) mt.steady_fraction(*v);
            k.done();
            return net.metric(name, signal) = std::move(mt);
          },
          py::arg("name"), py::arg("signal"), py::return_value_policy::reference_internal,
          "A control metric of the probe `signal`. Keywords: index, control, control_index, "
          "reference, band, steady_fraction.")
      .def("include", &Network::include, py::arg("prefix"), py::arg("sub"),
           "Adds a copy of every object of network `sub` under the name '<prefix>.<its name>' "
           "(a subnetwork); reach them with net['<prefix>.<name>']. Each is seeded by that "
           "qualified name, so including never changes the objects outside.")
      .def("ensemble_array", &add_ensemble_array, py::arg("name"), py::arg("n_ensembles"),
           py::arg("n_neurons"), py::arg("dimensions") = 1,
           "Nengo's EnsembleArray: n_ensembles ensembles '<name>.0', ... of n_neurons neurons and "
           "`dimensions` dimensions each, between the passthrough nodes '<name>.input' and "
           "'<name>.output'. Keywords: those of ensemble() but seed, given to each ensemble. "
           "Returns a namespace of input, output and ensembles.")
      .def(
          "__getitem__",
          [](const py::object& self, const std::string& name) -> py::object {
            const Network& net = self.cast<const Network&>();
            if (const Ensemble* e = net.find_ensemble(name))
              return py::cast(*e, py::return_value_policy::reference_internal, self);
            if (const Node* n = net.find_node(name))
              return py::cast(*n, py::return_value_policy::reference_internal, self);
            throw py::key_error("no ensemble or node '" + name + "' in the network");
          },
          py::arg("name"), "The ensemble or node of that name (qualified inside a subnetwork).")
      .def_property_readonly("ensembles",
                             [](const Network& n) {
                               std::vector<std::string> names;
                               for (const auto& e : n.ensembles()) names.push_back(e.name());
                               return names;
                             })
      .def_property_readonly("nodes", [](const Network& n) {
        std::vector<std::string> names;
        for (const auto& x : n.nodes()) names.push_back(x.name());
        return names;
      });

  m.def(
      "node_models", [] { return registry().node_model_names(); },
      "The node-model types nefsim ships (plants, controllers, signals).");
  m.def("function_names", &named_function_names, "The named functions of model files.");
}

}  // namespace nefsim::python
