#pragma once
// `nefsim map MODEL.yaml`: compile a model for a Loihi chip profile and show how it fits.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "nefsim/frontend/overrides.hpp"

namespace nefsim::cli {

struct MapArguments {
  std::string model_path;
  std::string chip = "loihi1";
  bool json = false;
  std::optional<double> dt;
  std::optional<std::uint64_t> seed;
  std::vector<frontend::Override> overrides;  // --set KEY.PATH=VALUE
};

int map_command(const MapArguments& opt);

}  // namespace nefsim::cli
