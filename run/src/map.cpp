#include "nefsim/run/map.hpp"

#include "nefsim/frontend/builder.hpp"

namespace nefsim {

loihi::MapReport map(const frontend::Network& network, const MapOptions& options) {
  return loihi::map_report(frontend::build(network, {options.dt}), options.chip);
}

}  // namespace nefsim
