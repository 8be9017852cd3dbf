#include "routes.hpp"

namespace nefsim::loihi {
namespace {

void add_routes(const Mapping& m, RouteTable& t, std::vector<std::vector<Route>>& out,
                std::size_t block, std::size_t synapse, std::size_t row, std::size_t source_core,
                std::size_t source_slot) {
  const ChipProfile& prof = m.profile;
  const auto per_chip = static_cast<std::size_t>(prof.cores_per_chip);
  const auto per_tile = static_cast<std::size_t>(prof.cores_per_tile);
  const auto tiles_x = static_cast<std::size_t>(prof.tiles_x);
  for (std::size_t p = m.block_first_piece[block]; p < m.block_first_piece[block + 1]; ++p) {
    const Piece& pc = m.pieces[p];
    Route r{};
    r.q_start = static_cast<std::uint32_t>(t.block_base[block] + pc.first);
    r.count = static_cast<std::uint32_t>(pc.count);
    r.weights = static_cast<std::uint32_t>(t.synapse_offset[p][synapse] + row * pc.count);
    if (source_core == npos) {
      r.kind = RouteKind::from_host;
    } else {
      const std::size_t a = source_core, b = m.pieces[p].core;
      const std::size_t ta = (a % per_chip) / per_tile, tb = (b % per_chip) / per_tile;
      if (a / per_chip != b / per_chip) {
        r.kind = RouteKind::between_chips;
      } else if (ta == tb) {
        r.kind = RouteKind::within_tile;
      } else {
        r.kind = RouteKind::mesh;
        const auto dist = [](std::size_t x, std::size_t y) { return x > y ? x - y : y - x; };
        r.hops_ew = static_cast<std::uint16_t>(dist(ta % tiles_x, tb % tiles_x));
        r.hops_ns = static_cast<std::uint16_t>(dist(ta / tiles_x, tb / tiles_x));
      }
    }
    out[source_slot].push_back(r);
  }
}

void flatten(const std::vector<std::vector<Route>>& lists, std::vector<Route>& routes,
             std::vector<std::uint32_t>& start) {
  start.assign(1, 0);
  for (const auto& l : lists) {
    routes.insert(routes.end(), l.begin(), l.end());
    start.push_back(static_cast<std::uint32_t>(routes.size()));
  }
}

}  // namespace

RouteTable build_routes(const Mapping& m) {
  const ChipModel& chip = m.chip;
  RouteTable t;
  t.block_base.assign(chip.blocks.size() + 1, 0);
  for (std::size_t b = 0; b < chip.blocks.size(); ++b)
    t.block_base[b + 1] = t.block_base[b] + chip.blocks[b].size();
  t.synapse_offset.resize(m.pieces.size());
  for (std::size_t p = 0; p < m.pieces.size(); ++p)
    for (const BlockSynapse& s : chip.blocks[m.pieces[p].block].synapses) {
      t.synapse_offset[p].push_back(t.pool_size);
      t.pool_size += static_cast<std::size_t>(s.weights.rows()) * m.pieces[p].count;
    }
  const std::size_t n = t.compartments();
  std::vector<std::size_t> core_of(n, npos);
  for (std::size_t p = 0; p < m.pieces.size(); ++p) {
    const std::size_t first = t.block_base[m.pieces[p].block] + m.pieces[p].first;
    for (std::size_t i = 0; i < m.pieces[p].count; ++i) core_of[first + i] = m.pieces[p].core;
  }
  std::vector<std::vector<Route>> per_source(n), per_host(2 * chip.host_in_size);
  for (const Axon& a : chip.axons)
    for (std::size_t i = 0; i < a.row_of.size(); ++i)
      if (a.row_of[i] >= 0) {
        const std::size_t c = t.block_base[a.source] + i;
        add_routes(m, t, per_source, a.target, a.synapse, static_cast<std::size_t>(a.row_of[i]),
                   core_of[c], c);
      }
  for (const HostInput& in : chip.inputs)
    for (std::size_t k = 0; k < in.dims; ++k)
      for (std::size_t pol = 0; pol < 2; ++pol)
        add_routes(m, t, per_host, in.target, in.synapse, 2 * k + pol, npos,
                   2 * (in.slot + k) + pol);
  flatten(per_source, t.routes, t.route_start);
  flatten(per_host, t.host_routes, t.host_route_start);
  return t;
}

}  // namespace nefsim::loihi
