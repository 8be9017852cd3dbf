// Parameter defaults live in the schemas: a model built without a parameter behaves as with its
// default given, and docs/model-files.md's tables of them are the ones the schemas generate.

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include "controller_test_support.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/core/node_model_docs.hpp"
#include "nefsim/models/node_model_types.hpp"

namespace nefsim::models {
namespace {

using test_support::cartpole_resolver;
using test_support::diag;

// The least each shipped type needs to be built (a cartpole plant named "cart" to design on).
ParamValues minimal_params(const std::string& type) {
  ParamValues p(type);
  if (type == "cart_pendulum")
    p.set("links", std::vector<ParamValues>{ParamValues(type, "links[0].")});
  if (type == "lqr" || type == "sliding_mode" || type == "mpc" || type == "lui_board")
    p.set("plant", std::string("cart"));
  if (type == "lqr" || type == "mpc" || type == "lui_board") {
    p.set("Q", diag({1, 1, 10, 1}));
    p.set("R", Eigen::MatrixXd(Eigen::MatrixXd::Constant(1, 1, 1.0)));
  }
  if (type == "spike_encoder") p.set("rate", 100.0);
  if (type == "sampled_signal") {
    p.set("values", Eigen::MatrixXd(Eigen::MatrixXd::Constant(3, 2, 0.5)));
    p.set("dt", 0.001);
  }
  return p;
}

// p with every absent parameter that has a default set to that default, records' too.
ParamValues with_defaults_given(ParamValues p, const ParamSchema& schema) {
  for (const ParamSpec& s : schema) {
    if (s.kind == ParamKind::records && p.has(s.name)) {
      std::vector<ParamValues> items;
      for (const ParamValues& item : p.records(s.name))
        items.push_back(with_defaults_given(item, s.fields));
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
    for (std::size_t i = 0; i < in.size(); ++i)
      in[i] = 0.1 * std::sin(7.0 * t + static_cast<double>(i));
    m->output(t, m->direct_feedthrough() ? std::span<const double>(in) : std::span<const double>(),
              out);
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
    const NodeModelPtr a = t.make(absent, cartpole_resolver()),
                       g = t.make(given, cartpole_resolver());
    EXPECT_EQ(a->describe(), g->describe());
    EXPECT_EQ(trace(a, 300), trace(g, 300));
  }
}

TEST(ParamDefaults, EveryOptionalShippedParameterHasADefaultOrSaysWhatItsAbsenceMeans) {
  std::function<void(const std::string&, const ParamSchema&)> check = [&](const std::string& where,
                                                                          const ParamSchema& s) {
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
                              {"items",
                               ParamKind::records,
                               false,
                               "items",
                               {{"n", ParamKind::integer, Default{3LL}, "n"}}}};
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

TEST(ParamDefaults, TheTableOfASchemaNamesEachDefault) {
  const std::string table = param_table_markdown(
      {{"rate", ParamKind::number, true, "Hz"},
       {"size", ParamKind::integer, Default{1LL}, "values"},
       {"states", ParamKind::vector, Default{test_support::vec({1, 2})}, "indices"},
       {"limit", ParamKind::number, WhenAbsent{"no limit"}, "|u| at most"}});
  EXPECT_EQ(table,
            "| parameter | type | default | meaning |\n|---|---|---|---|\n"
            "| `rate` | number | required | Hz |\n"
            "| `size` | integer | `1` | values |\n"
            "| `states` | list of numbers | `[1, 2]` | indices |\n"
            "| `limit` | number | none: no limit | \\|u\\| at most |\n");
}

// The block of a doc between its node-model markers ("" without them).
std::string block_of(const std::string& doc) {
  const std::string begin = std::string(kNodeModelsBegin) + "\n";
  const std::size_t b = doc.find(begin), e = doc.find(kNodeModelsEnd);
  if (b == std::string::npos || e == std::string::npos || e < b) return "";
  return doc.substr(b + begin.size(), e - b - begin.size());
}

// A block as node_models_markdown writes it, split into its sections by type.
std::map<std::string, std::string> sections(const std::string& block) {
  std::map<std::string, std::string> out;
  const std::string heading = "### `";
  for (std::size_t at = block.find(heading); at != std::string::npos;) {
    const std::size_t next = block.find(heading, at + 1);
    const std::size_t name_end = block.find('`', at + heading.size());
    out[block.substr(at + heading.size(), name_end - at - heading.size())] =
        block.substr(at, next - at);
    at = next;
  }
  return out;
}

// "" when equal, else the first line where `doc` and `code` differ.
std::string first_difference(const std::string& doc, const std::string& code) {
  std::istringstream d(doc), c(code);
  std::string dl, cl;
  for (int line = 1;; ++line) {
    const bool more_d = static_cast<bool>(std::getline(d, dl)),
               more_c = static_cast<bool>(std::getline(c, cl));
    if (!more_d && !more_c) return "";
    if (!more_d || !more_c || dl != cl)
      return "line " + std::to_string(line) + " of its section: the doc has\n  " +
             (more_d ? dl : "(nothing)") + "\nwhere the code gives\n  " +
             (more_c ? cl : "(nothing)");
  }
}

TEST(ParamDefaults, TheModelFileDocsTablesAreTheOnesTheSchemasGenerate) {
  std::ifstream in(std::string(NEFSIM_SOURCE_DIR) + "/docs/model-files.md", std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  const std::string doc = text.str();
  const std::string regenerated =
      with_node_models_markdown(doc, "docs/model-files.md", shipped_node_models());
  const std::string fix = "\n(regenerate it: nefsim models --update docs/model-files.md)";
  const std::map<std::string, std::string> in_doc = sections(block_of(doc)),
                                           in_code = sections(
                                               node_models_markdown(shipped_node_models()));
  for (const auto& [name, section] : in_code) {
    const auto it = in_doc.find(name);
    if (it == in_doc.end()) {
      ADD_FAILURE() << "docs/model-files.md has no section for node model '" << name << "'" << fix;
      continue;
    }
    const std::string diff = first_difference(it->second, section);
    EXPECT_EQ(diff, "") << "docs/model-files.md, node model '" << name << "', " << diff << fix;
  }
  for (const auto& [name, section] : in_doc)
    EXPECT_TRUE(in_code.count(name)) << "docs/model-files.md documents node model '" << name
                                     << "', which the code has not" << fix;
  // What the sections do not cover: text in the block around them (EXPECT_TRUE: not the whole doc
  // twice).
  if (!HasFailure()) {
    EXPECT_TRUE(regenerated == doc)
        << "docs/model-files.md's node-model block holds more than the sections" << fix;
  }
}

TEST(ParamDefaults, TheDocsUpdateNeedsItsMarkers) {
  try {
    with_node_models_markdown("# no markers\n", "notes.md", shipped_node_models());
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("notes.md"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace nefsim::models
