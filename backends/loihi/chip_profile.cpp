#include "chip_profile.hpp"

#include <cmath>
#include <utility>
#include <vector>

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"

namespace nefsim::loihi {
namespace {

struct Field {
  const char* key;
  double ChipProfile::*field;
  bool count;  // a whole number >= 1 (limits and mesh sizes), else any positive number
};

// Every profile key and the field it sets, in the order of profiles/loihi1.yaml.
std::vector<Field> fields() {
  return {{"compartments_per_core", &ChipProfile::compartments_per_core, true},
          {"input_axons_per_core", &ChipProfile::input_axons_per_core, true},
          {"output_axon_slots_per_core", &ChipProfile::output_axon_slots_per_core, true},
          {"synapse_bits_per_core", &ChipProfile::synapse_bits_per_core, true},
          {"cores_per_chip", &ChipProfile::cores_per_chip, true},
          {"cores_per_tile", &ChipProfile::cores_per_tile, true},
          {"tiles_x", &ChipProfile::tiles_x, true},
          {"tiles_y", &ChipProfile::tiles_y, true},
          {"synaptic_op_pj", &ChipProfile::synaptic_op_pj, false},
          {"neuron_update_active_pj", &ChipProfile::neuron_update_active_pj, false},
          {"neuron_update_idle_pj", &ChipProfile::neuron_update_idle_pj, false},
          {"spike_within_tile_pj", &ChipProfile::spike_within_tile_pj, false},
          {"hop_east_west_pj", &ChipProfile::hop_east_west_pj, false},
          {"hop_north_south_pj", &ChipProfile::hop_north_south_pj, false},
          {"neuron_density_per_mm2", &ChipProfile::neuron_density_per_mm2, false},
          {"area_per_core_mm2", &ChipProfile::area_per_core_mm2, false}};
}

std::vector<std::string> key_names() {
  std::vector<std::string> names{"name"};
  for (const Field& f : fields()) names.emplace_back(f.key);
  return names;
}

}  // namespace

ChipProfile load_chip_profile(const std::string& name_or_path) {
  const bool is_file = name_or_path.find('/') != std::string::npos ||
                       name_or_path.ends_with(".yaml") || name_or_path.ends_with(".yml");
  if (!is_file) {
    if (name_or_path == "loihi1") return {};
    throw Error(
        "unknown chip profile '" + name_or_path +
        "' (built in: loihi1; or give a profile file, e.g. backends/loihi/profiles/loihi1.yaml)");
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(name_or_path);
  } catch (const YAML::BadFile&) {
    throw Error("cannot read chip profile '" + name_or_path + "'");
  } catch (const YAML::DeepRecursion& e) {
    throw ModelFileError(name_or_path, e.mark.line + 1, e.mark.column + 1, "",
                         "YAML error: lists and mappings nested " + std::to_string(e.depth()) +
                             " deep, more than the YAML reader takes");
  } catch (const YAML::ParserException& e) {
    throw ModelFileError(name_or_path, e.mark.line + 1, e.mark.column + 1, "", e.msg);
  }
  if (!root.IsMap())
    throw ModelFileError(name_or_path, 1, 1, "", "a chip profile is a mapping of keys to numbers");
  ChipProfile p;
  p.name = name_or_path;
  for (const auto& entry : root) {
    if (!entry.first.IsScalar()) {
      const YAML::Mark km = entry.first.Mark();
      throw ModelFileError(name_or_path, km.line + 1, km.column + 1, "",
                           "a chip profile's keys are names, not lists or mappings (known: " +
                               join(key_names()) + ")");
    }
    const std::string key = entry.first.Scalar();
    const YAML::Mark mark = entry.second.Mark();
    const auto fail = [&](const std::string& msg) {
      throw ModelFileError(name_or_path, mark.line + 1, mark.column + 1, key, msg);
    };
    if (key == "name") {
      if (!entry.second.IsScalar()) fail("must be a name");
      p.name = entry.second.as<std::string>();
      continue;
    }
    bool known = false;
    for (const Field& f : fields()) {
      if (key != f.key) continue;
      known = true;
      double v = 0;
      if (!entry.second.IsScalar() || !YAML::convert<double>::decode(entry.second, v))
        fail("must be a number");
      if (!(v > 0) || !std::isfinite(v)) fail("must be > 0 (got " + format_number(v) + ")");
      if (f.count && (v < 1 || v != std::floor(v) || v > 1e12))
        fail("must be a whole number >= 1 (got " + format_number(v) + ")");
      p.*(f.field) = v;
    }
    if (!known) {
      const YAML::Mark km = entry.first.Mark();
      throw ModelFileError(name_or_path, km.line + 1, km.column + 1, key,
                           "unknown chip profile key (known: " + join(key_names()) + ")");
    }
  }
  // The mesh lays out every core of a chip: one that does not would put cores on tiles that
  // do not exist, and their spikes' hops (and energy) would be made up.
  if (p.tiles_x * p.tiles_y * p.cores_per_tile != p.cores_per_chip) {
    const YAML::Node at = root["tiles_y"]          ? root["tiles_y"]
                          : root["tiles_x"]        ? root["tiles_x"]
                          : root["cores_per_chip"] ? root["cores_per_chip"]
                                                   : root;
    const YAML::Mark mark = at.Mark();
    throw ModelFileError(
        name_or_path, mark.line + 1, mark.column + 1, "",
        "the mesh tiles_x x tiles_y x cores_per_tile = " + format_number(p.tiles_x) + " x " +
            format_number(p.tiles_y) + " x " + format_number(p.cores_per_tile) + " = " +
            format_number(p.tiles_x * p.tiles_y * p.cores_per_tile) +
            " cores must equal cores_per_chip (" + format_number(p.cores_per_chip) + ")");
  }
  return p;
}

}  // namespace nefsim::loihi
