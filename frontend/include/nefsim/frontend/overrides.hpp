#pragma once
// Overrides of a model file's values by key path (`nefsim run --set`, a sweep's axes):
// "ensembles.ctrl.n_neurons=16". A path walks mappings by key and lists by item name (the
// `name` of a node, ensemble, connection, probe or metric) or by index, so
// "nodes.plant.model.links.0.mass" reaches the first link's mass. The value is YAML: a
// number, a list, or a whole sub-document such as "{uniform: [-0.5, 0.5]}". The last key may
// be new (a field the file leaves at its default); every key before it must exist.

#include <string>
#include <vector>

namespace nefsim::frontend {

struct Override {
  std::string path;   // "ensembles.ctrl.n_neurons"
  std::string value;  // YAML text, "16"
  /// How errors name it when not "--set path=value": an override forwarded into a
  /// subnetwork's file keeps the name it was given by, a subnetwork's `set` entry its place.
  std::string origin;
};

/// "a.b.c=value", split at the first '='. Throws nefsim::Error naming the text when there is
/// no '=' or the path is empty.
Override parse_override(const std::string& text);

/// "--set ensembles.ctrl.n_neurons=16" (or the origin), as errors name an override.
std::string describe(const Override& o);

}  // namespace nefsim::frontend
