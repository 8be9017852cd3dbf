#pragma once
// How a network fits on Loihi (`nefsim map`): built, then mapped onto the chip's cores
// without running. map_json (report_json.hpp) gives its JSON form.

#include <string>

#include "nefsim/backends/loihi_report.hpp"
#include "nefsim/frontend/network.hpp"

namespace nefsim {

struct MapOptions {
  double dt = 0.001;
  std::string chip;  // loihi1 (default) or a chip profile file
};

/// Throws ValidationError or BuildError naming the object the chip cannot hold.
loihi::MapReport map(const frontend::Network& network, const MapOptions& options);

}  // namespace nefsim
