#pragma once
// A function of a decoded (or node) value that a connection computes: a C++ callable, or one
// of a few named ones that model files can refer to.

#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace nefsim {

struct ValueFunction {
  /// y = f(x); x has the connection's sliced pre size, y has size_out(x.size()) entries.
  std::function<void(std::span<const double> x, std::span<double> y)> fn;
  /// Output size for an input of the given size.
  std::function<std::size_t(std::size_t size_in)> size_out;
  std::string name;

  bool empty() const { return !fn; }
};

/// A function with the same output size as its input.
ValueFunction elementwise_function(std::string name, std::function<double(double)> f);
/// A function with a fixed output size.
ValueFunction fixed_size_function(
    std::string name, std::size_t size_out,
    std::function<void(std::span<const double>, std::span<double>)> f);

/// The named functions of model files: identity, zero, negative, square, cube, abs, sin, cos,
/// tanh (elementwise), product and sum (of all inputs, one output). Throws ValidationError
/// naming the known functions for any other name.
ValueFunction named_function(const std::string& name);
std::vector<std::string> named_function_names();

}  // namespace nefsim
