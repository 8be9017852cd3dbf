#pragma once
// The interface every backend implements: compile a BuiltModel into a Simulator, then step it
// and read the probes. Backends are listed in backends/src/registry.cpp.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "nefsim/core/built_model.hpp"

namespace nefsim {

/// One probe's recording and the time of each sample. A dense probe keeps samples x size
/// values, row-major. A sparse probe (spikes without a synapse: almost all zeros) keeps only
/// each sample's non-zero entries, so a 2048-neuron raster costs its spikes, not 2048 doubles
/// a step.
struct ProbeData {
  std::string name;
  std::size_t size = 0;
  bool sparse = false;
  std::vector<double> t;
  std::vector<double> values;  // dense: samples x size
  // sparse: sample s is entries [row_start[s], row_start[s+1])
  std::vector<std::size_t> row_start{0};
  std::vector<std::uint32_t> index;  // sparse: ascending within a sample
  std::vector<double> nonzero;       // sparse: the values at those indices

  std::size_t samples() const { return t.size(); }
  double at(std::size_t sample, std::size_t i) const {
    if (!sparse) return values[sample * size + i];
    const auto first = index.begin() + static_cast<std::ptrdiff_t>(row_start[sample]);
    const auto last = index.begin() + static_cast<std::ptrdiff_t>(row_start[sample + 1]);
    const auto it = std::lower_bound(first, last, static_cast<std::uint32_t>(i));
    return it != last && *it == i ? nonzero[static_cast<std::size_t>(it - index.begin())] : 0.0;
  }
  /// Sample s as `size` dense values.
  void row(std::size_t sample, double* out) const {
    if (!sparse) {
      std::copy_n(values.begin() + static_cast<std::ptrdiff_t>(sample * size), size, out);
      return;
    }
    std::fill_n(out, size, 0.0);
    for (std::size_t k = row_start[sample]; k < row_start[sample + 1]; ++k)
      out[index[k]] = nonzero[k];
  }
  /// Reserves room for `samples` samples in all, so recording them does not allocate. A
  /// sparse probe guesses that a neuron fires about 1 step in 8; beyond that its entries grow
  /// geometrically, never once per step. Storage grows at least geometrically, so a program
  /// that runs a few steps at a time (a Simulation driven step by step) pays amortised
  /// constant time per sample, not a copy of everything recorded at each call.
  void reserve(std::size_t samples) {
    const auto grow = [](auto& v, std::size_t n) {
      if (n > v.capacity()) v.reserve(std::max(n, 2 * v.capacity()));
    };
    grow(t, samples);
    if (sparse) {
      grow(row_start, samples + 1);
      grow(index, index.size() + (samples - this->samples()) * size / 8);
      grow(nonzero, index.capacity());
    } else {
      grow(values, samples * size);
    }
  }
  /// The samples as a samples x size matrix (a copy; dense for sparse probes too).
  Eigen::MatrixXd matrix() const {
    Eigen::MatrixXd m(static_cast<Eigen::Index>(samples()), static_cast<Eigen::Index>(size));
    std::vector<double> r(size);
    for (std::size_t s = 0; s < samples(); ++s) {
      row(s, r.data());
      for (std::size_t i = 0; i < size; ++i)
        m(static_cast<Eigen::Index>(s), static_cast<Eigen::Index>(i)) = r[i];
    }
    return m;
  }
  bool operator==(const ProbeData&) const = default;
};

/// How an ensemble's neurons respond to input as a backend runs them: neuron i fires at
/// rates(gain[i] * x / radius + bias[i]) Hz for a represented value x along its encoder.
struct NeuronTuning {
  Eigen::VectorXd gain, bias;
  std::function<void(const double* J, double* rates, std::size_t n)> rates;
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
  /// The recorded data, moved out: the simulator keeps none and must not run again. A
  /// finished run's report takes the probes this way rather than copying them (a large
  /// ensemble's spike raster is tens of MB).
  virtual std::vector<ProbeData> release_probe_data() = 0;
  /// Spikes emitted so far by each ensemble's neurons (in the model's ensemble order).
  virtual std::vector<std::uint64_t> spike_counts() const = 0;
  /// The backend's own figures so far (the loihi backend's cores, synaptic ops, energy), in
  /// a fixed order, for the run summary.
  virtual std::vector<std::pair<std::string, double>> backend_metrics() const { return {}; }
  /// What the compile or the run lost or changed that a user should know (quantization,
  /// saturated inputs).
  virtual std::vector<std::string> warnings() const { return {}; }
  /// Per model connection, the decoders this backend runs when it solved them again (the
  /// loihi backend solves against the chip's tuning curves); nullptr: the model's own.
  virtual const std::vector<std::optional<SolveReport>>* decoder_solves() const { return nullptr; }
  /// The tuning of ensemble e's neurons as this backend runs them (the loihi backend's chip
  /// rates and re-tuned gains), for tuning curves.
  virtual NeuronTuning tuning(std::size_t ensemble) const = 0;
};

/// Settings a backend may take; a backend given one it does not use refuses it.
struct BackendOptions {
  std::string chip;  // the loihi backend's chip profile (empty: loihi1)
};

class Backend {
 public:
  virtual ~Backend() = default;
  virtual std::string name() const = 0;
  virtual std::unique_ptr<Simulator> compile(const BuiltModel& model,
                                             const BackendOptions& options) const = 0;
  std::unique_ptr<Simulator> compile(const BuiltModel& model) const { return compile(model, {}); }
};

/// The backend registered under `name`; throws nefsim::Error listing the known ones.
const Backend& backend(const std::string& name);
std::vector<std::string> backend_names();

}  // namespace nefsim
