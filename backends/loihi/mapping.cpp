#include "mapping.hpp"

#include <chrono>

#include "learning.hpp"

namespace nefsim::loihi {

std::size_t Mapping::compartments() const {
  std::size_t n = 0;
  for (const MappedPiece& p : pieces) n += p.resources.compartments;
  return n;
}

double Mapping::utilization() const {
  return cores ? static_cast<double>(compartments()) /
                     (static_cast<double>(cores) * profile.compartments_per_core)
               : 0.0;
}

double Mapping::area_theoretical_mm2() const {
  return static_cast<double>(compartments()) / profile.neuron_density_per_mm2;
}

double Mapping::area_experimental_mm2() const {
  return profile.area_per_core_mm2 * utilization() * static_cast<double>(cores);
}

std::string Mapping::describe_piece(std::size_t p) const {
  const Piece& pc = pieces[p];
  const Block& b = chip.blocks[pc.block];
  std::string s = b.ensemble != npos ? "ensemble '" + b.name + "'"
                                     : "block '" + b.name + "' (of ensemble '" + b.object + "')";
  if (pc.of > 1) s += " piece " + std::to_string(pc.index + 1) + "/" + std::to_string(pc.of);
  return s;
}

Mapping map_model(const BuiltModel& model, const ChipProfile& profile) {
  const auto t0 = std::chrono::steady_clock::now();
  Mapping m;
  m.profile = profile;
  m.chip = lower(model);
  m.warnings = m.chip.warnings;
  split_blocks(m);
  validate_mapping(m);
  discretize_pieces(m);
  check_learning(m);
  allocate_cores(m);
  m.map_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return m;
}

}  // namespace nefsim::loihi
