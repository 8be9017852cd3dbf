#pragma once
// A fixed list of named factories whose objects take named numeric parameters with defaults
// (neuron types, solvers). Adding an entry is one line in the list; lookups, unknown names
// and unknown parameters are handled here once.

#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"

namespace nefsim {

using Params = std::map<std::string, double>;

template <class Ptr>
struct RegistryEntry {
  const char* name;
  Ptr (*make_default)();         // gives the parameter names and their defaults
  Ptr (*make)(const Params& p);  // p holds every parameter
};

/// "lif(tau_rc=0.02, tau_ref=0.002)".
inline std::string describe_call(const std::string& name, const Params& params) {
  std::string s = name + "(";
  const char* sep = "";
  for (const auto& [key, value] : params) {
    s += sep + key + "=" + format_number(value);
    sep = ", ";
  }
  return s + ")";
}

template <class Ptr>
std::vector<std::string> registered_names(std::span<const RegistryEntry<Ptr>> registry) {
  std::vector<std::string> names;
  for (const auto& r : registry) names.emplace_back(r.name);
  return names;
}

/// `given` over `defaults`, the parameters of the object `name`; throws ValidationError for a
/// parameter it does not take.
inline Params merged_params(const std::string& name, Params defaults, const Params& given) {
  for (const auto& [key, value] : given) {
    auto it = defaults.find(key);
    if (it == defaults.end()) {
      std::vector<std::string> known;
      for (const auto& kv : defaults) known.push_back(kv.first);
      throw ValidationError(name, key,
                            "unknown parameter '" + key + "'; " + name + " takes: " + join(known));
    }
    it->second = value;
  }
  return defaults;
}

/// The object registered as `name` with `params` over its defaults. `what` names the kind in
/// errors ("neuron type", "solver"); `object` is the ValidationError object for an unknown name.
template <class Ptr>
Ptr make_registered(std::span<const RegistryEntry<Ptr>> registry, const std::string& object,
                    const std::string& what, const std::string& name, const Params& params) {
  for (const auto& r : registry) {
    if (name != r.name) continue;
    return r.make(merged_params(name, r.make_default()->params(), params));
  }
  throw ValidationError(
      object, "type",
      "unknown " + what + " '" + name + "'; known: " + join(registered_names(registry)));
}

}  // namespace nefsim
