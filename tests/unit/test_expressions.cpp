// Expressions (nefsim/core/expression.hpp): values against the same formulas written in C++,
// sizes, a node's output over time, clones and threads, no allocation per evaluation, error
// offsets; in model files, a decoded product and errors at the expression's line and column
// (counted by hand from the test texts, both 1-based).

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "error_of.hpp"
#include "model_runs.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/core/expression.hpp"
#include "nefsim/frontend/builder.hpp"
#include "nefsim/frontend/model_file.hpp"
#include "nefsim/run/load.hpp"

namespace nefsim {
namespace {

using std::numbers::pi;

std::vector<double> apply(const ValueFunction& f, const std::vector<double>& x) {
  std::vector<double> y(f.size_out(x.size()));
  f.fn(x, y);
  return y;
}

std::vector<double> output_of(NodeModel& m, double t, const std::vector<double>& in = {}) {
  std::vector<double> out(m.size_out());
  m.output(t, in, out);
  return out;
}

// The offset an expression's ExpressionError names, and its message.
std::pair<std::size_t, std::string> error_at(const std::string& expr, std::size_t size_in) {
  try {
    expression_function(expr, size_in);
  } catch (const ExpressionError& e) {
    return {e.offset(), e.message()};
  }
  ADD_FAILURE() << "no ExpressionError for " << expr;
  return {0, ""};
}

TEST(Expressions, ValuesMatchTheSameFormulasInCpp) {
  const ValueFunction f = expression_function(
      "x[0] * x[1] + sin(x[2]), tanh(x[0]) - x[2]^2 / 3, x[1] > 0 ? exp(x[0]) : min(x[0], x[2]), "
      "sqrt(abs(x[1])) + log(1 + x[0]^2) + cos(pi * x[2]) * e, max(x[0], x[1], x[2]) + "
      "sum(x[0], x[1]) - (x[0] <= x[2] && x[1] != 0)");
  EXPECT_EQ(f.size_out(3), 5u);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int k = 0; k < 1000; ++k) {
    const std::vector<double> x{u(rng), u(rng), u(rng)};
    const std::vector<double> y = apply(f, x);
    const double expected[] = {
        x[0] * x[1] + std::sin(x[2]), std::tanh(x[0]) - std::pow(x[2], 2) / 3,
        x[1] > 0 ? std::exp(x[0]) : std::min(x[0], x[2]),
        std::sqrt(std::abs(x[1])) + std::log(1 + std::pow(x[0], 2)) +
            std::cos(pi * x[2]) * std::numbers::e,
        std::max({x[0], x[1], x[2]}) + (x[0] + x[1]) - ((x[0] <= x[2] && x[1] != 0) ? 1 : 0)};
    for (std::size_t i = 0; i < 5; ++i)
      EXPECT_NEAR(y[i], expected[i], 1e-12 * (1 + std::abs(expected[i]))) << i << " at " << k;
  }
}

TEST(Expressions, SizesAreInferredAndIndicesChecked) {
  EXPECT_EQ(expression_function("x[0]").size_out(1), 1u);
  EXPECT_EQ(expression_function("x[0] * x[1], x[0], 3").size_out(2), 3u);
  // A constant is a function of any input; the input may be longer than what the text uses.
  EXPECT_EQ(apply(expression_function("2 * pi"), {1, 2, 3}), std::vector<double>{2 * pi});
  EXPECT_EQ(apply(expression_function("x[1]"), {1, 2, 3}), std::vector<double>{2});
  // Spaces inside the index, and the same value twice.
  EXPECT_EQ(apply(expression_function("x [ 1 ] - x[1] + x[0]"), {5, 2}), std::vector<double>{5});
  // The connection's pre size arrives later, through size_out.
  const ValueFunction f = expression_function("x[0] + x[2]");
  EXPECT_NE(test::error_of([&] { f.size_out(2); }).find("x[2] is out of range"), std::string::npos);
}

TEST(Expressions, NodeOutputFollowsTimeAndInput) {
  auto m = expression_node("0.5 * sin(2 * pi * t) + x[0] * x[1]", 2)->clone();
  EXPECT_EQ(m->size_in(), 2u);
  EXPECT_EQ(m->size_out(), 1u);
  EXPECT_TRUE(m->direct_feedthrough());
  EXPECT_FALSE(m->stateful());
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.013 * k, a = std::cos(k), b = 0.1 * k - 3;
    EXPECT_DOUBLE_EQ(output_of(*m, t, {a, b})[0], 0.5 * std::sin(2 * pi * t) + a * b) << t;
  }
  auto time_only = expression_node("t < 0.5 ? 0 : 2, -t", 0)->clone();
  EXPECT_FALSE(time_only->direct_feedthrough());
  EXPECT_EQ(output_of(*time_only, 0.25), (std::vector<double>{0, -0.25}));
  EXPECT_EQ(output_of(*time_only, 0.75), (std::vector<double>{2, -0.75}));
}

TEST(Expressions, ClonesOwnTheirParsers) {
  const NodeModelPtr original = expression_node("x[0] * 10 + t", 1);
  auto a = original->clone();
  auto b = a->clone();
  a.reset();  // b's parser must not refer to a's variables
  auto c = original->clone();
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(output_of(*b, 1.0, {static_cast<double>(k)})[0], 10.0 * k + 1);
    EXPECT_EQ(output_of(*c, 2.0, {-static_cast<double>(k)})[0], -10.0 * k + 2);
  }
}

TEST(Expressions, EvaluationDoesNotAllocate) {
  auto node = expression_node("0.5 * sin(2 * pi * t) + x[0] * x[1], x[1]", 2)->clone();
  const ValueFunction f = expression_function("x[0] * x[1], tanh(x[0])");
  std::vector<double> in{0.3, -0.4}, out(2);
  node->output(0.0, in, out);
  f.fn(in, out);
  const long before = test::allocations();
  for (int k = 0; k < 1000; ++k) {
    node->output(0.001 * k, in, out);
    f.fn(in, out);
  }
  EXPECT_EQ(test::allocations(), before);
}

TEST(Expressions, AFunctionMayBeEvaluatedOnTwoThreads) {
  const ValueFunction f = expression_function("x[0] * x[1] + x[0]");
  std::vector<int> wrong(2, 0);
  const auto work = [&](int id) {
    std::vector<double> y(1);
    for (int k = 0; k < 20000; ++k) {
      const std::vector<double> x{static_cast<double>(k), static_cast<double>(id + 1)};
      f.fn(x, y);
      if (y[0] != x[0] * x[1] + x[0]) ++wrong[static_cast<std::size_t>(id)];
    }
  };
  std::thread one(work, 0), two(work, 1);
  one.join();
  two.join();
  EXPECT_EQ(wrong, (std::vector<int>{0, 0}));
}

TEST(Expressions, ErrorsNameTheirCharacter) {
  // Offsets are 0-based in the text.
  EXPECT_EQ(error_at("x[0] + y", 1),
            (std::pair<std::size_t, std::string>{7, "unknown variable 'y'; known: x[i], pi, e"}));
  const auto [fun_at, fun] = error_at("2 * foo(x[0])", 1);
  EXPECT_EQ(fun_at, 4u);
  EXPECT_EQ(fun.rfind("unknown function 'foo'; known: abs, ", 0), 0u) << fun;
  EXPECT_EQ(error_at("(x[0] + 1", 1).first, 0u);
  EXPECT_EQ(error_at("sin((x[0]) + 1", 1).first, 3u);
  EXPECT_EQ(error_at("x[0] + 1)", 1).first, 8u);
  EXPECT_EQ(error_at("1 + sin(x[0], 2)", 1),
            (std::pair<std::size_t, std::string>{4, "too many arguments for 'sin'"}));
  EXPECT_EQ(error_at("atan2(x[0])", 1),
            (std::pair<std::size_t, std::string>{0, "too few arguments for 'atan2'"}));
  EXPECT_EQ(error_at("x[0] + x[3]", 2),
            (std::pair<std::size_t, std::string>{
                7, "x[3] is out of range: the input has 2 values (x[0] to x[1])"}));
  EXPECT_EQ(error_at("x[0] = 1", 1).first, 5u);
  EXPECT_EQ(error_at("x[0] += 1", 1).first, 6u);
  EXPECT_EQ(error_at("2 * x", 1).first, 4u);
  EXPECT_EQ(error_at("x[-1]", 1).first, 1u);
  EXPECT_EQ(error_at("x[0] $ 1", 1).first, 5u);
  EXPECT_EQ(error_at("x[0] +", 1).first, 5u);
  EXPECT_EQ(error_at("", 1).second, "the expression is empty");
  // muparser's own messages name x[i] as the text has it.
  EXPECT_EQ(error_at("2 x[0]", 1),
            (std::pair<std::size_t, std::string>{2, "Unexpected variable \"x[0]\""}));
  EXPECT_EQ(error_at("x[0]x[1]", 2).second, "unexpected 'x[0]x[1]' (an operator missing?)");
  EXPECT_EQ(error_at("1 + sin x[0]", 1),
            (std::pair<std::size_t, std::string>{4, "'sin' is a function: write sin(...)"}));
  // A connection's function has no time.
  EXPECT_EQ(error_at("t * x[0]", 1).second, "unknown variable 't'; known: x[i], pi, e");
  try {
    expression_node("sin(t) + x[0]", 0);
    ADD_FAILURE() << "no error";
  } catch (const ExpressionError& e) {
    EXPECT_EQ(e.offset(), 9u);
    EXPECT_EQ(e.message(), "x[0] is used, but there is no input (size_in 0)");
  }
}

// Model files.

frontend::ModelFile parse(const std::string& text) { return parse_model_text(text, "m.yaml"); }

void expect_error(const std::string& text, int line, int col, const std::string& fragment) {
  try {
    parse(text);
    ADD_FAILURE() << "no error; expected one at " << line << ":" << col;
  } catch (const ModelFileError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.col(), col) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

const std::string kTwoNodes = R"(nodes:
  - {name: a, output: [0.5, 0.25]}
  - {name: b, size_in: 1}
connections:
)";

TEST(ExpressionFiles, ParseErrorsPointAtTheCharacter) {
  // Double-quoted, single-quoted and plain scalars.
  expect_error(kTwoNodes + R"(  - {pre: a, post: b, function: {expr: "x[0] * y"}})", 5, 48,
               "connections[0].function.expr: connection 'a -> b': unknown variable 'y'");
  expect_error(kTwoNodes + R"(  - {pre: a, post: b, function: {expr: 'x[0] + foo(x[1])'}})", 5, 48,
               "unknown function 'foo'");
  expect_error(kTwoNodes + "  - pre: a\n    post: b\n    function:\n      expr: (x[0] + 1\n", 8, 13,
               "unbalanced parentheses");
  // Plain and double-quoted scalars folded over two lines.
  expect_error(kTwoNodes +
                   "  - pre: a\n    post: b\n    function:\n      expr: x[0] +\n"
                   "        sin(x[1], 2)\n",
               9, 9, "too many arguments for 'sin'");
  expect_error(kTwoNodes +
                   "  - pre: a\n    post: b\n    function:\n      expr: \"x[0] *\n"
                   "        y\"\n",
               9, 9, "unknown variable 'y'");
  // A block scalar.
  expect_error(kTwoNodes +
                   "  - pre: a\n    post: b\n    function:\n      expr: |\n"
                   "        x[0] +\n        2 * x[0] = 1\n",
               10, 18, "'=' would assign");
  // A node's input size is known when the file is read.
  expect_error("nodes:\n  - {name: n, size_in: 2, output: {expr: \"0.5 * sin(t) + x[2]\"}}\n", 2,
               58, "x[2] is out of range: the input has 2 values");
  expect_error("nodes:\n  - {name: n, output: {expr: \"sin(2 * pi * t) + x[0]\"}}\n", 2, 49,
               "x[0] is used, but there is no input");
}

TEST(ExpressionFiles, SizesMustAgree) {
  expect_error(kTwoNodes + R"(  - {pre: a, post: b, function: {expr: "x[0], x[1]", size_out: 3}})",
               5, 64,
               "function.size_out: connection 'a -> b': is 3, but the expression gives 2 values");
  expect_error("nodes:\n  - {name: n, size_in: 2, output: {expr: \"x[0]\", size_in: 1}}\n", 2, 59,
               "is 1, but the node's size_in is 2");
  expect_error("nodes:\n  - {name: n, output: {expr: \"x[0]\", size_in: 1, speed: 2}}\n", 2, 50,
               "unknown key 'speed'");
  // A connection's x[i] are checked against its pre when the network is built.
  const frontend::ModelFile m =
      parse(kTwoNodes + R"(  - {pre: a, post: b, function: {expr: "x[0] * x[2]"}})");
  const std::string error = test::error_of([&] { frontend::build(m.network, {0.001}); });
  EXPECT_NE(error.find("m.yaml:5:5: "), std::string::npos) << error;
  EXPECT_NE(error.find("function 'x[0] * x[2]': x[2] is out of range: the input has 2 values"),
            std::string::npos)
      << error;
}

TEST(ExpressionFiles, NodesTakeSizeInInsideOrBeside) {
  const frontend::ModelFile m = parse(R"(nodes:
  - {name: inside, output: {expr: "0.5 * sin(2 * pi * t) + x[0]", size_in: 1}}
  - {name: beside, size_in: 2, output: {expr: "x[0] * x[1], t"}}
  - {name: both, size_in: 1, output: {expr: "x[0]", size_in: 1, size_out: 1}}
  - {name: time, output: {expr: "t^2"}}
)");
  const auto& nodes = m.network.nodes();
  ASSERT_EQ(nodes.size(), 4u);
  EXPECT_EQ(nodes[0].size_in(), 1u);
  EXPECT_EQ(nodes[1].size_in(), 2u);
  EXPECT_EQ(nodes[1].size_out(), 2u);
  EXPECT_EQ(nodes[3].size_in(), 0u);
  auto inside = nodes[0].model()->clone(), beside = nodes[1].model()->clone();
  EXPECT_DOUBLE_EQ(output_of(*inside, 0.1, {2})[0], 0.5 * std::sin(2 * pi * 0.1) + 2);
  EXPECT_EQ(output_of(*beside, 0.3, {2, 3}), (std::vector<double>{6, 0.3}));
}

// A 2-D ensemble decoding x[0] * x[1]: the product of a slowly turning input, against the exact
// product filtered by the same synapses (the input's, the connection's and the probe's
// lowpasses, the discrete ones the simulator applies), and against the named `product`.
TEST(ExpressionFiles, AConnectionDecodesTheExpression) {
  const frontend::ModelFile m = parse(R"yaml(seed: 3
dt: 0.001
nodes:
  - {name: stim, output: {expr: "0.7 * sin(2 * pi * 0.25 * t), 0.7 * cos(2 * pi * 0.25 * t)"}}
  - {name: prod, size_in: 1}
  - {name: named, size_in: 1}
ensembles:
  - {name: a, n_neurons: 400, dimensions: 2}
connections:
  - {pre: stim, post: a, synapse: 0.005}
  - {pre: a, post: prod, function: {expr: "x[0] * x[1]"}, synapse: 0.005}
  - {pre: a, post: named, function: product, synapse: 0.005}
probes:
  - {name: prod, target: prod, synapse: 0.01}
  - {name: named, target: named, synapse: 0.01}
)yaml");
  const test::ModelRun r = test::run_model(m, 4.0);
  const ProbeData& prod = test::probe_named(*r.sim, "prod");
  const ProbeData& named = test::probe_named(*r.sim, "named");
  const double dt = 0.001;
  // y = 0.49 sin(w t) cos(w t) through three lowpasses: y_k = a y_{k-1} + (1 - a) x_k each.
  double f1 = 0, f2 = 0, f3 = 0, sum_sq = 0, max_named_gap = 0;
  std::size_t counted = 0;
  for (std::size_t s = 0; s < prod.samples(); ++s) {
    const double t = prod.t[s], w = 2 * pi * 0.25;
    const double exact = 0.49 * std::sin(w * t) * std::cos(w * t);
    const auto step = [&](double& y, double tau, double x) {
      const double a = std::exp(-dt / tau);
      y = a * y + (1 - a) * x;
    };
    step(f1, 0.005, exact);
    step(f2, 0.005, f1);
    step(f3, 0.01, f2);
    max_named_gap = std::max(max_named_gap, std::abs(prod.at(s, 0) - named.at(s, 0)));
    if (t < 0.1) continue;  // the filters' start
    sum_sq += (prod.at(s, 0) - f3) * (prod.at(s, 0) - f3);
    ++counted;
  }
  const double rmse = std::sqrt(sum_sq / static_cast<double>(counted));
  // The product's amplitude is 0.245; 400 LIF neurons decode it to a few percent of that
  // (0.010 here, with this seed).
  EXPECT_LT(rmse, 0.02);
  // The same values at the same evaluation points give the same decoders, bit for bit.
  EXPECT_EQ(max_named_gap, 0.0);
}

// examples/oscillator.yaml: a recurrent connection decoding the expression g(x) = x + tau f(x)
// makes the ensemble follow dx/dt = f(x), here the Hopf normal form, whose limit cycle is the
// unit circle at w = 2 pi rad/s. Measured after 2 s (the kick's transient over): the phase
// advances at 1 Hz and the radius is 1, each to within what 400 neurons' decoding error and the
// discrete-time synapse leave (a few percent).
TEST(OscillatorExample, CirclesTheUnitCircleAtOneHertz) {
  const frontend::ModelFile file =
      load_model_file(std::string(NEFSIM_SOURCE_DIR) + "/examples/oscillator.yaml");
  const auto r = test::run_model(file, *file.run.duration);
  const auto& osc = test::probe_named(*r.sim, "osc");
  // A least-squares line through the unwrapped phase gives the frequency.
  double phase = 0, previous = 0, st = 0, sp = 0, stt = 0, stp = 0, radius = 0;
  std::size_t n = 0;
  for (std::size_t s = 0; s < osc.samples(); ++s) {
    const double angle = std::atan2(osc.at(s, 1), osc.at(s, 0));
    if (s > 0) phase += std::remainder(angle - previous, 2 * pi);
    previous = angle;
    const double t = osc.t[s];
    if (t < 2.0) continue;
    radius += std::hypot(osc.at(s, 0), osc.at(s, 1));
    st += t;
    sp += phase;
    stt += t * t;
    stp += t * phase;
    ++n;
  }
  const double count = static_cast<double>(n);
  const double slope = (count * stp - st * sp) / (count * stt - st * st);
  EXPECT_NEAR(slope / (2 * pi), 1.0, 0.03);
  EXPECT_NEAR(radius / count, 1.0, 0.05);
}

}  // namespace
}  // namespace nefsim
