// Every example model file runs to its end and, where it has a plant, balances it: the whole of
// examples/, each for its full duration, so it is an integration test (the examples' own
// transforms, gains and probes are unit tests, tests/unit/test_control_models.cpp).

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "model_runs.hpp"
#include "nefsim/frontend/model_file.hpp"
#include "nefsim/models/cart_pendulum.hpp"
#include "nefsim/run/load.hpp"

namespace nefsim::frontend {
namespace {

// The model files with nefsim's shipped node models.
using nefsim::load_model_file;

namespace fs = std::filesystem;

// The model files of examples/ and its subfolders (a sweep spec, which names a `model:`, is not
// one).
std::vector<fs::path> examples() {
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(NEFSIM_SOURCE_DIR) / "examples"))
    if (e.path().extension() == ".yaml" && !YAML::LoadFile(e.path().string())["model"])
      files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

// Every example runs to its end; one with a cart-pendulum plant ends balanced: every angle
// within 0.02 rad of upright and at rest, over the last second.
TEST(ControlExamples, EveryExampleRunsAndBalancesItsPlant) {
  const auto files = examples();
  ASSERT_GE(files.size(), 9u);
  for (const auto& path : files) {
    SCOPED_TRACE(path.filename().string());
    const ModelFile file = load_model_file(path.string());
    const test::ModelRun r = test::run_model(file, *file.run.duration);
    const auto* plant = [&]() -> const models::CartPendulum* {
      for (const auto& n : file.network.nodes())
        if (auto p = dynamic_cast<const models::CartPendulum*>(n.model().get())) return p;
      return nullptr;
    }();
    if (!plant) continue;
    const ProbeData& state = test::probe_named(*r.sim, "state");
    const std::size_t links = plant->params().links.size();
    ASSERT_NEAR(state.t.back(), r.sim->time(), 1e-9);
    for (std::size_t s = 0; s < state.samples(); ++s) {
      if (state.t[s] < state.t.back() - 1.0) continue;
      for (std::size_t j = 1; j <= links; ++j) {
        ASSERT_LT(std::abs(state.at(s, 2 * j)), 0.02) << "theta" << j << " at t = " << state.t[s];
        ASSERT_LT(std::abs(state.at(s, 2 * j + 1)), 0.1)
            << "theta" << j << "_dot at t = " << state.t[s];
      }
    }
  }
}

}  // namespace
}  // namespace nefsim::frontend
