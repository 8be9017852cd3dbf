#include "nefsim/run/sweep_spec.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include "json_text.hpp"
#include "nefsim/backends/backend.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"

namespace nefsim {
namespace {

class SpecReader {
 public:
  explicit SpecReader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& path,
                         const std::string& message) const {
    const YAML::Mark m = at.Mark();
    throw ModelFileError(file_, m.is_null() ? 0 : m.line + 1, m.is_null() ? 0 : m.column + 1, path,
                         message);
  }

  std::vector<YAML::Node> list(const YAML::Node& n, const std::string& path) const {
    if (!n.IsSequence() || n.size() == 0) fail(n, path, "expected a non-empty list");
    std::vector<YAML::Node> out;
    for (std::size_t i = 0; i < n.size(); ++i) out.push_back(n[i]);
    return out;
  }

  std::string text(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar() || n.Scalar().empty()) fail(n, path, "expected a string");
    return n.Scalar();
  }

  double number(const YAML::Node& n, const std::string& path) const {
    try {
      const double v = n.as<double>();
      if (std::isfinite(v) && v > 0) return v;
    } catch (const YAML::Exception&) {
    }
    fail(n, path, "expected a number > 0");
  }

  bool flag(const YAML::Node& n, const std::string& path) const {
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(n, path, "expected true or false");
    }
  }

  // A value for an axis, as YAML text for an override: scalars as written, documents in flow.
  static std::string yaml_text(const YAML::Node& n) {
    if (n.IsScalar()) return n.Scalar();
    YAML::Emitter e;
    e << YAML::Flow << n;
    return e.c_str();
  }

  SweepAxis axis(const YAML::Node& key, const YAML::Node& values, const std::string& path) const {
    SweepAxis a;
    a.paths.push_back(text(key, path));
    for (const YAML::Node& v : list(values, path + "." + a.paths[0]))
      a.values.push_back({yaml_text(v)});
    return a;
  }

  SweepAxis zip_group(const YAML::Node& group, const std::string& path) const {
    if (!group.IsMap() || group.size() == 0)
      fail(group, path, "expected a mapping of key paths to lists of equal length");
    SweepAxis a;
    for (const auto& kv : group) {
      const std::string p = text(kv.first, path);
      const std::vector<YAML::Node> values = list(kv.second, path + "." + p);
      if (!a.paths.empty() && values.size() != a.values.size())
        fail(kv.second, path + "." + p,
             "has " + std::to_string(values.size()) + " values but '" + a.paths[0] + "' has " +
                 std::to_string(a.values.size()) +
                 "; zipped axes vary together, so they need equally many");
      if (a.paths.empty()) a.values.resize(values.size());
      a.paths.push_back(p);
      for (std::size_t i = 0; i < values.size(); ++i) a.values[i].push_back(yaml_text(values[i]));
    }
    return a;
  }

  SweepSpec read(const YAML::Node& root) {
    if (!root.IsMap())
      fail(root, "", "a sweep spec is a mapping with 'model', 'axes', 'seeds', ...");
    // A model file given where a sweep spec belongs gets a message that says so.
    if (!root["model"])
      for (const char* key : {"nodes", "ensembles", "connections"})
        if (root[key])
          fail(root[key], "",
               "this is a model file (it has '" + std::string(key) +
                   "'), not a sweep spec; run it with `nefsim run " + file_ +
                   "`, or sweep it from a spec whose 'model' names it");
    const std::vector<std::string> known{
        "model",     "axes", "zip",  "seeds",        "backends", "duration",      "columns",
        "keep_runs", "tdp",  "chip", "paper_tables", "timeout",  "allow_failures"};
    SweepSpec s;
    s.file = file_;
    for (const auto& kv : root) {
      const std::string key = kv.first.Scalar();
      if (std::find(known.begin(), known.end(), key) == known.end())
        fail(kv.first, key, "unknown key '" + key + "'; allowed keys: " + join(known));
    }
    if (!root["model"])
      fail(root, "model",
           "missing required key 'model' (the base model file, relative to the spec)");
    const YAML::Node models = root["model"];
    for (const YAML::Node& m :
         models.IsSequence() ? list(models, "model") : std::vector<YAML::Node>{models}) {
      const std::filesystem::path model(text(m, "model"));
      s.model_names.push_back(model.string());
      s.models.push_back(
          (model.is_absolute() ? model : std::filesystem::path(file_).parent_path() / model)
              .lexically_normal()
              .string());
    }
    if (const YAML::Node axes = root["axes"]) {
      if (!axes.IsMap()) fail(axes, "axes", "expected a mapping from key paths to lists of values");
      for (const auto& kv : axes) s.axes.push_back(axis(kv.first, kv.second, "axes"));
    }
    if (const YAML::Node zip = root["zip"]) {
      const std::vector<YAML::Node> groups = list(zip, "zip");
      for (std::size_t g = 0; g < groups.size(); ++g)
        s.axes.push_back(zip_group(groups[g], "zip[" + std::to_string(g) + "]"));
    }
    std::vector<std::string> seen;
    for (const SweepAxis& a : s.axes)
      for (const std::string& p : a.paths) {
        if (std::find(seen.begin(), seen.end(), p) != seen.end())
          fail(root, "axes", "key path '" + p + "' is swept twice");
        seen.push_back(p);
      }
    if (const YAML::Node seeds = root["seeds"]) {
      s.seeds.clear();
      for (const YAML::Node& n : list(seeds, "seeds")) {
        try {
          s.seeds.emplace_back(n.as<std::uint64_t>());
        } catch (const YAML::Exception&) {
          fail(n, "seeds", "expected a seed, a whole number >= 0");
        }
      }
    }
    if (const YAML::Node backends = root["backends"]) {
      s.backends.clear();
      const std::vector<std::string> known_backends = backend_names();
      for (const YAML::Node& n : list(backends, "backends")) {
        const std::string b = text(n, "backends");
        if (std::find(known_backends.begin(), known_backends.end(), b) == known_backends.end())
          fail(n, "backends", "unknown backend '" + b + "'; known: " + join(known_backends));
        s.backends.push_back(b);
      }
    }
    if (const YAML::Node d = root["duration"]) s.duration = number(d, "duration");
    if (const YAML::Node c = root["columns"])
      for (const YAML::Node& n : list(c, "columns")) s.columns.push_back(text(n, "columns"));
    if (const YAML::Node k = root["keep_runs"]) s.keep_runs = flag(k, "keep_runs");
    if (const YAML::Node t = root["timeout"]) s.timeout_seconds = number(t, "timeout");
    if (const YAML::Node a = root["allow_failures"]) s.allow_failures = flag(a, "allow_failures");
    if (const YAML::Node t = root["tdp"]) s.tdp_watts = number(t, "tdp");
    if (const YAML::Node c = root["chip"]) s.chip = text(c, "chip");
    if (const YAML::Node t = root["paper_tables"]) {
      const std::vector<YAML::Node> items = list(t, "paper_tables");
      for (std::size_t i = 0; i < items.size(); ++i)
        s.paper_tables.push_back(paper_table(items[i], s, i));
    }
    row_count(s);  // a spec too large to run is refused here, before anything is expanded
    return s;
  }

  // `file` or {file, key, axis}; the file must exist and the axis be one of the spec's.
  PaperTable paper_table(const YAML::Node& n, const SweepSpec& s, std::size_t i) const {
    const std::string path = "paper_tables[" + std::to_string(i) + "]";
    const YAML::Node file = n.IsMap() ? n["file"] : n;
    if (!file) fail(n, path, "missing 'file' (a CSV of the paper's values, relative to the spec)");
    if (n.IsMap())
      for (const auto& kv : n)
        if (kv.first.Scalar() != "file" && kv.first.Scalar() != "key" &&
            kv.first.Scalar() != "axis")
          fail(kv.first, path,
               "unknown key '" + kv.first.Scalar() + "'; allowed keys: file, key, axis");
    PaperTable t;
    const std::filesystem::path f(text(file, path + ".file"));
    t.file = (f.is_absolute() ? f : std::filesystem::path(file_).parent_path() / f)
                 .lexically_normal()
                 .string();
    if (!std::filesystem::is_regular_file(t.file))
      fail(file, path + ".file", "no such file '" + t.file + "'");
    const std::vector<std::string> axes = axis_columns(s);
    if (axes.empty()) fail(n, path, "the spec has no axis for the table to match");
    t.axis = n.IsMap() && n["axis"] ? text(n["axis"], path + ".axis") : axes.front();
    if (std::find(axes.begin(), axes.end(), t.axis) == axes.end())
      fail(n.IsMap() && n["axis"] ? n["axis"] : n, path + ".axis",
           "'" + t.axis + "' is not an axis of this spec (axes: " + join(axes) + ")");
    t.key = n.IsMap() && n["key"] ? text(n["key"], path + ".key")
                                  : t.axis.substr(t.axis.rfind('.') + 1);
    return t;
  }

 private:
  std::string file_;
};

}  // namespace

SweepSpec load_sweep_spec(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw Error("cannot read sweep spec '" + path + "'");
  } catch (const YAML::DeepRecursion& e) {
    throw ModelFileError(path, e.mark.line + 1, e.mark.column + 1, "",
                         "YAML error: lists and mappings nested " + std::to_string(e.depth()) +
                             " deep, more than the YAML reader takes");
  } catch (const YAML::Exception& e) {
    const bool known = !e.mark.is_null();
    throw ModelFileError(path, known ? e.mark.line + 1 : 0, known ? e.mark.column + 1 : 0, "",
                         "YAML syntax error: " + e.msg);
  }
  return SpecReader(path).read(root);
}

namespace {

// The numbers of values along each dimension of the rows, the slowest first: the models, each
// axis, the seeds, the backends.
std::vector<std::size_t> row_dimensions(const SweepSpec& spec) {
  std::vector<std::size_t> d{spec.models.size()};
  for (const SweepAxis& a : spec.axes) d.push_back(a.values.size());
  d.push_back(spec.seeds.size());
  d.push_back(spec.backends.size());
  return d;
}

}  // namespace

std::size_t row_count(const SweepSpec& spec) {
  const std::vector<std::size_t> dims = row_dimensions(spec);
  // In double, so that the count is known (for the message) however far past the limit it is.
  double n = 1;
  std::string factors;
  for (const std::size_t d : dims) {
    n *= static_cast<double>(d);
    factors += (factors.empty() ? "" : " x ") + std::to_string(d);
  }
  if (n > static_cast<double>(kMaxSweepRows))
    throw Error(spec.file + ": the spec expands to " + format_number(n) +
                " rows (models x axes x seeds x backends: " + factors + "), more than the " +
                std::to_string(kMaxSweepRows) +
                " a sweep takes; shorten the axes or split the study into several specs");
  return static_cast<std::size_t>(n);
}

SweepRow row_at(const SweepSpec& spec, std::size_t i) {
  SweepRow row;
  row.index = i;
  const std::vector<std::size_t> dims = row_dimensions(spec);
  // Mixed radix, the last dimension (the backends) varying fastest.
  std::vector<std::size_t> at(dims.size());
  for (std::size_t d = dims.size(); d-- > 0;) {
    at[d] = i % dims[d];
    i /= dims[d];
  }
  row.model = at.front();
  for (std::size_t a = 0; a < spec.axes.size(); ++a)
    for (std::size_t p = 0; p < spec.axes[a].paths.size(); ++p)
      row.overrides.push_back({spec.axes[a].paths[p], spec.axes[a].values[at[a + 1]][p], {}});
  row.seed = spec.seeds[at[at.size() - 2]];
  row.backend = spec.backends[at.back()];
  return row;
}

std::vector<SweepRow> expand_rows(const SweepSpec& spec) {
  const std::size_t n = row_count(spec);
  std::vector<SweepRow> rows;
  rows.reserve(n);
  for (std::size_t i = 0; i < n; ++i) rows.push_back(row_at(spec, i));
  return rows;
}

std::string sweep_json(const SweepSpec& spec) {
  using Json = nlohmann::ordered_json;
  Json tables = Json::array();
  for (const auto& t : spec.paper_tables)
    tables.push_back(Json{{"file", std::filesystem::absolute(t.file).lexically_normal().string()},
                          {"key", t.key},
                          {"axis", t.axis}});
  const Json s{{"spec", std::filesystem::absolute(spec.file).lexically_normal().string()},
               {"axes", axis_columns(spec)},
               {"paper_tables", std::move(tables)}};
  return detail::json_text(s) + "\n";
}

std::vector<std::string> axis_columns(const SweepSpec& spec) {
  std::vector<std::string> out;
  if (spec.models.size() > 1) out.emplace_back("model");
  for (const SweepAxis& a : spec.axes) out.insert(out.end(), a.paths.begin(), a.paths.end());
  return out;
}

}  // namespace nefsim
