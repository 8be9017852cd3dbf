#pragma once
// The pieces of the _nefsim module, one file each: errors (the exception classes), values
// (distributions, neuron types, solvers, synapses, learning rules, transforms), network (the
// Network builder and its objects) and run (Simulator, reports, load, map, sweep).

#include <string>

#include <pybind11/pybind11.h>

#include "nefsim/core/distributions.hpp"
#include "nefsim/core/neuron_types.hpp"
#include "nefsim/core/node_model_registry.hpp"
#include "nefsim/core/solvers.hpp"
#include "nefsim/core/synapse.hpp"
#include "nefsim/frontend/network.hpp"

namespace nefsim::python {

namespace py = pybind11;

void bind_errors(py::module_& m);
void bind_values(py::module_& m);
void bind_network(py::module_& m);
void bind_run(py::module_& m);
void bind_node_models(py::module_& m);
void bind_processes(py::module_& m);

// The values' Python forms hold the library's shared pointers to const objects, which
// pybind11 cannot hold directly.
struct PyDistribution {
  DistributionPtr ptr;
};
struct PyNeuronType {
  NeuronTypePtr ptr;
};
struct PySolver {
  SolverPtr ptr;
};
/// A transform designed on the network it is used in (`nefsim.lqr(plant=..., Q=..., R=...)`):
/// the registry's design type and its parameters, made when a connection names it.
struct PyDesign {
  std::string type;
  py::dict params;
};

/// An expression (nefsim.expr("x[0] * x[1]")): its text, compiled where it is used, as a
/// connection's function (of x) or a node's output (of t and x).
struct PyExpr {
  std::string text;
};
/// The expression's compiled forms; an error names the character it concerns, what.attr and
/// the text (nefsim/core/expression.hpp).
ValueFunction expression_function_of(const PyExpr& e, const std::string& what);
NodeModelPtr expression_node_of(const PyExpr& e, std::size_t size_in, const std::string& what);

/// A registered node model made on its own (nefsim.NodeModel('cart_pendulum', ...)), to step
/// from Python, to design a transform on, or to put into a network as it is.
struct PyNodeModel {
  NodeModelPtr ptr;
};

/// The shipped node models and transform designs.
const NodeModelRegistry& registry();
/// Finds a design's nodes by name in `find` (a network's, or a dict of node models).
TransformDesignPtr make_design(const PyDesign& d, const NodeResolver& find,
                               const std::string& what);

/// A Python or NumPy number, not a bool.
bool is_number(py::handle v);
/// A Distribution, or explicit values (a number or an array: every row one sample).
/// Anything else is a ValidationError naming object.attr.
DistributionPtr to_distribution(py::handle v, const std::string& object, const std::string& attr);
/// None: no synapse; a number: Lowpass(tau); or a Synapse.
Synapse to_synapse(py::handle v, const std::string& object);
/// A number, a 1-D array (the diagonal), a 2-D array (post x pre), a scipy.sparse matrix.
frontend::Transform to_transform(py::handle v, const std::string& object);
/// A Python sequence or array of numbers as a matrix (a 1-D one as one row or one column).
Eigen::MatrixXd to_matrix(py::handle v, const std::string& object, const std::string& attr);
Eigen::VectorXd to_vector(py::handle v, const std::string& object, const std::string& attr);

}  // namespace nefsim::python
