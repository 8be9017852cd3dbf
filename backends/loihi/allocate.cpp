// Allocation (nengo-loihi hardware/allocators.py): each piece on its own core, as the
// nengo-loihi allocators do, cores filling chips of cores_per_chip in order.

#include <cmath>

#include "mapping.hpp"

namespace nefsim::loihi {

void allocate_cores(Mapping& m) {
  for (std::size_t p = 0; p < m.pieces.size(); ++p) m.pieces[p].core = p;
  m.cores = m.pieces.size();
  const auto per_chip = static_cast<std::size_t>(m.profile.cores_per_chip);
  m.chips = (m.cores + per_chip - 1) / per_chip;
}

}  // namespace nefsim::loihi
