#include "emulator.hpp"

#include <algorithm>
#include <cstdlib>

namespace nefsim::loihi {
namespace {

// Two's-complement wrap of x into [-2^bits, 2^bits).
inline std::int64_t wrap(std::int64_t x, int bits) {
  const std::int64_t span = std::int64_t{1} << (bits + 1), half = std::int64_t{1} << bits;
  std::int64_t r = (x + half) % span;
  if (r < 0) r += span;
  return r - half;
}

// sign(x) floor(|x| retain / 4096): the decay rounds toward zero.
inline std::int64_t decay(std::int64_t x, std::int64_t retain) {
  const std::int64_t m = (std::abs(x) * retain) >> 12;
  return x < 0 ? -m : m;
}

constexpr std::uint8_t kWithinTile = 0, kMesh = 1, kBetweenChips = 2, kFromHost = 3;

}  // namespace

void Emulator::add_routes(const Mapping& m, std::vector<std::vector<Route>>& out, std::size_t block,
                          std::size_t synapse, std::size_t row, std::size_t source_core, std::size_t source_slot) {
  const ChipProfile& prof = m.profile;
  const auto per_chip = static_cast<std::size_t>(prof.cores_per_chip);
  const auto per_tile = static_cast<std::size_t>(prof.cores_per_tile);
  const auto tiles_x = static_cast<std::size_t>(prof.tiles_x);
  for (std::size_t p = m.block_first_piece[block]; p < m.block_first_piece[block + 1]; ++p) {
    const Piece& pc = m.pieces[p];
    Route r{};
    r.q_start = static_cast<std::uint32_t>(block_base_[block] + pc.first);
    r.count = static_cast<std::uint32_t>(pc.count);
    r.weights = static_cast<std::uint32_t>(synapse_offset_[p][synapse] + row * pc.count);
    if (source_core == npos) {
      r.kind = kFromHost;
    } else {
      const std::size_t a = source_core, b = m.core[p];
      const std::size_t ta = (a % per_chip) / per_tile, tb = (b % per_chip) / per_tile;
      if (a / per_chip != b / per_chip) {
        r.kind = kBetweenChips;
      } else if (ta == tb) {
        r.kind = kWithinTile;
      } else {
        r.kind = kMesh;
        const auto dist = [](std::size_t x, std::size_t y) { return x > y ? x - y : y - x; };
        r.hops_ew = static_cast<std::uint16_t>(dist(ta % tiles_x, tb % tiles_x));
        r.hops_ns = static_cast<std::uint16_t>(dist(ta / tiles_x, tb / tiles_x));
      }
    }
    out[source_slot].push_back(r);
  }
}

Emulator::Emulator(const Mapping& m) {
  const ChipModel& chip = m.chip;
  block_base_.assign(chip.blocks.size() + 1, 0);
  for (std::size_t b = 0; b < chip.blocks.size(); ++b) block_base_[b + 1] = block_base_[b] + chip.blocks[b].size();
  const std::size_t n = block_base_.back();
  u_.assign(n, 0);
  v_.assign(n, 0);
  refract_.assign(n, 0);
  q_.assign(n, 0);
  bias_.assign(n, 0);
  v_scale_.assign(n, 1.0);

  synapse_offset_.resize(m.pieces.size());
  for (std::size_t p = 0; p < m.pieces.size(); ++p) {
    const Piece& pc = m.pieces[p];
    const DiscretePiece& d = m.discrete[p];
    PieceParams pp{};
    pp.begin = static_cast<std::uint32_t>(block_base_[pc.block] + pc.first);
    pp.end = static_cast<std::uint32_t>(pp.begin + pc.count);
    pp.retain_u = 4096 - 1 - d.decay_u;
    pp.retain_v = 4096 - d.decay_v;
    pp.vth = d.vth;
    pp.vmin = d.vmin;
    pp.vmax = d.vmax;
    pp.refract_delay = d.refract_delay;
    pieces_.push_back(pp);
    for (std::size_t i = 0; i < pc.count; ++i) {
      bias_[pp.begin + i] = d.bias[i];
      v_scale_[pp.begin + i] = d.v_scale;
    }
    for (const DiscreteSynapse& s : d.synapses) {
      synapse_offset_[p].push_back(weights_.size());
      weights_.insert(weights_.end(), s.weights.begin(), s.weights.end());
    }
  }

  // Routes: compartment c's spikes reach, through each of its axons, the row it drives in
  // every piece of the target block.
  std::vector<std::size_t> core_of(n, npos);
  for (std::size_t p = 0; p < m.pieces.size(); ++p)
    for (std::size_t i = pieces_[p].begin; i < pieces_[p].end; ++i) core_of[i] = m.core[p];
  std::vector<std::vector<Route>> per_source(n);
  for (const Axon& a : chip.axons)
    for (std::size_t i = 0; i < a.row_of.size(); ++i)
      if (a.row_of[i] >= 0) {
        const std::size_t c = block_base_[a.source] + i;
        add_routes(m, per_source, a.target, a.synapse, static_cast<std::size_t>(a.row_of[i]), core_of[c], c);
      }
  std::vector<std::vector<Route>> per_host(2 * chip.host_in_size);
  for (const HostInput& in : chip.inputs)
    for (std::size_t k = 0; k < in.dims; ++k)
      for (std::size_t pol = 0; pol < 2; ++pol)
        add_routes(m, per_host, in.target, in.synapse, 2 * k + pol, npos, 2 * (in.slot + k) + pol);
  const auto flatten = [](const std::vector<std::vector<Route>>& lists, std::vector<Route>& routes,
                          std::vector<std::uint32_t>& start) {
    start.assign(1, 0);
    for (const auto& l : lists) {
      routes.insert(routes.end(), l.begin(), l.end());
      start.push_back(static_cast<std::uint32_t>(routes.size()));
    }
  };
  flatten(per_source, routes_, route_start_);
  flatten(per_host, host_routes_, host_route_start_);
  spiked_.reserve(n);
  spiked_next_.reserve(n);
  host_pending_.reserve(2 * chip.host_in_size);
  host_now_.reserve(2 * chip.host_in_size);
}

void Emulator::step() {
  // 1. Delivery: last step's spikes and the host spikes queued during it.
  std::fill(q_.begin(), q_.end(), 0);
  for (const std::uint32_t c : spiked_)
    for (std::uint32_t r = route_start_[c]; r < route_start_[c + 1]; ++r) {
      const Route& rt = routes_[r];
      const std::int32_t* w = weights_.data() + rt.weights;
      std::int64_t* q = q_.data() + rt.q_start;
      for (std::uint32_t i = 0; i < rt.count; ++i) q[i] += w[i];
      counters_.synaptic_ops += rt.count;
      if (rt.kind == kWithinTile) ++counters_.routes_within_tile;
      if (rt.kind == kBetweenChips) ++counters_.routes_between_chips;
      counters_.hops_east_west += rt.hops_ew;
      counters_.hops_north_south += rt.hops_ns;
    }
  host_now_.swap(host_pending_);
  host_pending_.clear();
  for (const std::uint32_t a : host_now_) {
    for (std::uint32_t r = host_route_start_[a]; r < host_route_start_[a + 1]; ++r) {
      const Route& rt = host_routes_[r];
      const std::int32_t* w = weights_.data() + rt.weights;
      std::int64_t* q = q_.data() + rt.q_start;
      for (std::uint32_t i = 0; i < rt.count; ++i) q[i] += w[i];
      counters_.synaptic_ops += rt.count;
    }
    ++counters_.host_spikes;
  }
  host_now_.clear();

  // 4-11. The compartments, piece by piece (one set of decays and threshold each).
  spiked_next_.clear();
  std::uint64_t active = 0;
  for (const PieceParams& p : pieces_) {
    for (std::uint32_t i = p.begin; i < p.end; ++i) {
      const std::int64_t q = wrap(q_[i], 21);
      active += (q != 0) | (u_[i] != 0) | (v_[i] != 0);
      const std::int64_t u = wrap(decay(u_[i], p.retain_u) + q, 23);
      const std::int64_t u2 = wrap(u + bias_[i], 23);
      std::int64_t v = decay(v_[i], p.retain_v) + u2;
      v = std::clamp<std::int64_t>(v, p.vmin, p.vmax);
      if (refract_[i] > 0) v = 0;
      if (v > p.vth) {
        v = 0;
        refract_[i] = p.refract_delay;
        spiked_next_.push_back(i);
      }
      if (refract_[i] > 0) --refract_[i];
      u_[i] = static_cast<std::int32_t>(u);
      v_[i] = static_cast<std::int32_t>(v);
    }
  }
  spiked_.swap(spiked_next_);
  counters_.spikes += spiked_.size();
  counters_.active_updates += active;
  counters_.idle_updates += u_.size() - active;
  ++counters_.steps;
}

}  // namespace nefsim::loihi
