// Splitting (loihi.md §1b, nengo-loihi split_blocks.py): a block that exceeds a core is cut
// into the fewest contiguous, nearly equal pieces for which compartments, output axon
// slots and synapse bits fit. Input axons do not shrink by splitting (every piece receives
// every axon), so validation reports those.

#include <algorithm>
#include <cmath>

#include "mapping.hpp"
#include "nefsim/core/errors.hpp"

namespace nefsim::loihi {
namespace {

std::size_t ceil_div(std::size_t a, std::size_t b) { return (a + b - 1) / b; }

std::vector<Piece> cut(std::size_t block, std::size_t n, std::size_t pieces) {
  std::vector<Piece> out;
  const std::size_t chunk = ceil_div(n, pieces);
  for (std::size_t first = 0, i = 0; first < n; first += chunk, ++i)
    out.push_back({block, first, std::min(chunk, n - first), i, 0});
  for (Piece& p : out) p.of = out.size();
  return out;
}

}  // namespace

std::size_t synapse_bits_per_axon(std::size_t n) {
  const auto group = [](std::size_t k) { return ceil_div(k * 8 + 10, 64) * 64; };
  return (n / 64) * group(64) + (n % 64 ? group(n % 64) : 0);
}

// Resources of every piece, given the current cut of every block.
static void count_resources(Mapping& m) {
  const ChipModel& chip = m.chip;
  for (MappedPiece& p : m.pieces) p.resources = {};
  for (std::size_t p = 0; p < m.pieces.size(); ++p) {
    const Piece& pc = m.pieces[p];
    PieceResources& r = m.pieces[p].resources;
    r.compartments = pc.count;
    for (const BlockSynapse& s : chip.blocks[pc.block].synapses) {
      const auto rows = static_cast<std::size_t>(s.weights.rows());
      r.input_axons += rows * (s.learning ? 2 : 1);  // nengo-loihi idxs_per_synapse
      r.synapse_bits += rows * synapse_bits_per_axon(pc.count);
    }
  }
  // Output slots: one per (source compartment with an axon, target piece) pair.
  for (const Axon& a : chip.axons) {
    const std::size_t target_pieces =
        m.block_first_piece[a.target + 1] - m.block_first_piece[a.target];
    for (std::size_t p = m.block_first_piece[a.source]; p < m.block_first_piece[a.source + 1];
         ++p) {
      const Piece& pc = m.pieces[p];
      std::size_t used = 0;
      for (std::size_t i = pc.first; i < pc.first + pc.count; ++i) used += a.row_of[i] >= 0;
      m.pieces[p].resources.output_axon_slots += used * target_pieces;
    }
  }
}

static void rebuild(Mapping& m, const std::vector<std::size_t>& pieces_of) {
  m.pieces.clear();
  m.block_first_piece.assign(1, 0);
  for (std::size_t b = 0; b < m.chip.blocks.size(); ++b) {
    for (const Piece& p : cut(b, m.chip.blocks[b].size(), pieces_of[b]))
      m.pieces.push_back({p, {}, {}, 0});
    m.block_first_piece.push_back(m.pieces.size());
  }
  count_resources(m);
}

void split_blocks(Mapping& m) {
  const ChipProfile& prof = m.profile;
  const auto limit = [](double v) { return static_cast<std::size_t>(v); };
  std::vector<std::size_t> pieces_of(m.chip.blocks.size());
  for (std::size_t b = 0; b < m.chip.blocks.size(); ++b)
    pieces_of[b] = std::max<std::size_t>(
        1, ceil_div(m.chip.blocks[b].size(), limit(prof.compartments_per_core)));
  // Grow the piece count of any block whose pieces overflow, until nothing changes: a
  // target's cut changes its sources' output slots, hence the loop.
  for (bool changed = true; changed;) {
    rebuild(m, pieces_of);
    changed = false;
    for (std::size_t b = 0; b < m.chip.blocks.size(); ++b) {
      const std::size_t n = m.chip.blocks[b].size();
      double over = 1.0;  // the worst piece's use over its limit
      for (std::size_t p = m.block_first_piece[b]; p < m.block_first_piece[b + 1]; ++p) {
        const PieceResources& r = m.pieces[p].resources;
        over = std::max({over, r.compartments / prof.compartments_per_core,
                         r.output_axon_slots / prof.output_axon_slots_per_core,
                         r.synapse_bits / prof.synapse_bits_per_core});
      }
      if (over > 1.0 && pieces_of[b] < n) {
        const auto scaled =
            static_cast<std::size_t>(std::ceil(static_cast<double>(pieces_of[b]) * over));
        pieces_of[b] = std::min(n, std::max(pieces_of[b] + 1, scaled));
        changed = true;
      }
    }
  }
  // A learning synapse learns on one core (nengo-loihi's split drops learning altogether).
  for (const LearningSynapse& ls : m.chip.learning) {
    const std::size_t pieces = m.block_first_piece[ls.block + 1] - m.block_first_piece[ls.block];
    if (pieces > 1)
      throw BuildError("loihi: " + ls.label + ": its learning readout (" +
                       std::to_string(m.chip.blocks[ls.block].synapses[ls.synapse].weights.rows()) +
                       " pre neurons x " + std::to_string(m.chip.blocks[ls.block].size()) +
                       " compartments) needs " + std::to_string(pieces) +
                       " cores, but a learning synapse must fit one; use fewer pre neurons or "
                       "fewer learned dimensions");
  }
}

}  // namespace nefsim::loihi
