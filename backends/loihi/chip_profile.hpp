#pragma once
// A chip profile: the per-core limits, the energy per event and the area constants of one
// neuromorphic chip. `loihi1` is built in (the numbers of ../shared/reference/loihi.md §1a
// and §3, from Davies et al. 2018, "D18"); a YAML file can change any of them without a
// rebuild (backends/loihi/profiles/loihi1.yaml lists every key).

#include <string>

namespace nefsim::loihi {

struct ChipProfile {
  std::string name = "loihi1";
  // Per-core limits (loihi.md §1a; nengo-loihi block.py MAX_*).
  double compartments_per_core = 1024;
  double input_axons_per_core = 4096;
  double output_axon_slots_per_core = 4096;
  double synapse_bits_per_core = 1048576;  // 16384 words x 64 bit
  double cores_per_chip = 128;
  // The on-chip mesh, for spike hops (loihi.md §3: 32 tiles of 4 cores; 8 x 4 as in SANA-FE).
  double cores_per_tile = 4;
  double tiles_x = 8;
  double tiles_y = 4;
  // Energy per event in pJ (D18 Table 2, at 0.75 V).
  double synaptic_op_pj = 23.6;
  double neuron_update_active_pj = 81.0;
  double neuron_update_idle_pj = 52.0;
  double spike_within_tile_pj = 1.7;
  double hop_east_west_pj = 3.0;
  double hop_north_south_pj = 4.0;
  // Area (D18 p.95: 2,184 neurons/mm^2 is 131,072 neurons over the 60 mm^2 die; the paper's
  // 0.41 mm^2 per core; 60/128 = 0.469 mm^2 would be the die's share per core).
  double neuron_density_per_mm2 = 2184;
  double area_per_core_mm2 = 0.41;

  bool operator==(const ChipProfile&) const = default;
};

/// `loihi1` (built in), or a YAML file (a name ending in .yaml/.yml or containing '/'):
/// its keys override loihi1's; an unknown key, a non-number, a value <= 0 or a limit or
/// mesh size that is not a whole number >= 1 is a ModelFileError at its line and column.
ChipProfile load_chip_profile(const std::string& name_or_path);

}  // namespace nefsim::loihi
