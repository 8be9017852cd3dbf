#include "learning.hpp"
#include "mapping.hpp"
#include "nefsim/backends/loihi_report.hpp"

namespace nefsim::loihi {

MapReport map_report(const BuiltModel& model, const std::string& chip) {
  const Mapping m = map_model(model, load_chip_profile(chip.empty() ? "loihi1" : chip));
  const ChipProfile& p = m.profile;
  MapReport r;
  r.chip = p.name;
  r.compartments_per_core = p.compartments_per_core;
  r.input_axons_per_core = p.input_axons_per_core;
  r.output_axon_slots_per_core = p.output_axon_slots_per_core;
  r.synapse_bits_per_core = p.synapse_bits_per_core;
  r.cores_per_chip = p.cores_per_chip;
  r.neuron_density_per_mm2 = p.neuron_density_per_mm2;
  r.area_per_core_mm2 = p.area_per_core_mm2;
  r.cores = m.cores;
  r.chips = m.chips;
  r.compartments = m.compartments();
  r.utilization = m.utilization();
  r.area_theoretical_mm2 = m.area_theoretical_mm2();
  r.area_experimental_mm2 = m.area_experimental_mm2();
  r.map_seconds = m.map_seconds;
  for (std::size_t i = 0; i < m.pieces.size(); ++i) {
    const Piece& pc = m.pieces[i];
    const Block& b = m.chip.blocks[pc.block];
    const PieceResources& res = m.pieces[i].resources;
    r.blocks.push_back({b.name, b.object, pc.index + 1, pc.of, res.compartments, res.input_axons,
                        res.output_axon_slots, res.synapse_bits, m.pieces[i].core});
    const std::string where =
        pc.of > 1 ? b.name + " " + std::to_string(pc.index + 1) + "/" + std::to_string(pc.of)
                  : b.name;
    for (std::size_t s = 0; s < b.synapses.size(); ++s) {
      const DiscreteSynapse& ds = m.pieces[i].discrete.synapses[s];
      r.synapses.push_back(
          {b.synapses[s].label, where, ds.weight_exp, ds.rmse, ds.max_abs, ds.zeroed});
    }
  }
  for (std::size_t c = 0; c < model.connections.size(); ++c)
    if (m.chip.solves[c] && m.chip.solves[c]->rmses.size())
      r.decoder_rmse.emplace_back(model.connections[c].label, m.chip.solves[c]->rmses.mean());
  const std::vector<double> mags = pes_trace_increments(m);
  for (std::size_t k = 0; k < m.chip.learning.size(); ++k) {
    const LearningSynapse& ls = m.chip.learning[k];
    const DiscreteSynapse& ds =
        m.pieces[m.block_first_piece[ls.block]].discrete.synapses[ls.synapse];
    const double step = ds.unit / ds.q_per_weight;
    r.learning.push_back({ls.label, describe(model.connections[ls.connection].learned()->rule),
                          ls.scale, step, 127.0 * step, mags[k]});
  }
  r.warnings = m.warnings;
  return r;
}

}  // namespace nefsim::loihi
