#include "energy.hpp"

namespace nefsim::loihi {

EnergyEstimate estimate_energy(const ChipProfile& p, const ChipCounters& c) {
  const auto d = [](std::uint64_t v) { return static_cast<double>(v); };
  EnergyEstimate e;
  e.synaptic_pj = p.synaptic_op_pj * d(c.synaptic_ops);
  e.active_pj = p.neuron_update_active_pj * d(c.active_updates);
  e.idle_pj = p.neuron_update_idle_pj * d(c.idle_updates);
  e.routing_pj = p.spike_within_tile_pj * d(c.routes_within_tile) +
                 p.hop_east_west_pj * d(c.hops_east_west) +
                 p.hop_north_south_pj * d(c.hops_north_south);
  return e;
}

}  // namespace nefsim::loihi
