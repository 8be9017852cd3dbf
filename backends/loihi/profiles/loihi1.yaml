# The Loihi 1 chip profile: nefsim's built-in `loihi1`. Copy this file, change a value and
# pass it with `--chip FILE`; keys left out keep these values. Sources: nengo-loihi v1.1.0
# (block.py limits) and Davies et al., IEEE Micro 38(1), 2018 (Table 2 energies at 0.75 V,
# p.95 densities), as collected in ../shared/reference/loihi.md.
name: loihi1
# Per-core limits.
compartments_per_core: 1024
input_axons_per_core: 4096
output_axon_slots_per_core: 4096
synapse_bits_per_core: 1048576     # 16384 words x 64 bit
cores_per_chip: 128
# The mesh: 32 tiles of 4 cores, laid out 8 x 4.
cores_per_tile: 4
tiles_x: 8
tiles_y: 4
# Energy per event, pJ.
synaptic_op_pj: 23.6               # one delivered spike touching one stored weight
neuron_update_active_pj: 81        # a compartment update with input or non-zero state
neuron_update_idle_pj: 52          # a compartment update with neither
spike_within_tile_pj: 1.7
hop_east_west_pj: 3.0
hop_north_south_pj: 4.0
# Area.
neuron_density_per_mm2: 2184       # 131,072 neurons / 60 mm^2 die
area_per_core_mm2: 0.41            # the paper's value; 60 mm^2 / 128 cores = 0.469
