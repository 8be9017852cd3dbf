#pragma once
// The interface every backend implements: compile a BuiltModel into a Simulator, then step it
// and read the probes. Backends are listed in backends/src/registry.cpp.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "nefsim/core/built_model.hpp"

namespace nefsim {

/// One probe's recording: samples x size values, row-major, and the time of each sample.
struct ProbeData {
  std::string name;
  std::size_t size = 0;
  std::vector<double> t;
  std::vector<double> values;
  std::size_t samples() const { return t.size(); }
  double at(std::size_t sample, std::size_t i) const { return values[sample * size + i]; }
};

class Simulator {
 public:
  virtual ~Simulator() = default;
  /// Runs n steps of dt. Probe storage for them is reserved before the first step, so the
  /// steps themselves do not allocate. Throws SimulationError, keeping the data recorded so far.
  virtual void run_steps(std::size_t n) = 0;
  virtual std::size_t steps() const = 0;
  double time() const { return static_cast<double>(steps()) * dt(); }
  virtual double dt() const = 0;
  virtual const std::vector<ProbeData>& probe_data() const = 0;
  /// Spikes emitted so far by each ensemble's neurons (in the model's ensemble order).
  virtual std::vector<std::uint64_t> spike_counts() const = 0;
};

class Backend {
 public:
  virtual ~Backend() = default;
  virtual std::string name() const = 0;
  virtual std::unique_ptr<Simulator> compile(const BuiltModel& model) const = 0;
};

/// The backend registered under `name`; throws nefsim::Error listing the known ones.
const Backend& backend(const std::string& name);
std::vector<std::string> backend_names();

}  // namespace nefsim
