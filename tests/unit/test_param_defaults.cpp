// Parameter defaults live in the schemas: a model built without a parameter behaves as with its
// default given.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "controller_test_support.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/models/node_model_types.hpp"

namespace nefsim::models {
namespace {

using test_support::cartpole_resolver;
using test_support::diag;

// The least each shipped type needs to be built (a cartpole plant named "cart" to design on).
ParamValues minimal_params(const std::string& type) {
  ParamValues p(type);
  if (type == "cart_pendulum") p.set("links", std::vector<ParamValues>{ParamValues(type, "links[0].")});
  if (type == "lqr" || type == "sliding_mode" || type == "mpc" || type == "lui_board") p.set("plant", std::string("cart"));
  if (type == "lqr" || type == "mpc" || type == "lui_board") {
    p.set("Q", diag({1, 1, 10, 1}));
    p.set("R", Eigen::MatrixXd(Eigen::MatrixXd::Constant(1, 1, 1.0)));
  }
  if (type == "spike_encoder") p.set("rate", 100.0);
  return p;
}

// p with every absent parameter that has a default set to that default, records' too.
ParamValues with_defaults_given(ParamValues p, const ParamSchema& schema) {
  for (const ParamSpec& s : schema) {
    if (s.kind == ParamKind::records && p.has(s.name)) {
      std::vector<ParamValues> items;
      for (const ParamValues& item : p.records(s.name)) items.push_back(with_defaults_given(item, s.fields));
      p.set(s.name, items);
    } else if (s.default_value && !p.has(s.name)) {
      p.set(s.name, *s.default_value);
    }
  }
  return p;
}

// The outputs over `steps` steps of a varying input, in the reference simulator's order.
std::vector<double> trace(const NodeModelPtr& made, int steps) {
  const std::unique_ptr<NodeModel> m = made->clone();
  std::vector<double> in(m->size_in()), out(m->size_out()), all;
  for (int k = 0; k < steps; ++k) {
    const double t = (k + 1) * 0.001;
    for (std::size_t i = 0; i < in.size(); ++i) in[i] = 0.1 * std::sin(7.0 * t + static_cast<double>(i));
    m->output(t, m->direct_feedthrough() ? std::span<const double>(in) : std::span<const double>(), out);
    m->advance(t, in);
    all.insert(all.end(), out.begin(), out.end());
  }
  return all;
}

TEST(ParamDefaults, AShippedModelBuiltWithoutItsDefaultsBehavesAsWithThemGiven) {
  for (const NodeModelType& t : shipped_node_models().node_models()) {
    SCOPED_TRACE(t.name);
    const ParamValues absent = minimal_params(t.name);
    const ParamValues given = with_defaults_given(absent, t.schema);
    const NodeModelPtr a = t.make(absent, cartpole_resolver()), g = t.make(given, cartpole_resolver());
    EXPECT_EQ(a->describe(), g->describe());
    EXPECT_EQ(trace(a, 300), trace(g, 300));
  }
}

TEST(ParamDefaults, EveryOptionalShippedParameterHasADefaultOrSaysWhatItsAbsenceMeans) {
  std::function<void(const std::string&, const ParamSchema&)> check = [&](const std::string& where, const ParamSchema& s) {
    for (const ParamSpec& p : s) {
      EXPECT_TRUE(p.required || p.default_value || !p.absent.empty()) << where << p.name;
      EXPECT_FALSE(p.required && (p.default_value || !p.absent.empty())) << where << p.name;
      check(where + p.name + "[i].", p.fields);
    }
  };
  for (const NodeModelType& t : shipped_node_models().node_models()) check(t.name + ": ", t.schema);
}

TEST(ParamDefaults, AnAbsentParameterReadsAsItsDefaultAndAGivenOneAsGiven) {
  const ParamSchema schema = {{"gain", ParamKind::number, Default{2.5}, "a gain"},
                              {"limit", ParamKind::number, WhenAbsent{"no limit"}, "a limit"},
                              {"items", ParamKind::records, false, "items", {{"n", ParamKind::integer, Default{3LL}, "n"}}}};
  ParamValues p("thing");
  p.set("items", std::vector<ParamValues>{ParamValues("thing", "items[0].")});
  const ParamValues read = p.with_schema(schema);
  EXPECT_EQ(read.number("gain"), 2.5);
  EXPECT_FALSE(read.has("gain"));  // a default is not a given value
  EXPECT_EQ(read.records("items")[0].integer("n"), 3);
  try {
    read.number("limit");
    ADD_FAILURE() << "no ValidationError";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.attr(), "limit");
  }
  p.set("gain", 4.0);
  EXPECT_EQ(p.with_schema(schema).number("gain"), 4.0);
}

TEST(ParamDefaults, ADefaultOfAnotherKindIsRefusedNamingTheParameter) {
  try {
    static_cast<void>(ParamSpec("horizon", ParamKind::integer, Default{20.0}, "samples"));
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'horizon'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace nefsim::models
