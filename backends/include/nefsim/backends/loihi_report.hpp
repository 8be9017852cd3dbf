#pragma once
// What `nefsim map` shows: a model mapped onto Loihi cores (backends/loihi), as plain data
// for the CLI to print as text or JSON.

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "nefsim/core/built_model.hpp"

namespace nefsim::loihi {

struct BlockReport {
  std::string name;    // "ctrl", "ctrl -> plant: readout"
  std::string object;  // the frontend object it came from
  std::size_t piece = 1, pieces = 1;
  std::size_t compartments = 0, input_axons = 0, output_axons = 0, synapse_bits = 0, core = 0;
};

struct SynapseReport {
  std::string label;  // the connection it carries, e.g. "plant -> ctrl (host input)"
  std::string block;  // the block (and piece) it is stored on
  int weight_exponent = 0;
  double rmse = 0.0, max_abs = 0.0;  // quantization error and the largest weight, float units
  std::size_t zeroed = 0;
};

/// A learning (PES) synapse and how the chip represents its rule.
struct LearningReport {
  std::string label;           // the connection
  std::string rule;            // "pes(learning_rate=..., pre_synapse=...)"
  double readout_scale = 1;    // decoded value per unit of readout
  double weight_step = 0;      // float weight of one mantissa unit
  double weight_limit = 0;     // the float weight the mantissa covers (127 steps)
  double trace_increment = 0;  // per counted spike, 7.7 fixed point (the whole learning rate)
};

struct MapReport {
  std::string chip;
  double compartments_per_core = 0, input_axons_per_core = 0, output_axon_slots_per_core = 0,
         synapse_bits_per_core = 0, cores_per_chip = 0, neuron_density_per_mm2 = 0,
         area_per_core_mm2 = 0;
  std::size_t cores = 0, chips = 0, compartments = 0;
  double utilization = 0, area_theoretical_mm2 = 0, area_experimental_mm2 = 0, map_seconds = 0;
  std::vector<BlockReport> blocks;
  std::vector<SynapseReport> synapses;
  // per decoded connection, against the chip's curves
  std::vector<std::pair<std::string, double>> decoder_rmse;
  std::vector<LearningReport> learning;
  std::vector<std::string> warnings;
};

/// Maps the model onto the chip profile `chip` (empty: loihi1). Throws BuildError.
MapReport map_report(const BuiltModel& model, const std::string& chip);

}  // namespace nefsim::loihi
