#include "nefsim/frontend/overrides.hpp"

#include <charconv>
#include <map>
#include <optional>

#include <yaml-cpp/depthguard.h>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"
#include "yaml_overrides.hpp"

namespace nefsim::frontend {
namespace {

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    parts.push_back(path.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return parts;
}

std::optional<std::size_t> as_index(const std::string& s) {
  std::size_t i = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), i);
  if (ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
  return i;
}

// The item of list `seq` that `part` names: an index, or the item whose `name` is part.
std::optional<std::size_t> find_item(const YAML::Node& seq, const std::string& part) {
  if (const auto i = as_index(part)) return *i < seq.size() ? i : std::nullopt;
  for (std::size_t i = 0; i < seq.size(); ++i)
    if (seq[i].IsMap() && seq[i]["name"] && seq[i]["name"].IsScalar() &&
        seq[i]["name"].Scalar() == part)
      return i;
  return std::nullopt;
}

std::string names_in(const YAML::Node& seq) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < seq.size(); ++i)
    if (seq[i].IsMap() && seq[i]["name"] && seq[i]["name"].IsScalar())
      names.push_back(seq[i]["name"].Scalar());
  return names.empty()
             ? std::to_string(seq.size()) + " items, by index 0.." + std::to_string(seq.size() - 1)
             : "names: " + join(names) + ", or an index";
}

std::string keys_in(const YAML::Node& map) {
  std::vector<std::string> keys;
  for (const auto& kv : map)
    if (kv.first.IsScalar()) keys.push_back(kv.first.Scalar());
  return keys.empty() ? "it has no keys" : "keys: " + join(keys);
}

}  // namespace

Override parse_override(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw Error("--set '" + text + "': expected KEY.PATH=VALUE, e.g. ensembles.ctrl.n_neurons=16");
  return {text.substr(0, eq), text.substr(eq + 1), {}};
}

std::string describe(const Override& o) {
  return o.origin.empty() ? "--set " + o.path + "=" + o.value : o.origin;
}

std::map<std::size_t, std::vector<Override>> take_subnetwork_overrides(
    const YAML::Node& root, std::vector<Override>& overrides) {
  std::map<std::size_t, std::vector<Override>> taken;
  const YAML::Node networks = root.IsMap() ? root["networks"] : YAML::Node();
  if (!networks || !networks.IsSequence()) return taken;
  std::vector<Override> own;
  for (Override& o : overrides) {
    const std::vector<std::string> parts = split_path(o.path);
    const auto item =
        parts.size() >= 3 && parts[0] == "networks" ? find_item(networks, parts[1]) : std::nullopt;
    // The include entry's own keys are overridden in this file; any other key is the
    // subnetwork's.
    if (!item || parts[2] == "name" || parts[2] == "file" || parts[2] == "set") {
      own.push_back(std::move(o));
      continue;
    }
    const std::size_t skip = parts[0].size() + parts[1].size() + 2;
    std::string origin = describe(o);
    taken[*item].push_back({o.path.substr(skip), std::move(o.value), std::move(origin)});
  }
  overrides = std::move(own);
  return taken;
}

std::vector<std::pair<YAML::Node, std::string>> apply_overrides(
    YAML::Node& root, const std::vector<Override>& overrides) {
  std::vector<std::pair<YAML::Node, std::string>> origins;
  for (const Override& o : overrides) {
    const std::string where = describe(o);
    YAML::Node value;
    try {
      value = YAML::Load(o.value);
    } catch (const YAML::DeepRecursion& e) {
      throw Error(where + ": the value nests lists and mappings " + std::to_string(e.depth()) +
                  " deep, more than the YAML reader takes");
    } catch (const YAML::Exception& e) {
      throw Error(where + ": the value is not valid YAML: " + e.msg);
    }
    const std::vector<std::string> parts = split_path(o.path);
    YAML::Node node = root;
    std::string walked;
    for (std::size_t k = 0; k < parts.size(); ++k) {
      const std::string& part = parts[k];
      const bool last = k + 1 == parts.size();
      const std::string at = walked.empty() ? "the model's top level" : "'" + walked + "'";
      if (part.empty()) throw Error(where + ": empty key in the path");
      if (node.IsSequence()) {
        const auto i = find_item(node, part);
        if (!i)
          throw Error(where + ": " + at + " has no item '" + part + "' (" + names_in(node) + ")");
        if (last) {
          node[*i] = value;
          origins.emplace_back(node[*i], where);
        } else {
          node.reset(node[*i]);
        }
      } else if (node.IsMap() || (last && node.IsNull())) {
        if (last) {
          node[part] = value;
          origins.emplace_back(node[part], where);
        } else {
          if (!node[part])
            throw Error(where + ": " + at + " has no key '" + part + "' (" + keys_in(node) + ")");
          node.reset(node[part]);
        }
      } else {
        throw Error(where + ": " + at + " is a value, not a mapping or a list, so it has no '" +
                    part + "'");
      }
      walked += (walked.empty() ? "" : ".") + part;
    }
  }
  return origins;
}

}  // namespace nefsim::frontend
