// Nengo's processes (core/processes.hpp) as nefsim.NodeModel values, named as Nengo's
// classes: net.node("n", nefsim.WhiteNoise(size=2, std=0.1)), or an ensemble's noise=.

#include "nefsim/core/processes.hpp"

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "nefsim/core/errors.hpp"

namespace nefsim::python {
namespace {

// A number or a flat sequence of numbers: one value or a vector.
Eigen::VectorXd values(py::handle v, const std::string& object, const std::string& attr) {
  if (is_number(v)) return Eigen::VectorXd::Constant(1, v.cast<double>());
  return to_vector(v, object, attr);
}

PyNodeModel piecewise(const py::dict& data, const std::string& interpolation) {
  if (interpolation != "zero" && interpolation != "linear")
    throw ValidationError("Piecewise", "interpolation",
                          "must be 'zero' or 'linear' (got '" + interpolation + "')");
  std::vector<std::pair<double, Eigen::VectorXd>> points;
  for (const auto& [time, value] : data) {
    if (!is_number(time))
      throw ValidationError(
          "Piecewise", "data",
          "keys must be times (numbers), got " + std::string(py::str(py::repr(time))));
    points.emplace_back(time.cast<double>(), values(value, "Piecewise", "data"));
  }
  return {piecewise_node(std::move(points),
                         interpolation == "zero" ? Interpolation::zero : Interpolation::linear)};
}

PyNodeModel present_input(const py::sequence& inputs, double presentation_time) {
  std::vector<Eigen::VectorXd> rows;
  for (const auto& row : inputs) rows.push_back(values(row, "PresentInput", "inputs"));
  return {present_input_node(std::move(rows), presentation_time)};
}

}  // namespace

void bind_processes(py::module_& m) {
  m.def(
      "WhiteNoise",
      [](std::size_t size, double mean, double stddev, bool scale,
         std::optional<std::uint64_t> seed) {
        return PyNodeModel{white_noise_node(size, mean, stddev, scale, seed)};
      },
      py::kw_only(), py::arg("size") = 1, py::arg("mean") = 0.0, py::arg("std") = 1.0,
      py::arg("scale") = true, py::arg("seed") = py::none(),
      "Nengo's WhiteNoise(Gaussian(mean, std), scale): fresh Gaussian values each step, times "
      "1/sqrt(dt) when scale. Seeded from the network seed and the node's name unless seed.");
  m.def(
      "WhiteSignal",
      [](double period, double high, double rms, std::optional<double> y0, std::size_t size,
         std::optional<std::uint64_t> seed) {
        return PyNodeModel{white_signal_node(size, period, high, rms, y0, seed)};
      },
      py::arg("period"), py::arg("high"), py::kw_only(), py::arg("rms") = 0.5,
      py::arg("y0") = py::none(), py::arg("size") = 1, py::arg("seed") = py::none(),
      "Nengo's WhiteSignal: band-limited to `high` Hz, periodic in `period`, with this rms.");
  m.def("Piecewise", &piecewise, py::arg("data"), py::arg("interpolation") = "zero",
        "Nengo's Piecewise({t: value, ...}, interpolation='zero'|'linear').");
  m.def("PresentInput", &present_input, py::arg("inputs"), py::arg("presentation_time"),
        "Nengo's PresentInput: each input in turn for presentation_time seconds, cycling.");
}

}  // namespace nefsim::python
