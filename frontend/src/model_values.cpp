#include "model_values.hpp"

#include <algorithm>
#include <charconv>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <vector>

#include "expression_values.hpp"

namespace nefsim::frontend::yaml {
namespace {

const std::vector<std::string> kDistributions{"uniform", "gaussian", "choice", "linspace",
                                              "uniform_hypersphere"};

/// [a, b] or {first: a, second: b}, e.g. the low and high of a uniform distribution.
std::pair<double, double> read_pair(const Value& v, const std::string& first,
                                    const std::string& second) {
  if (v.node.IsSequence()) {
    const auto items = read_list(v);
    if (items.size() != 2)
      v.fail("expected [" + first + ", " + second + "], got a list of " +
             std::to_string(items.size()));
    return {read_double(items[0]), read_double(items[1])};
  }
  if (!v.node.IsMap())
    v.fail("expected [" + first + ", " + second + "] or {" + first + ": ..., " + second +
           ": ...}, got " + describe(v.node));
  const Fields f(v);
  f.check_known({first, second});
  return {read_double(f.require(first)), read_double(f.require(second))};
}

/// A list of numbers as a k x 1 matrix, or a list of lists as k x d.
Eigen::MatrixXd read_rows(const Value& v) {
  if (is_nested_list(v)) return read_matrix(v);
  return read_vector(v);
}

/// [v1, v2, ...] or {options: [...], weights: [...]}.
DistributionPtr read_choice(const Value& v) {
  if (v.node.IsSequence()) return v.guard([&] { return std::make_shared<Choice>(read_rows(v)); });
  const Fields f(v);
  f.check_known({"options", "weights"});
  const Eigen::MatrixXd options = read_rows(f.require("options"));
  std::vector<double> weights;
  if (const auto w = f.get("weights")) {
    const Eigen::VectorXd values = read_vector(*w);
    weights.assign(values.begin(), values.end());
  }
  return v.guard([&] { return std::make_shared<Choice>(options, weights); });
}

/// Numeric parameters by name, checked against those of the default instance; the keys in
/// `skip` (a neuron type's "type" and "base") are allowed but not parameters.
std::map<std::string, double> read_params(const Fields& f,
                                          const std::map<std::string, double>& defaults,
                                          const std::vector<std::string>& skip) {
  std::vector<std::string> allowed = skip;
  for (const auto& [name, unused] : defaults) allowed.push_back(name);
  f.check_known(allowed);
  std::map<std::string, double> params;
  for (const auto& [key, value] : f.entries())
    if (std::find(skip.begin(), skip.end(), key.node.Scalar()) == skip.end())
      params[key.node.Scalar()] = read_double(value);
  return params;
}

std::string read_neuron_type_name(const Value& v) {
  std::string type = read_string(v);
  check_choice(v, type, neuron_type_names(), "neuron type");
  return type;
}

/// An integer within [low, high), e.g. a sparse matrix index.
std::size_t read_index(const Value& v, long long low, long long high, const std::string& what) {
  const int i = read_int(v);
  if (i < low || i >= high)
    v.fail(what + " " + std::to_string(i) + " is out of range [" + std::to_string(low) + ", " +
           std::to_string(high) + ")");
  return static_cast<std::size_t>(i);
}

/// {shape: [rows, cols], indices: [[i, j], ...], data: [...]}, no side longer than `largest`.
Transform read_sparse(const Value& v, std::size_t largest) {
  const Fields f(v);
  f.check_known({"shape", "indices", "data"});
  const Value shape_value = f.require("shape");
  const auto shape = read_list(shape_value);
  if (shape.size() != 2)
    shape_value.fail("expected [rows, cols], got a list of " + std::to_string(shape.size()));
  const long long max = std::numeric_limits<int>::max();
  const std::size_t rows = read_index(shape[0], 1, max, "rows");
  const std::size_t cols = read_index(shape[1], 1, max, "cols");
  // Refused before the matrix is made: its column index alone would take 4 bytes a column.
  for (const auto& [side, n] : {std::pair{0, rows}, std::pair{1, cols}})
    if (n > largest)
      shape[static_cast<std::size_t>(side)].fail(
          std::string(side ? "cols " : "rows ") + std::to_string(n) +
          " is more than any object of the model has (the largest has " + std::to_string(largest) +
          " values)");

  const Value data_value = f.require("data");
  const Eigen::VectorXd data = read_vector(data_value);
  const auto indices = read_list(f.require("indices"));
  if (indices.size() != static_cast<std::size_t>(data.size()))
    data_value.fail("has " + std::to_string(data.size()) + " values for " +
                    std::to_string(indices.size()) + " indices");
  std::vector<Eigen::Triplet<double>> triplets;
  std::set<std::pair<std::size_t, std::size_t>> seen;
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const auto ij = read_list(indices[k]);
    if (ij.size() != 2)
      indices[k].fail("expected [row, col], got a list of " + std::to_string(ij.size()));
    const std::size_t i = read_index(ij[0], 0, static_cast<long long>(rows), "row");
    const std::size_t j = read_index(ij[1], 0, static_cast<long long>(cols), "column");
    // Eigen would add repeated entries together, which is rarely what a file means.
    if (!seen.insert({i, j}).second)
      indices[k].fail("repeats the index [" + std::to_string(i) + ", " + std::to_string(j) + "]");
    triplets.emplace_back(static_cast<int>(i), static_cast<int>(j),
                          data(static_cast<Eigen::Index>(k)));
  }
  Eigen::SparseMatrix<double> m(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  m.setFromTriplets(triplets.begin(), triplets.end());
  return Transform::sparse_matrix(m);  // Eigen's SparseMatrix has no move constructor
}

/// {p, weight, seed, allow_self}: random neuron-to-neuron connectivity, sampled at build time.
Transform read_random_sparse(const Value& v) {
  if (!v.node.IsMap())
    v.fail("expected {p: probability, weight: number or distribution, seed, allow_self}, got " +
           describe(v.node));
  const Fields f(v);
  f.check_known({"p", "weight", "seed", "allow_self"});
  RandomSparse r;
  r.p = read_double(f.require("p"));  // checked by Transform::random_sparse, located by guard
  r.weight = read_distribution(f.require("weight"));
  if (const auto s = f.get("seed")) r.seed = read_uint64(*s);
  if (const auto a = f.get("allow_self")) r.allow_self = read_bool(*a);
  return f.guard([&] { return Transform::random_sparse(std::move(r)); });
}

/// The parts of `text` between separators, without surrounding spaces.
std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = std::min(text.find(separator, begin), text.size());
    const std::string part = text.substr(begin, end - begin);
    const std::size_t first = part.find_first_not_of(' ');
    parts.push_back(first == std::string::npos
                        ? ""
                        : part.substr(first, part.find_last_not_of(' ') - first + 1));
    if (end == text.size()) return parts;
    begin = end + 1;
  }
}

}  // namespace

DistributionPtr read_distribution(const Value& v) {
  if (v.node.IsScalar())
    return std::make_shared<Samples>(Eigen::MatrixXd::Constant(1, 1, read_double(v)));
  if (v.node.IsSequence()) return v.guard([&] { return std::make_shared<Samples>(read_rows(v)); });
  if (!v.node.IsMap())
    v.fail("expected a distribution (a mapping with one of the keys " + join(kDistributions) +
           "), a number or a list, got " + describe(v.node));
  const auto [kind, arg] = single_entry(v, kDistributions, "distribution");
  if (kind == "choice") return read_choice(arg);
  if (kind == "uniform_hypersphere") {
    bool surface = false;
    if (!is_null(arg)) {
      const Fields f(arg);
      f.check_known({"surface"});
      if (const auto s = f.get("surface")) surface = read_bool(*s);
    }
    return std::make_shared<UniformHypersphere>(surface);
  }
  if (kind == "gaussian") {
    const auto [mean, std] = read_pair(arg, "mean", "std");
    // Structured bindings are copied into the lambdas: clang before 16 cannot capture them.
    return arg.guard([m = mean, s = std] { return std::make_shared<Gaussian>(m, s); });
  }
  const auto [low, high] = read_pair(arg, "low", "high");
  return arg.guard([uniform = kind == "uniform", lo = low, hi = high]() -> DistributionPtr {
    if (uniform) return std::make_shared<Uniform>(lo, hi);
    return std::make_shared<LinSpace>(lo, hi);
  });
}

Synapse read_synapse(const Value& v) {
  if (is_null(v) || (v.node.IsScalar() && v.node.Scalar() == "none")) return Synapse::none();
  if (v.node.IsScalar()) {
    const double tau = read_double(v);
    return v.guard([&] { return Synapse::lowpass(tau); });
  }
  if (!v.node.IsMap())
    v.fail(
        "expected a time constant, none, {lowpass: tau}, {alpha: tau}, {triangle: t} or "
        "{linear_filter: {num, den, analog}}, got " +
        describe(v.node));
  const auto [kind, arg] =
      single_entry(v, {"lowpass", "alpha", "linear_filter", "triangle"}, "synapse");
  if (kind == "linear_filter") {
    if (!arg.node.IsMap())
      arg.fail("expected {num: [...], den: [...], analog: true}, got " + describe(arg.node));
    const Fields f(arg);
    f.check_known({"num", "den", "analog"});
    const auto coefficients = [&](std::string_view key) {
      const Eigen::VectorXd c = read_vector(f.require(key));
      return std::vector<double>(c.data(), c.data() + c.size());
    };
    std::vector<double> num = coefficients("num"), den = coefficients("den");
    const auto analog = f.get("analog");
    const bool is_analog = analog ? read_bool(*analog) : true;
    return f.guard([&] { return Synapse::linear_filter(num, den, is_analog); });
  }
  const double tau = read_double(arg);
  // A copy, not the structured binding: clang 14 cannot capture one.
  return arg.guard([&, name = kind] {
    if (name == "lowpass") return Synapse::lowpass(tau);
    if (name == "alpha") return Synapse::alpha(tau);
    return Synapse::triangle(tau);
  });
}

SolverPtr read_solver(const Value& v) {
  if (v.node.IsScalar()) {
    const std::string name = read_string(v);
    check_choice(v, name, solver_names(), "solver");
    return v.guard([&] { return make_solver(name); });
  }
  if (!v.node.IsMap())
    v.fail("expected a solver name or {name: {parameters}}, got " + describe(v.node));
  const auto [name, arg] = single_entry(v, solver_names(), "solver");
  if (is_null(arg)) return arg.guard([n = name] { return make_solver(n); });
  const Fields f(arg);
  const auto params = read_params(f, make_solver(name)->params(), {});
  return f.guard([&, n = name] { return make_solver(n, params); });
}

NeuronTypePtr read_neuron(const Value& v) {
  if (v.node.IsScalar()) {
    const std::string type = read_neuron_type_name(v);
    return v.guard([&] { return make_neuron_type(type); });
  }
  const Fields f(v);
  const std::string type = read_neuron_type_name(f.require("type"));
  // A wrapper (regular_spiking, ...) names its base as a neuron type of its own.
  const bool wraps = neuron_type_takes_base(type);
  const NeuronTypePtr base = wraps ? read_neuron(f.require("base")) : nullptr;
  const auto params = read_params(
      f, neuron_type_defaults(type),
      wraps ? std::vector<std::string>{"type", "base"} : std::vector<std::string>{"type"});
  return f.guard([&] { return make_neuron_type(type, params, base); });
}

ValueFunction read_function(const Value& v) {
  if (is_expression(v)) return read_expression_function(v);
  if (v.node.IsMap()) {
    // {zero: n}: n zeros whatever the input, the usual start of a learned connection whose
    // output size differs from its pre's (Nengo's function=lambda x: [0] * n).
    const auto [kind, arg] = single_entry(v, {"zero", "expr"}, "sized function");
    const int n = read_int(arg);
    if (n < 1) arg.fail("must be >= 1 (got " + std::to_string(n) + ")");
    return fixed_size_function(
        "zero", static_cast<std::size_t>(n),
        [](std::span<const double>, std::span<double> y) { std::fill(y.begin(), y.end(), 0.0); });
  }
  const std::string name = read_string(v);
  check_choice(v, name, named_function_names(), "function");
  return v.guard([&] { return named_function(name); });
}

Transform read_transform(const Value& v, std::size_t largest) {
  if (v.node.IsScalar()) return Transform::of(read_double(v));
  if (is_nested_list(v)) return Transform::matrix(read_matrix(v));
  if (v.node.IsSequence()) return Transform::diag(read_vector(v));
  if (!v.node.IsMap())
    v.fail(
        "expected a number, a list, a list of rows, {sparse: ...} or {random_sparse: ...}, got " +
        describe(v.node));
  const auto [kind, arg] = single_entry(v, {"sparse", "random_sparse"}, "transform");
  if (kind == "random_sparse") return read_random_sparse(arg);
  return read_sparse(arg, largest);
}

Slice read_slice(const Value& v, const std::string& text) {
  if (text.empty()) return {};
  const std::string usage = "bad slice '" + text +
                            "': expected [i], [i, j, ...], [start:stop] or [start:stop:step] "
                            "with integers >= 0";
  if (text.front() != '[' || text.back() != ']' || text.find_first_of("[]", 1) != text.size() - 1)
    v.fail(usage);
  const std::string inner = text.substr(1, text.size() - 2);
  const bool range = inner.find(':') != std::string::npos;
  const std::vector<std::string> parts = split(inner, range ? ':' : ',');
  // Empty parts stay unset: a range may omit its start (0) and step (1), as in Python.
  std::vector<std::optional<std::size_t>> numbers;
  for (const std::string& part : parts) {
    std::size_t n = 0;
    const auto [end, error] = std::from_chars(part.data(), part.data() + part.size(), n);
    if (!part.empty() && (error != std::errc() || end != part.data() + part.size())) v.fail(usage);
    numbers.push_back(part.empty() ? std::nullopt : std::optional(n));
  }
  if (!range) {
    Slice s;
    for (const auto& n : numbers) {
      if (!n) v.fail(usage);
      s.indices.push_back(*n);
    }
    return s;
  }
  // The stop is required: the size of the sliced object is the builder's to know.
  if (numbers.size() > 3 || !numbers[1]) v.fail(usage);
  const std::size_t step = numbers.size() == 3 ? numbers[2].value_or(1) : 1;
  return v.guard([&] { return Slice::range(numbers[0].value_or(0), *numbers[1], step); });
}

}  // namespace nefsim::frontend::yaml
