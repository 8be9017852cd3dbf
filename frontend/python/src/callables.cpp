#include "callables.hpp"

#include <memory>
#include <span>

#include <pybind11/numpy.h>

#include "nefsim/core/errors.hpp"

namespace nefsim::python {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A Python object shared by the C++ copies of a model (each simulator clones its nodes, with
// the GIL released): copies count references in C++, and the last one lets go of the object
// with the GIL held.
using Shared = std::shared_ptr<py::function>;
Shared share(py::function f) {
  return {new py::function(std::move(f)), [](py::function* p) {
            if (!Py_IsInitialized()) return;  // the interpreter has gone; so has the object
            const py::gil_scoped_acquire gil;
            delete p;
          }};
}

// The values f returned, as doubles, or a SimulationError saying what it returned instead.
Array returned(const py::object& r, const std::string& what) {
  try {
    Array a = Array::ensure(r);
    if (a) return a;
  } catch (const py::error_already_set&) {
  }
  PyErr_Clear();
  throw SimulationError(what + " returned " + std::string(py::str(py::repr(r))) + ", not numbers");
}

py::array_t<double> zeros(std::size_t n) {
  py::array_t<double> a(static_cast<py::ssize_t>(n));
  std::fill_n(a.mutable_data(), n, 0.0);
  return a;
}

// Calls f and copies its values into out; Python's exceptions become the run's error.
template <class Call>
void call_into(const Call& call, std::span<double> out, const std::string& what) {
  const py::gil_scoped_acquire gil;
  Array a;
  try {
    const py::object r = call();
    if (out.empty()) return;  // a sink (size_out 0): what it returns, None say, is not used
    a = returned(r, what);
  } catch (py::error_already_set& e) {
    throw SimulationError(what + " raised " + std::string(e.what()));
  }
  if (static_cast<std::size_t>(a.size()) != out.size())
    throw SimulationError(what + " returned " + std::to_string(a.size()) + " values, expected " +
                          std::to_string(out.size()));
  std::copy_n(a.data(), out.size(), out.data());
}

py::array_t<double> array_of(std::span<const double> x) {
  py::array_t<double> a(static_cast<py::ssize_t>(x.size()));
  std::copy(x.begin(), x.end(), a.mutable_data());
  return a;
}

class PythonNode final : public NodeModel {
 public:
  PythonNode(Shared f, std::size_t size_in, std::size_t size_out, const std::string& node)
      : f_(std::move(f)),
        size_in_(size_in),
        size_out_(size_out),
        what_("the Python function of node '" + node + "'") {}
  std::size_t size_in() const override { return size_in_; }
  std::size_t size_out() const override { return size_out_; }
  // f(t, x) sees this step's x, as Nengo's node functions do.
  bool direct_feedthrough() const override { return size_in_ > 0; }
  bool stateful() const override { return false; }
  void output(double t, std::span<const double> in, std::span<double> out) override {
    call_into([&] { return size_in_ ? (*f_)(t, array_of(in)) : (*f_)(t); }, out, what_);
  }
  std::unique_ptr<NodeModel> clone() const override { return std::make_unique<PythonNode>(*this); }
  std::string describe() const override {
    const py::gil_scoped_acquire gil;
    return "python(" + std::string(py::str(py::getattr(*f_, "__name__", py::str("function")))) +
           ")";
  }

 private:
  Shared f_;
  std::size_t size_in_, size_out_;
  std::string what_;
};

}  // namespace

NodeModelPtr python_node(py::function f, std::size_t size_in, std::size_t size_out,
                         const std::string& node) {
  return std::make_shared<PythonNode>(share(std::move(f)), size_in, size_out, node);
}

std::size_t python_output_size(const py::function& f, std::size_t size_in,
                               const std::string& node) {
  const py::object r = size_in ? f(0.0, zeros(size_in)) : f(0.0);
  if (r.is_none()) return 0;  // a sink, as Nengo sizes one
  try {
    return static_cast<std::size_t>(returned(r, "its Python function").size());
  } catch (const SimulationError& e) {
    throw ValidationError("node '" + node + "'", "output", e.what());
  }
}

ValueFunction python_function(py::function f, const std::string& connection) {
  const Shared shared = share(std::move(f));
  const std::string what = "the Python function of connection '" + connection + "'";
  ValueFunction v;
  v.name = "python";
  v.fn = [shared, what](std::span<const double> x, std::span<double> y) {
    call_into([&] { return (*shared)(array_of(x)); }, y, what);
  };
  v.size_out = [shared, what](std::size_t size_in) {
    const py::gil_scoped_acquire gil;
    try {
      return static_cast<std::size_t>(returned((*shared)(zeros(size_in)), what).size());
    } catch (py::error_already_set& e) {
      throw BuildError(what + " raised " + std::string(e.what()) + " at x = 0");
    }
  };
  return v;
}

}  // namespace nefsim::python
