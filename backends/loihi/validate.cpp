// Validation: every piece against every per-core limit of the profile (loihi.md §1a), with
// the object it came from, the quantity, the limit and what to change. Each piece uses one
// compartment, threshold and synapse-format profile, well inside the per-core counts of
// those (32, 8 and 8), so only the four resources below can fail.

#include "mapping.hpp"
#include "nefsim/core/errors.hpp"

namespace nefsim::loihi {

void validate_mapping(const Mapping& m) {
  const ChipProfile& prof = m.profile;
  for (std::size_t p = 0; p < m.pieces.size(); ++p) {
    const PieceResources& r = m.pieces[p].resources;
    const auto fail = [&](const char* quantity, std::size_t used, double limit,
                          const std::string& fix) {
      throw BuildError("loihi: " + m.describe_piece(p) + ": " + quantity + " " +
                       std::to_string(used) + " exceed " +
                       std::to_string(static_cast<std::size_t>(limit)) + " per core (" + prof.name +
                       "); " + fix);
    };
    if (r.input_axons > prof.input_axons_per_core)
      fail("input axons", r.input_axons, prof.input_axons_per_core,
           "each piece receives every input axon, so splitting cannot help: feed it from fewer "
           "neurons, or through a "
           "decoded connection (decode neurons use 2 axons per dimension)");
    if (r.compartments > prof.compartments_per_core)
      fail("compartments", r.compartments, prof.compartments_per_core, "use fewer neurons");
    if (r.output_axon_slots > prof.output_axon_slots_per_core)
      fail("output axon slots", r.output_axon_slots, prof.output_axon_slots_per_core,
           "connect it to fewer or smaller targets");
    if (r.synapse_bits > prof.synapse_bits_per_core)
      fail("synapse bits", r.synapse_bits, prof.synapse_bits_per_core,
           "reduce its fan-in or its neurons");
  }
}

}  // namespace nefsim::loihi
