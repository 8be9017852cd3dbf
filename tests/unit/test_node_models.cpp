// Node models and named functions: outputs against their formulas, sizes, feedthrough, errors.

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/node_model.hpp"
#include "nefsim/core/value_function.hpp"

namespace nefsim {
namespace {

std::vector<double> output_of(NodeModel& m, double t, std::vector<double> in = {}) {
  std::vector<double> out(m.size_out());
  m.output(t, in, out);
  return out;
}

TEST(NodeModels, SineFollowsItsFormula) {
  auto m = sine_node(2.0, 0.5, 0.3, 0.1)->clone();
  EXPECT_EQ(m->size_in(), 0u);
  EXPECT_EQ(m->size_out(), 1u);
  for (double t : {0.0, 0.013, 0.25, 1.7})
    EXPECT_DOUBLE_EQ(output_of(*m, t)[0],
                     0.5 * std::sin(2 * std::numbers::pi * 2.0 * t + 0.3) + 0.1);
}

TEST(NodeModels, StepSwitchesAtItsTime) {
  auto m = step_node(0.5, -1.0, 2.0)->clone();
  EXPECT_EQ(output_of(*m, 0.499)[0], -1.0);
  EXPECT_EQ(output_of(*m, 0.5)[0], 2.0);
}

TEST(NodeModels, ConstantPassthroughAndFunction) {
  Eigen::VectorXd v(2);
  v << 1.5, -2.0;
  auto c = constant_node(v)->clone();
  EXPECT_EQ(output_of(*c, 3.0), (std::vector<double>{1.5, -2.0}));
  EXPECT_FALSE(c->describe().empty());

  auto p = passthrough_node(3)->clone();
  EXPECT_TRUE(p->direct_feedthrough());
  EXPECT_EQ(output_of(*p, 0.0, {1, 2, 3}), (std::vector<double>{1, 2, 3}));

  auto f = function_node(
               2, 1,
               [](double t, std::span<const double> in, std::span<double> out) {
                 out[0] = t * in[0] * in[1];
               },
               "scaled product")
               ->clone();
  EXPECT_TRUE(f->direct_feedthrough());
  EXPECT_EQ(output_of(*f, 2.0, {3, 4})[0], 24.0);
}

TEST(NodeModels, BadValuesAreRejected) {
  EXPECT_THROW(sine_node(-1.0, 1.0), ValidationError);
  EXPECT_THROW(sine_node(1.0, NAN), ValidationError);
  EXPECT_THROW(constant_node(Eigen::VectorXd()), ValidationError);
  EXPECT_THROW(constant_node(Eigen::VectorXd::Constant(1, INFINITY)), ValidationError);
}

TEST(NamedFunctions, ValuesAndSizes) {
  const auto apply = [](const std::string& name, std::vector<double> x) {
    const ValueFunction f = named_function(name);
    std::vector<double> y(f.size_out(x.size()));
    f.fn(x, y);
    return y;
  };
  EXPECT_EQ(apply("square", {-3, 2}), (std::vector<double>{9, 4}));
  EXPECT_EQ(apply("product", {2, -3, 0.5}), (std::vector<double>{-3}));
  EXPECT_EQ(apply("sum", {2, -3, 0.5}), (std::vector<double>{-0.5}));
  EXPECT_EQ(apply("zero", {2, 3}), (std::vector<double>{0, 0}));
  EXPECT_EQ(apply("negative", {2}), (std::vector<double>{-2}));
  EXPECT_DOUBLE_EQ(apply("tanh", {0.5})[0], std::tanh(0.5));
  try {
    named_function("sqaure");
    FAIL();
  } catch (const ValidationError& e) {
    EXPECT_NE(std::string(e.what()).find("known: identity"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace nefsim
