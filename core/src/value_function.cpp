#include "nefsim/core/value_function.hpp"

#include <cmath>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"

namespace nefsim {
namespace {

struct Named {
  const char* name;
  ValueFunction (*make)();
};

const Named kNamed[] = {
    {"identity", [] { return elementwise_function("identity", [](double x) { return x; }); }},
    {"zero", [] { return elementwise_function("zero", [](double) { return 0.0; }); }},
    {"negative", [] { return elementwise_function("negative", [](double x) { return -x; }); }},
    {"square", [] { return elementwise_function("square", [](double x) { return x * x; }); }},
    {"cube", [] { return elementwise_function("cube", [](double x) { return x * x * x; }); }},
    {"abs", [] { return elementwise_function("abs", [](double x) { return std::abs(x); }); }},
    {"sin", [] { return elementwise_function("sin", [](double x) { return std::sin(x); }); }},
    {"cos", [] { return elementwise_function("cos", [](double x) { return std::cos(x); }); }},
    {"tanh", [] { return elementwise_function("tanh", [](double x) { return std::tanh(x); }); }},
    {"product",
     [] {
       return fixed_size_function("product", 1, [](std::span<const double> x, std::span<double> y) {
         double p = 1.0;
         for (const double v : x) p *= v;
         y[0] = p;
       });
     }},
    {"sum",
     [] {
       return fixed_size_function("sum", 1, [](std::span<const double> x, std::span<double> y) {
         double s = 0.0;
         for (const double v : x) s += v;
         y[0] = s;
       });
     }},
};

}  // namespace

ValueFunction elementwise_function(std::string name, std::function<double(double)> f) {
  ValueFunction vf;
  vf.fn = [f = std::move(f)](std::span<const double> x, std::span<double> y) {
    for (std::size_t i = 0; i < x.size(); ++i) y[i] = f(x[i]);
  };
  vf.size_out = [](std::size_t size_in) { return size_in; };
  vf.name = std::move(name);
  return vf;
}

ValueFunction fixed_size_function(
    std::string name, std::size_t size_out,
    std::function<void(std::span<const double>, std::span<double>)> f) {
  ValueFunction vf;
  vf.fn = std::move(f);
  vf.size_out = [size_out](std::size_t) { return size_out; };
  vf.name = std::move(name);
  return vf;
}

ValueFunction named_function(const std::string& name) {
  for (const auto& n : kNamed)
    if (name == n.name) return n.make();
  throw ValidationError("function", "name",
                        "unknown function '" + name + "'; known: " + join(named_function_names()));
}

std::vector<std::string> named_function_names() {
  std::vector<std::string> names;
  for (const auto& n : kNamed) names.emplace_back(n.name);
  return names;
}

}  // namespace nefsim
