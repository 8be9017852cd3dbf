// The values a model is described with: distributions, neuron types, solvers, synapses,
// learning rules (PES, BCM, Oja, Voja), and the conversions from Python's numbers and arrays, with
// the library's own checks.

#include <map>
#include <optional>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/core/expression.hpp"
#include "nefsim/core/learning_rule.hpp"

namespace nefsim::python {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// v as an array of doubles, or a ValidationError naming what it is.
Array numbers(py::handle v, const std::string& object, const std::string& attr) {
  if (v.is_none() || py::isinstance<py::str>(v))
    throw ValidationError(
        object, attr,
        "expected numbers, got " + std::string(py::str(py::type::of(v).attr("__name__"))));
  try {
    return Array::ensure(v).cast<Array>();
  } catch (const py::error_already_set&) {
  } catch (const py::cast_error&) {
  }
  PyErr_Clear();
  throw ValidationError(object, attr, "expected numbers, got " + std::string(py::str(py::repr(v))));
}

std::map<std::string, double> number_params(const py::kwargs& kwargs, const std::string& object) {
  std::map<std::string, double> params;
  for (const auto& [key, value] : kwargs) {
    const std::string name = py::str(key);
    if (!is_number(value)) throw ValidationError(object, name, "expected a number");
    params[name] = value.cast<double>();
  }
  return params;
}

// The array as a matrix: a 0-D one 1 x 1, a 1-D one a row.
Eigen::MatrixXd matrix_of(const Array& a, const std::string& object, const std::string& attr) {
  if (a.ndim() > 2)
    throw ValidationError(object, attr,
                          "expected at most 2 dimensions, got " + std::to_string(a.ndim()));
  const auto rows = a.ndim() == 2 ? a.shape(0) : 1;
  const auto cols = a.ndim() == 0 ? 1 : a.shape(a.ndim() - 1);
  Eigen::MatrixXd m(rows, cols);
  const double* data = a.data();
  for (py::ssize_t r = 0; r < rows; ++r)
    for (py::ssize_t c = 0; c < cols; ++c) m(r, c) = data[r * cols + c];
  return m;
}

// Explicit values, one row per sample: a 1-D array is a column of scalar samples.
Eigen::MatrixXd samples_of(py::handle v, const std::string& object, const std::string& attr) {
  const Array a = numbers(v, object, attr);
  Eigen::MatrixXd m = matrix_of(a, object, attr);
  if (a.ndim() == 1) m.transposeInPlace();
  return m;
}

}  // namespace

bool is_number(py::handle v) {
  return !py::isinstance<py::bool_>(v) &&
         (py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v) ||
          py::isinstance(v, py::module_::import("numpy").attr("number")));
}

Eigen::MatrixXd to_matrix(py::handle v, const std::string& object, const std::string& attr) {
  return matrix_of(numbers(v, object, attr), object, attr);
}

Eigen::VectorXd to_vector(py::handle v, const std::string& object, const std::string& attr) {
  const Array a = numbers(v, object, attr);
  if (a.ndim() > 1) throw ValidationError(object, attr, "expected a number or a list of numbers");
  return Eigen::Map<const Eigen::VectorXd>(a.data(), a.size());
}

DistributionPtr to_distribution(py::handle v, const std::string& object, const std::string& attr) {
  if (py::isinstance<PyDistribution>(v)) return v.cast<const PyDistribution&>().ptr;
  return std::make_shared<Samples>(samples_of(v, object, attr));
}

Synapse to_synapse(py::handle v, const std::string& object) {
  if (v.is_none()) return Synapse::none();
  if (py::isinstance<Synapse>(v)) return v.cast<Synapse>();
  if (is_number(v)) {
    try {
      return Synapse::lowpass(v.cast<double>());
    } catch (const ValidationError& e) {
      throw ValidationError(object, "synapse", e.message());
    }
  }
  throw ValidationError(
      object, "synapse",
      "expected None, a time constant or a Synapse, got " + std::string(py::str(py::repr(v))));
}

frontend::Transform to_transform(py::handle v, const std::string& object) {
  if (is_number(v)) return frontend::Transform::of(v.cast<double>());
  if (py::isinstance<frontend::RandomSparse>(v))
    return frontend::Transform::random_sparse(v.cast<frontend::RandomSparse>());
  if (py::hasattr(v, "tocoo")) {  // a scipy.sparse matrix
    const py::object coo = v.attr("tocoo")();
    const py::tuple shape = coo.attr("shape");
    const Eigen::VectorXd rows = to_vector(coo.attr("row"), object, "transform");
    const Eigen::VectorXd cols = to_vector(coo.attr("col"), object, "transform");
    const Eigen::VectorXd data = to_vector(coo.attr("data"), object, "transform");
    std::vector<Eigen::Triplet<double>> entries;
    for (Eigen::Index k = 0; k < data.size(); ++k)
      entries.emplace_back(static_cast<int>(rows[k]), static_cast<int>(cols[k]), data[k]);
    Eigen::SparseMatrix<double> m(shape[0].cast<Eigen::Index>(), shape[1].cast<Eigen::Index>());
    m.setFromTriplets(entries.begin(), entries.end());
    return frontend::Transform::sparse_matrix(m);  // Eigen 3.4's SparseMatrix cannot move
  }
  const Array a = numbers(v, object, "transform");
  if (a.ndim() == 0) return frontend::Transform::of(*a.data());
  if (a.ndim() == 1) return frontend::Transform::diag(to_vector(v, object, "transform"));
  return frontend::Transform::matrix(to_matrix(v, object, "transform"));
}

void bind_values(py::module_& m) {
  py::class_<PyDistribution>(m, "Distribution",
                             "A distribution of values: gains, intercepts, encoders, eval points.")
      .def(
          "sample",
          [](const PyDistribution& d, std::size_t n, std::size_t dims, std::uint64_t seed) {
            Rng rng(seed);
            return d.ptr->sample(n, dims, rng);
          },
          py::arg("n"), py::arg("d") = 1, py::arg("seed") = 0)
      .def("__repr__", [](const PyDistribution& d) { return d.ptr->describe(); });
  m.def(
      "Uniform",
      [](double low, double high) { return PyDistribution{std::make_shared<Uniform>(low, high)}; },
      py::arg("low"), py::arg("high"), "Uniform on [low, high).");
  m.def(
      "Gaussian",
      [](double mean, double std) { return PyDistribution{std::make_shared<Gaussian>(mean, std)}; },
      py::arg("mean"), py::arg("std"), "Normal with mean and standard deviation std.");
  m.def(
      "Choice",
      [](const py::object& options, std::vector<double> weights) {
        return PyDistribution{
            std::make_shared<Choice>(samples_of(options, "Choice", "options"), std::move(weights))};
      },
      py::arg("options"), py::arg("weights") = std::vector<double>{},
      "Rows of options, drawn with probabilities proportional to weights.");
  m.def(
      "LinSpace",
      [](double low, double high) { return PyDistribution{std::make_shared<LinSpace>(low, high)}; },
      py::arg("low"), py::arg("high"), "Evenly spaced values from low to high inclusive.");
  m.def(
      "UniformHypersphere",
      [](bool surface) { return PyDistribution{std::make_shared<UniformHypersphere>(surface)}; },
      py::arg("surface") = false, "Uniform in the unit ball, or on its surface.");
  m.def(
      "Samples",
      [](const py::object& values) {
        return PyDistribution{to_distribution(values, "Samples", "values")};
      },
      py::arg("values"), "Explicit values, one row per sample.");

  py::class_<frontend::RandomSparse>(
      m, "RandomSparse",
      "A transform between two .neurons ends: each (post, pre) pair connected with probability "
      "p, with a weight (a number, or a distribution drawn once per synapse), sampled when the "
      "model is built (a model file's {random_sparse: {p, weight, seed, allow_self}}).")
      .def(py::init([](double p, const py::object& weight, std::optional<std::uint64_t> seed,
                       bool allow_self) {
             frontend::RandomSparse r{p, to_distribution(weight, "RandomSparse", "weight"), seed,
                                      allow_self};
             frontend::Transform::random_sparse(r);  // checks it now, where it is written
             return r;
           }),
           py::arg("p"), py::arg("weight"), py::arg("seed") = py::none(),
           py::arg("allow_self") = false)
      .def_readonly("p", &frontend::RandomSparse::p)
      .def_readonly("seed", &frontend::RandomSparse::seed)
      .def_readonly("allow_self", &frontend::RandomSparse::allow_self);

  py::class_<PyNeuronType>(m, "NeuronType", "A neuron type with its parameters.")
      .def(py::init([](const std::string& name, const py::object& base, const py::kwargs& params) {
             NeuronTypePtr base_type;
             if (!base.is_none()) {
               if (!py::isinstance<PyNeuronType>(base))
                 throw ValidationError(name, "base",
                                       "expected a NeuronType such as nefsim.Tanh(), got " +
                                           std::string(py::str(py::repr(base))));
               base_type = base.cast<const PyNeuronType&>().ptr;
             }
             return PyNeuronType{
                 make_neuron_type(name, number_params(params, name), std::move(base_type))};
           }),
           py::arg("name"), py::arg("base") = py::none(),
           "A registered neuron type by name (nefsim.neuron_types()), with its numeric "
           "parameters; a rate-to-spike type (regular_spiking, stochastic_spiking, "
           "poisson_spiking) also takes its base rate type, e.g. NeuronType('regular_spiking', "
           "base=NeuronType('tanh')).")
      .def_property_readonly("name", [](const PyNeuronType& t) { return t.ptr->name(); })
      .def_property_readonly("params", [](const PyNeuronType& t) { return t.ptr->params(); })
      .def_property_readonly("base",
                             [](const PyNeuronType& t) -> py::object {
                               const NeuronType* b = t.ptr->base();
                               if (!b) return py::none();
                               // Shares the wrapper's ownership: the base lives as long as it.
                               return py::cast(PyNeuronType{NeuronTypePtr(t.ptr, b)});
                             })
      .def_property_readonly("state_names",
                             [](const PyNeuronType& t) { return t.ptr->state_names(); })
      .def("__repr__", [](const PyNeuronType& t) { return t.ptr->describe(); });
  m.def("neuron_types", &neuron_type_names, "The registered neuron types' names.");

  py::class_<PySolver>(m, "Solver", "A decoder solver with its parameters.")
      .def(py::init([](const std::string& name, const py::kwargs& params) {
             return PySolver{make_solver(name, number_params(params, name))};
           }),
           py::arg("name"), "A registered solver by name (nefsim.solvers()).")
      .def(
          "solve",
          [](const PySolver& s, const py::object& A, const py::object& Y) {
            const Eigen::MatrixXd a = to_matrix(A, s.ptr->name(), "A");
            const bool vector = py::module_::import("numpy").attr("ndim")(Y).cast<int>() == 1;
            Eigen::MatrixXd y = to_matrix(Y, s.ptr->name(), "Y");
            if (vector) y.transposeInPlace();
            SolveInfo info;
            const Eigen::MatrixXd x = s.ptr->solve(a, y, info);
            py::dict d;
            d["rmses"] = info.rmses;
            d["method"] = info.method;
            d["time"] = info.seconds;
            return py::make_tuple(vector ? py::cast(Eigen::VectorXd(x.col(0))) : py::cast(x), d);
          },
          py::arg("A"), py::arg("Y"),
          "(X, info) with A X ~ Y: A the activities (eval points x neurons), Y the targets (eval "
          "points x values, or a vector), as a Nengo solver's __call__(A, Y).")
      .def_property_readonly("name", [](const PySolver& s) { return s.ptr->name(); })
      .def_property_readonly("params", [](const PySolver& s) { return s.ptr->params(); })
      .def_property_readonly("compositional",
                             [](const PySolver& s) { return s.ptr->compositional(); })
      .def("__repr__", [](const PySolver& s) { return s.ptr->describe(); });
  m.def("solvers", &solver_names, "The registered solvers' names.");
  m.def(
      "_lstsq_drop",
      [](double drop, const PySolver& solver1, const PySolver& solver2) {
        return PySolver{std::make_shared<LstsqDrop>(drop, solver1.ptr, solver2.ptr)};
      },
      py::arg("drop"), py::arg("solver1"), py::arg("solver2"),
      "Nengo's LstsqDrop with any two solvers (nefsim.LstsqDrop).");

  // The transfer function Nengo gives a LinearFilter: Lowpass [1] / [tau, 1], Alpha [1] /
  // [tau^2, 2 tau, 1]; None for the others.
  const auto transfer = [](const Synapse& s, bool numerator) -> py::object {
    switch (s.kind) {
      case Synapse::Kind::lowpass:
        return py::cast(numerator ? std::vector<double>{1.0} : std::vector<double>{s.tau, 1.0});
      case Synapse::Kind::alpha:
        return py::cast(numerator ? std::vector<double>{1.0}
                                  : std::vector<double>{s.tau * s.tau, 2 * s.tau, 1.0});
      case Synapse::Kind::linear_filter: return py::cast(numerator ? s.num : s.den);
      default: return py::none();
    }
  };
  py::class_<Synapse>(m, "Synapse",
                      "A synapse filter: Lowpass(tau), Alpha(tau), LinearFilter(num, den, "
                      "analog) or Triangle(t). Every synapse delays by one step, as Nengo's "
                      "do; synapse=None is a direct connection.")
      .def_property_readonly("kind",
                             [](const Synapse& s) {
                               switch (s.kind) {
                                 case Synapse::Kind::lowpass: return "lowpass";
                                 case Synapse::Kind::alpha: return "alpha";
                                 case Synapse::Kind::linear_filter: return "linear_filter";
                                 case Synapse::Kind::triangle: return "triangle";
                                 case Synapse::Kind::none: break;
                               }
                               return "none";
                             })
      .def_readonly("tau", &Synapse::tau, "Lowpass' or Alpha's time constant (Triangle's t).")
      .def_property_readonly(
          "t",
          [](const Synapse& s) -> py::object {
            return s.kind == Synapse::Kind::triangle ? py::cast(s.tau) : py::none();
          },
          "Triangle's length in seconds (None for the others).")
      .def_property_readonly(
          "num", [=](const Synapse& s) { return transfer(s, true); },
          "The transfer function's numerator, highest power first (None for Triangle).")
      .def_property_readonly(
          "den", [=](const Synapse& s) { return transfer(s, false); },
          "The transfer function's denominator, highest power first (None for Triangle).")
      .def_property_readonly(
          "analog",
          [](const Synapse& s) { return s.kind != Synapse::Kind::linear_filter || s.analog; },
          "Whether num and den are in s (continuous) rather than z (discrete).")
      .def(
          "discretize",
          [](const Synapse& s, double dt) {
            const DiscreteFilter f = discretize(s, dt);
            return py::make_tuple(f.a, f.b);
          },
          py::arg("dt"),
          "The discrete filter at step dt as (a, b): y[k] = sum_i a[i] y[k-1-i] + sum_j b[j] "
          "x[k-j], y[k] depending on x[k] as in Nengo; the simulator reads it a step later.")
      .def("__eq__", [](const Synapse& a, const Synapse& b) { return a == b; })
      .def("__repr__", &Synapse::describe);
  m.def("Lowpass", &Synapse::lowpass, py::arg("tau"),
        "A first-order lowpass filter, 1 / (tau s + 1); tau = 0 does not filter but still "
        "delays by one step, as Nengo's Lowpass(0).");
  m.def("Alpha", &Synapse::alpha, py::arg("tau"),
        "An alpha filter (two lowpasses), 1 / (tau s + 1)^2; tau = 0 as Lowpass(0).");
  m.def(
      "LinearFilter",
      [](py::handle num, py::handle den, bool analog) {
        const auto coefficients = [](py::handle v, const char* attr) {
          const Eigen::VectorXd c = to_vector(v, "synapse", attr);
          return std::vector<double>(c.data(), c.data() + c.size());
        };
        return Synapse::linear_filter(coefficients(num, "num"), coefficients(den, "den"), analog);
      },
      py::arg("num"), py::arg("den"), py::arg("analog") = true,
      "A linear filter num / den, highest power first, as Nengo's LinearFilter: in s, "
      "discretised by zero-order hold at the simulator's dt (analog=True), or in z as given "
      "(analog=False). Without direct feedthrough (len(num) < len(den)) the output depends on "
      "this step's input, as in Nengo.");
  m.def("Triangle", &Synapse::triangle, py::arg("t"),
        "Nengo's triangular FIR filter of length t seconds (round(t / dt) + 1 taps); t = 0 "
        "passes its input through (with the one-step delay).");

  py::class_<Pes>(m, "PES",
                  "Prescribed error sensitivity: decoders (or a neuron pre's weights) learned "
                  "online from an error.")
      .def(py::init([](double learning_rate, const py::object& pre_synapse) {
             return Pes::make(learning_rate, to_synapse(pre_synapse, "pes.pre_synapse"));
           }),
           py::arg("learning_rate") = 1e-4, py::arg("pre_synapse") = 0.005)
      .def_readonly("learning_rate", &Pes::learning_rate)
      .def_readonly("pre_synapse", &Pes::pre_synapse)
      .def("__repr__", &Pes::describe);

  // An unset post_synapse is the pre_synapse (Nengo's Default); None is no synapse.
  const auto post_synapse = [](const py::object& v, const std::string& object) {
    return v.is(py::ellipsis()) ? std::nullopt : std::optional<Synapse>(to_synapse(v, object));
  };
  py::class_<Bcm>(m, "BCM",
                  "Bienenstock-Cooper-Munro: neuron-to-neuron weights learned from the pre and "
                  "post activities and the post's mean (theta).")
      .def(py::init([post_synapse](double learning_rate, const py::object& pre,
                                   const py::object& post, const py::object& theta) {
             return Bcm::make(learning_rate, to_synapse(pre, "bcm.pre_synapse"),
                              post_synapse(post, "bcm.post_synapse"),
                              to_synapse(theta, "bcm.theta_synapse"));
           }),
           py::arg("learning_rate") = 1e-9, py::arg("pre_synapse") = 0.005,
           py::arg_v("post_synapse", py::ellipsis(), "pre_synapse"), py::arg("theta_synapse") = 1.0)
      .def_readonly("learning_rate", &Bcm::learning_rate)
      .def_readonly("pre_synapse", &Bcm::pre_synapse)
      .def_readonly("post_synapse", &Bcm::post_synapse)
      .def_readonly("theta_synapse", &Bcm::theta_synapse)
      .def("__repr__", &Bcm::describe);
  py::class_<Oja>(m, "Oja",
                  "Oja: neuron-to-neuron weights learned Hebbian-ly, with a forgetting term "
                  "beta * post^2 * weight.")
      .def(py::init([post_synapse](double learning_rate, const py::object& pre,
                                   const py::object& post, double beta) {
             return Oja::make(learning_rate, to_synapse(pre, "oja.pre_synapse"),
                              post_synapse(post, "oja.post_synapse"), beta);
           }),
           py::arg("learning_rate") = 1e-6, py::arg("pre_synapse") = 0.005,
           py::arg_v("post_synapse", py::ellipsis(), "pre_synapse"), py::arg("beta") = 1.0)
      .def_readonly("learning_rate", &Oja::learning_rate)
      .def_readonly("beta", &Oja::beta)
      .def_readonly("pre_synapse", &Oja::pre_synapse)
      .def_readonly("post_synapse", &Oja::post_synapse)
      .def("__repr__", &Oja::describe);
  py::class_<Voja>(m, "Voja",
                   "Vector Oja: the post ensemble's encoders learn to follow its input "
                   "(connection.learning_rule takes a scalar learning signal, 0 normal, -1 off).")
      .def(py::init([](double learning_rate, const py::object& post) {
             return Voja::make(learning_rate, to_synapse(post, "voja.post_synapse"));
           }),
           py::arg("learning_rate") = 1e-2, py::arg("post_synapse") = 0.005)
      .def_readonly("learning_rate", &Voja::learning_rate)
      .def_readonly("post_synapse", &Voja::post_synapse)
      .def("__repr__", &Voja::describe);

  py::class_<PyExpr>(m, "Expression",
                     "An expression of x[i] (and t in a node), such as 'x[0] * x[1], x[0]': "
                     "nefsim.expr(text) where a function or a node output is taken.")
      .def(py::init([](std::string text) { return PyExpr{std::move(text)}; }), py::arg("text"))
      .def_readonly("text", &PyExpr::text)
      .def("__repr__", [](const PyExpr& e) {
        return "expr(" + py::repr(py::str(e.text)).cast<std::string>() + ")";
      });
  m.def(
      "expr", [](std::string text) { return PyExpr{std::move(text)}; }, py::arg("text"),
      "An expression, such as nefsim.expr('x[0] * x[1] + sin(x[2])'), for connect(function=...) "
      "or node(output=..., size_in=...); docs/model-files.md lists its functions.");

  py::class_<PyDesign>(m, "Design",
                       "A transform designed when the model is built, such as LQR gains on a "
                       "plant: nefsim.Design('lqr', plant='cart', Q=..., R=...).")
      .def(py::init([](std::string type, const py::kwargs& params) {
             return PyDesign{std::move(type), py::dict(params)};
           }),
           py::arg("type"))
      .def_readonly("type", &PyDesign::type)
      .def_readonly("params", &PyDesign::params)
      .def("__repr__", [](const PyDesign& d) {
        return "Design('" + d.type + "', " + py::repr(d.params).cast<std::string>() + ")";
      });
}

namespace {

// Runs f, an ExpressionError becoming a ValidationError at what.attr that names the character.
template <class F>
auto placed(const PyExpr& e, const std::string& what, const char* attr, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const ExpressionError& error) {
    throw ValidationError(what, attr,
                          error.message() + " (at character " + std::to_string(error.offset() + 1) +
                              " of '" + e.text + "')");
  }
}

}  // namespace

ValueFunction expression_function_of(const PyExpr& e, const std::string& what) {
  return placed(e, what, "function", [&] { return expression_function(e.text); });
}

NodeModelPtr expression_node_of(const PyExpr& e, std::size_t size_in, const std::string& what) {
  return placed(e, what, "output", [&] { return expression_node(e.text, size_in); });
}

}  // namespace nefsim::python
