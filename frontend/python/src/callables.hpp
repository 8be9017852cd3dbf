#pragma once
// Python callables inside a model: a node's output f(t) or f(t, x), called once per step, and
// a connection's function, evaluated on the eval points when the model is built. The
// simulation runs with the GIL released; each call takes it back for as long as it lasts.

#include <cstddef>
#include <string>

#include "bindings.hpp"
#include "nefsim/core/node_model.hpp"
#include "nefsim/core/value_function.hpp"

namespace nefsim::python {

/// A node computing f(t) (size_in 0) or f(t, x) (size_in > 0) with size_out outputs; a
/// return value of another size, or an exception, fails the run naming the node.
NodeModelPtr python_node(py::function f, std::size_t size_in, std::size_t size_out,
                         const std::string& node);
/// The number of values f returns for t = 0 and, when size_in > 0, x = 0 (how Nengo sizes a
/// node whose size_out is not given).
std::size_t python_output_size(const py::function& f, std::size_t size_in, const std::string& node);
/// y = f(x) for a connection; its output size is what f returns for x = 0.
ValueFunction python_function(py::function f, const std::string& connection);

}  // namespace nefsim::python
