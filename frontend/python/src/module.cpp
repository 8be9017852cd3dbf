// _nefsim: the binding module behind the nefsim package (frontend/python/nefsim).

#include "bindings.hpp"

PYBIND11_MODULE(_nefsim, m) {
  m.doc() = "nefsim's C++ engine: the Network builder and the run API.";
  nefsim::python::bind_errors(m);
  nefsim::python::bind_values(m);
  nefsim::python::bind_node_models(m);
  nefsim::python::bind_processes(m);
  nefsim::python::bind_network(m);
  nefsim::python::bind_run(m);
}
