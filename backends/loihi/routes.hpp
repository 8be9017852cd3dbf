#pragma once
// Spike routes of a mapped model, shared by the integer and the float emulator: for each
// compartment (and each host input axon), the rows it adds into the input accumulators of
// every piece of each target block, and how far each delivery travels. Weight rows are
// offsets into a pool laid out piece by piece, synapse by synapse, rows x piece size.

#include <cstdint>
#include <vector>

#include "mapping.hpp"

namespace nefsim::loihi {

enum class RouteKind : std::uint8_t { within_tile, mesh, between_chips, from_host };

struct Route {
  std::uint32_t q_start, count, weights;  // target compartments and their weight row
  std::uint16_t hops_ew, hops_ns;
  RouteKind kind;
};

struct RouteTable {
  std::vector<std::size_t> block_base;                   // per block, and one past the end
  std::vector<std::vector<std::size_t>> synapse_offset;  // per piece and synapse, into the pool
  std::size_t pool_size = 0;
  std::vector<Route> routes, host_routes;
  std::vector<std::uint32_t> route_start, host_route_start;  // per source, and one past the end
  std::size_t compartments() const { return block_base.back(); }
};

RouteTable build_routes(const Mapping& m);

/// Step 1 of a chip step for either emulator: adds the weight rows of last step's spikes
/// and of the host spikes into q, counting synaptic events and routes into `c`.
template <class Weight, class Acc, class Counters>
void deliver_spikes(const RouteTable& t, const std::vector<std::uint32_t>& spiked,
                    const std::vector<std::uint32_t>& host_spiked, const Weight* pool, Acc* q,
                    Counters& c) {
  const auto add_row = [&](const Route& rt) {
    const Weight* w = pool + rt.weights;
    Acc* qq = q + rt.q_start;
    for (std::uint32_t i = 0; i < rt.count; ++i) qq[i] += w[i];
    c.synaptic_ops += rt.count;
  };
  for (const std::uint32_t s : spiked)
    for (std::uint32_t r = t.route_start[s]; r < t.route_start[s + 1]; ++r) {
      const Route& rt = t.routes[r];
      add_row(rt);
      c.routes_within_tile += rt.kind == RouteKind::within_tile;
      c.routes_between_chips += rt.kind == RouteKind::between_chips;
      c.hops_east_west += rt.hops_ew;
      c.hops_north_south += rt.hops_ns;
    }
  for (const std::uint32_t a : host_spiked) {
    for (std::uint32_t r = t.host_route_start[a]; r < t.host_route_start[a + 1]; ++r)
      add_row(t.host_routes[r]);
    ++c.host_spikes;
  }
}

}  // namespace nefsim::loihi
