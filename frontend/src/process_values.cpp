#include "process_values.hpp"

#include <utility>

#include "nefsim/core/processes.hpp"

namespace nefsim::frontend::yaml {
namespace {

// A number (one value) or a list of numbers.
Eigen::VectorXd read_values(const Value& v) {
  return v.node.IsScalar() ? Eigen::VectorXd::Constant(1, read_double(v)) : read_vector(v);
}

// `size`: at least 1, and the implied size where the context fixes one.
std::size_t read_size(const Fields& p, std::optional<std::size_t> implied) {
  const auto x = p.get("size");
  if (!x) return implied.value_or(1);
  const int n = read_int(*x);
  if (n < 1) x->fail("must be >= 1 (got " + std::to_string(n) + ")");
  const auto size = static_cast<std::size_t>(n);
  if (implied && size != *implied)
    x->fail("must be " + std::to_string(*implied) + ", one value per neuron (got " +
            std::to_string(size) + "); leave it out to take that");
  return size;
}

std::optional<std::uint64_t> read_seed(const Fields& p) {
  const auto x = p.get("seed");
  return x ? std::optional(read_uint64(*x)) : std::nullopt;
}

double optional_double(const Fields& p, const char* key, double fallback) {
  const auto x = p.get(key);
  return x ? read_double(*x) : fallback;
}

// {mean: 0, std: 1, size: 1, scale: true, seed: ...}, every field optional (Nengo's defaults).
NodeModelPtr white_noise(const Fields& p, std::optional<std::size_t> implied) {
  p.check_known({"mean", "std", "size", "scale", "seed"});
  const std::size_t size = read_size(p, implied);
  const double mean = optional_double(p, "mean", 0.0), stddev = optional_double(p, "std", 1.0);
  const auto scale = p.get("scale");
  const bool scaled = scale ? read_bool(*scale) : true;
  const auto seed = read_seed(p);
  return p.guard([&] { return white_noise_node(size, mean, stddev, scaled, seed); });
}

// {period, high, rms: 0.5, y0, size: 1, seed}.
NodeModelPtr white_signal(const Fields& p, std::optional<std::size_t> implied) {
  p.check_known({"period", "high", "rms", "y0", "size", "seed"});
  const double period = read_double(p.require("period")), high = read_double(p.require("high"));
  const double rms = optional_double(p, "rms", 0.5);
  const auto y0_value = p.get("y0");
  const std::optional<double> y0 = y0_value ? std::optional(read_double(*y0_value)) : std::nullopt;
  const std::size_t size = read_size(p, implied);
  const auto seed = read_seed(p);
  return p.guard([&] { return white_signal_node(size, period, high, rms, y0, seed); });
}

// {data: {t0: value, t1: value, ...}, interpolation: zero|linear}; every value of the first's
// size, checked here so that the message points at the value.
NodeModelPtr piecewise(const Fields& p) {
  p.check_known({"data", "interpolation"});
  const Value data = p.require("data");
  const Fields entries(data);
  if (entries.size() == 0) data.fail("needs at least one time: value entry");
  std::vector<std::pair<double, Eigen::VectorXd>> points;
  for (const auto& [key, value] : entries.entries()) {
    Eigen::VectorXd y = read_values(value);
    if (!points.empty() && y.size() != points.front().second.size())
      value.fail("has " + std::to_string(y.size()) + " values, but the first time's has " +
                 std::to_string(points.front().second.size()));
    points.emplace_back(read_double(key), std::move(y));
  }
  Interpolation interpolation = Interpolation::zero;
  if (const auto x = p.get("interpolation")) {
    const std::string text = read_string(*x);
    check_choice(*x, text, {"zero", "linear"}, "interpolation");
    if (text == "linear") interpolation = Interpolation::linear;
  }
  return p.guard([&] { return piecewise_node(std::move(points), interpolation); });
}

// {inputs: [[...], ...], presentation_time}; an input may be a number.
NodeModelPtr present_input(const Fields& p) {
  p.check_known({"inputs", "presentation_time"});
  const Value list = p.require("inputs");
  std::vector<Eigen::VectorXd> inputs;
  for (const Value& item : read_list(list)) {
    inputs.push_back(read_values(item));
    if (inputs.back().size() != inputs.front().size())
      item.fail("has " + std::to_string(inputs.back().size()) +
                " values, but the first input has " + std::to_string(inputs.front().size()));
  }
  if (inputs.empty()) list.fail("needs at least one input");
  const double time = read_double(p.require("presentation_time"));
  return p.guard([&] { return present_input_node(std::move(inputs), time); });
}

}  // namespace

const std::vector<std::string>& process_kinds() {
  static const std::vector<std::string> kinds{"white_noise", "white_signal", "piecewise",
                                              "present_input"};
  return kinds;
}

NodeModelPtr read_process(const std::string& kind, const Value& arg,
                          std::optional<std::size_t> implied_size) {
  if (kind == "white_noise" && is_null(arg)) return white_noise_node(implied_size.value_or(1));
  const Fields p(arg);
  if (kind == "white_noise") return white_noise(p, implied_size);
  if (kind == "white_signal") return white_signal(p, implied_size);
  if (kind == "piecewise") return piecewise(p);
  return present_input(p);
}

NodeModelPtr read_process(const Value& v, std::optional<std::size_t> implied_size) {
  const auto [kind, arg] = single_entry(v, process_kinds(), "process");
  return read_process(kind, arg, implied_size);
}

}  // namespace nefsim::frontend::yaml
