#pragma once
// Building and running a model file for a test, and finding its probes' data by name.

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "nefsim/backends/backend.hpp"
#include "nefsim/frontend/builder.hpp"
#include "nefsim/frontend/model_file.hpp"
#include "nefsim/run/load.hpp"

namespace nefsim::test {

struct ModelRun {
  BuiltModel model;  // the simulator refers to it
  std::unique_ptr<Simulator> sim;
};

/// Builds `file` and runs it for `seconds` on `backend`.
inline ModelRun run_model(const frontend::ModelFile& file, double seconds,
                          const std::string& backend_name = "reference") {
  ModelRun r{frontend::build(file.network, {file.run.dt}), nullptr};
  r.sim = backend(backend_name).compile(r.model);
  r.sim->run_steps(static_cast<std::size_t>(std::lround(seconds / file.run.dt)));
  return r;
}

/// The recorded data of the probe called `name`; throws when there is none.
inline const ProbeData& probe_named(const Simulator& sim, const std::string& name) {
  for (const auto& p : sim.probe_data())
    if (p.name == name) return p;
  throw std::runtime_error("no probe " + name);
}

}  // namespace nefsim::test
