#pragma once
// The loihi backend: the model mapped onto chip cores (mapping.hpp), its chip part run by
// the integer emulator and its host part (nodes: plants, controllers, inputs) by the
// reference simulator, with the chip as one host node between them. Each host step:
//   the chip node's output is read first (readout voltages and spikes of the last chip
//   step); host nodes run; at the end of the step the chip node takes its input (values
//   for the chip, after their host-side synapses), runs one chip step that delivers the
//   spikes of the step before, and on/off-encodes the input into host spikes for the next.
// So a value crosses host -> chip -> host with a few steps of latency, as on the chip.

#include <memory>

#include "nefsim/backends/backend.hpp"

namespace nefsim::loihi {

/// `loihi`: the integer emulator. `loihi_float`: the same mapping on the float model, with
/// no quantization, to tell what discretization costs from what the mapping costs.
class LoihiBackend final : public Backend {
 public:
  explicit LoihiBackend(bool float_model = false) : float_model_(float_model) {}
  std::string name() const override { return float_model_ ? "loihi_float" : "loihi"; }
  std::unique_ptr<Simulator> compile(const BuiltModel& model,
                                     const BackendOptions& options) const override;
  using Backend::compile;

 private:
  bool float_model_;
};

}  // namespace nefsim::loihi
