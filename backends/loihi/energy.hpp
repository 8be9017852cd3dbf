#pragma once
// Dynamic energy from the emulator's event counts and the profile's energy per event
// (loihi.md §3, D18 Table 2 at 0.75 V): synaptic events, active and idle compartment
// updates, spikes within a tile and tile hops. Static power, host I/O and spikes between
// chips are left out (no published energy per event); the paper's figure leaves out idle
// power too.

#include "chip_profile.hpp"
#include "emulator.hpp"

namespace nefsim::loihi {

struct EnergyEstimate {
  double synaptic_pj = 0, active_pj = 0, idle_pj = 0, routing_pj = 0;
  double total_pj() const { return synaptic_pj + active_pj + idle_pj + routing_pj; }
};

EnergyEstimate estimate_energy(const ChipProfile& profile, const ChipCounters& counts);

}  // namespace nefsim::loihi
