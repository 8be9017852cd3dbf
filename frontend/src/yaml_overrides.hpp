#pragma once
// Applying key-path overrides (overrides.hpp) to a parsed model document. Private to the
// frontend: the loader calls it before reading the document.

#include <cstddef>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "nefsim/frontend/overrides.hpp"

namespace nefsim::frontend {

/// Sets each override's value in `root`, in order, and returns each set node with the name
/// its errors give (describe(o)), for yaml::OverrideOrigins. Throws nefsim::Error naming the
/// override and the part of its path that does not exist, with the keys or names there.
std::vector<std::pair<YAML::Node, std::string>> apply_overrides(
    YAML::Node& root, const std::vector<Override>& overrides);

/// Removes from `overrides` those that reach into the file of one of the document's
/// subnetworks ("networks.arm.ensembles.ctrl.n_neurons": a key that is not the include
/// entry's own name, file or set), and returns them by the entry's index, their paths made
/// relative to the included file ("ensembles.ctrl.n_neurons") and their origins kept.
std::map<std::size_t, std::vector<Override>> take_subnetwork_overrides(
    const YAML::Node& root, std::vector<Override>& overrides);

}  // namespace nefsim::frontend
