// nefsim.NodeModel: a registered node model (a plant, a controller) made on its own, so that
// Python can step it (nengo.Simulator runs it this way inside a nengo.Network), design a
// transform on it (nefsim.design: LQR gains on a plant), or hand it to a network as it is
// (net.node(name, model); nefsim.nengo runs it so, natively).

#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/models/node_model_types.hpp"
#include "node_params.hpp"

namespace nefsim::python {

const NodeModelRegistry& registry() { return models::shipped_node_models(); }

namespace {

std::string known(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

// Finds other node models (an LQR's plant) by name in `nodes`, a dict of nefsim.NodeModel.
NodeResolver dict_resolver(const py::dict& nodes) {
  return [nodes](const std::string& name, const ParamValues& from, const std::string& param) {
    const py::str key(name);
    if (!nodes.contains(key) || !py::isinstance<PyNodeModel>(nodes[key]))
      from.fail(param, "there is no nefsim.NodeModel '" + name + "' in nodes");
    return nodes[key].cast<const PyNodeModel&>().ptr;
  };
}

PyNodeModel make_node_model(const std::string& type_name, const py::dict& nodes,
                            const py::kwargs& params) {
  const NodeModelType* type = registry().find_node_model(type_name);
  if (!type)
    throw ValidationError(
        "NodeModel", "type",
        "no node model '" + type_name + "' (known: " + known(registry().node_model_names()) + ")");
  return {type->make(read_params(params, type_name, type->schema), dict_resolver(nodes))};
}

// One running instance: each call is one step of a simulator, the output of the step's time
// (reading this step's input when the model has direct feedthrough), then the advance with it.
// A model that depends on the step or a seed (a process) runs as its for_run copy.
class Stepper {
 public:
  Stepper(const NodeModel& m, double dt, std::uint64_t seed)
      : m_(for_run(m, dt, seed)), in_(m_->size_in()), out_(m_->size_out()) {}
  py::array_t<double> step(double t, const std::optional<py::handle>& x) {
    if (x && !x->is_none()) {
      const Eigen::VectorXd v = to_vector(*x, "NodeModel step", "x");
      if (static_cast<std::size_t>(v.size()) != in_.size())
        throw ValidationError(
            "NodeModel step", "x",
            "expected " + std::to_string(in_.size()) + " values, got " + std::to_string(v.size()));
      std::copy(v.data(), v.data() + v.size(), in_.begin());
    } else if (!in_.empty()) {
      throw ValidationError("NodeModel step", "x",
                            "the model takes " + std::to_string(in_.size()) + " inputs");
    }
    m_->output(t,
               m_->direct_feedthrough() ? std::span<const double>(in_) : std::span<const double>(),
               out_);
    m_->advance(t, in_);
    return py::array_t<double>(static_cast<py::ssize_t>(out_.size()), out_.data());
  }

 private:
  static std::unique_ptr<NodeModel> for_run(const NodeModel& m, double dt, std::uint64_t seed) {
    if (!(dt > 0) || !std::isfinite(dt))
      throw ValidationError("NodeModel stepper", "dt",
                            "must be finite and > 0 (got " + std::to_string(dt) + ")");
    std::unique_ptr<NodeModel> run = m.for_run(seed, dt);
    return run ? std::move(run) : m.clone();
  }
  std::unique_ptr<NodeModel> m_;
  std::vector<double> in_, out_;
};

}  // namespace

TransformDesignPtr make_design(const PyDesign& d, const NodeResolver& find,
                               const std::string& what) {
  const TransformDesignType* type = registry().find_transform_design(d.type);
  if (!type)
    throw ValidationError(what, "transform",
                          "no transform design '" + d.type +
                              "' (known: " + known(registry().transform_design_names()) + ")");
  return type->make(read_params(d.params, d.type, type->schema), find);
}

void bind_node_models(py::module_& m) {
  py::class_<Stepper>(m, "NodeModelStepper",
                      "A running instance of a node model, from NodeModel.stepper().")
      .def("__call__", &Stepper::step, py::arg("t"), py::arg("x") = py::none(),
           "One step at time t with input x: the step's output, then the advance with x.");

  py::class_<PyNodeModel>(m, "NodeModel",
                          "A registered node model with its parameters: "
                          "nefsim.NodeModel('cart_pendulum', links=[{...}], ...). `nodes` names "
                          "the node models it refers to (an LQR controller's plant).")
      .def(py::init(&make_node_model), py::arg("type"), py::arg("nodes") = py::dict())
      .def_property_readonly("size_in", [](const PyNodeModel& n) { return n.ptr->size_in(); })
      .def_property_readonly("size_out", [](const PyNodeModel& n) { return n.ptr->size_out(); })
      .def_property_readonly("direct_feedthrough",
                             [](const PyNodeModel& n) { return n.ptr->direct_feedthrough(); })
      .def(
          "stepper",
          [](const PyNodeModel& n, double dt, std::uint64_t seed) {
            return Stepper(*n.ptr, dt, seed);
          },
          py::arg("dt") = 0.001, py::arg("seed") = 0,
          "A fresh instance in the model's initial state, stepped by calling it; a process "
          "(nefsim.WhiteNoise, ...) runs with step dt and, unless it has its own, this seed.")
      .def("__repr__", [](const PyNodeModel& n) { return n.ptr->describe(); });

  m.def(
      "design",
      [](const PyDesign& d, const py::dict& nodes) {
        const DesignedTransform t = make_design(d, dict_resolver(nodes), "design")->design();
        py::dict out;
        out["matrix"] = t.matrix;
        out["gains"] = t.gains;
        return out;
      },
      py::arg("design"), py::arg("nodes"),
      "The transform a Design computes (matrix: what a connection applies; gains: what the "
      "summary reports) on the node models it names: nefsim.design(nefsim.lqr('plant', Q=..., "
      "R=...), nodes={'plant': plant}).");
}

}  // namespace nefsim::python
