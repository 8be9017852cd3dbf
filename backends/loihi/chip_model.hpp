#pragma once
// The model as the chip sees it, in the passes' order:
//   lower.cpp      BuiltModel -> ChipModel: blocks of compartments, their input synapses
//                  (float weights), axons between blocks, host inputs and readouts, and the
//                  host's share of the model (nodes and their connections);
//   split.cpp      blocks -> pieces that each fit one core (1024 compartments, ...);
//   discretize.cpp pieces -> integer decays, thresholds, biases and weights;
//   validate.cpp   every per-core limit, with the object, the quantity and a fix;
//   allocate.cpp   pieces -> cores -> chips.
// The float units: a block's input current u and bias are in the units of its neurons' J
// (the post neurons' input current in Nengo), a spike is worth its weight (no 1/dt height),
// and a compartment integrates v <- (1 - dv) v + g (u + bias) with g = dv for LIF, dt for a
// non-leaky integrate-and-fire and 1 for a non-spiking readout (v = u).

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "nefsim/backends/backend.hpp"
#include "nefsim/core/built_model.hpp"

namespace nefsim::loihi {

constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();
/// A readout compartment's threshold in float units (nengo-loihi's vth_nonspiking): its
/// values stay within about +-1, so it does not fire; if it does, it resets and reads 0.
constexpr double kReadoutThreshold = 10.0;

enum class CompartmentKind {
  lif,                 // leaky integrate-and-fire with refractory period
  integrate_and_fire,  // non-leaky (SpikingRectifiedLinear, decode neurons)
  nonspiking,          // a readout: v follows u, never reaches threshold
};

/// One input synapse of a block: weights from its input axons (rows) to its compartments.
struct BlockSynapse {
  std::string label;              // what it carries, e.g. "plant -> ctrl (host input)"
  std::size_t connection = npos;  // the model connection it comes from (npos: shared)
  Eigen::MatrixXd weights;        // axons x compartments, current per delivered spike
  /// The largest |weight| the synapse must represent: a learning synapse grows beyond its
  /// initial weights, so discretization sizes its mantissa for this instead (0: the weights').
  double weight_limit = 0.0;
  bool learning = false;  // a learning synapse takes 2 axon slots per input axon
};

struct Block {
  std::string name;    // "ctrl", "ctrl -> plant: readout", ...
  std::string object;  // the frontend object it came from ("ctrl")
  CompartmentKind kind = CompartmentKind::lif;
  Eigen::VectorXd bias;  // per compartment, current units
  double vth = 1.0;
  double tau_rc = 0.0;       // lif only
  double tau_ref = 0.0;      // lif only; integrate-and-fire has no refractory period
  double tau_s = 0.0;        // the input filter shared by all its synapses (0: none)
  std::string tau_s_source;  // the connection that set tau_s, for conflict messages
  std::vector<BlockSynapse> synapses;
  std::size_t ensemble = npos;  // the model ensemble whose neurons these are
  std::size_t size() const { return static_cast<std::size_t>(bias.size()); }
};

/// Spikes of `source` block compartments to rows of one synapse of `target`: compartment i
/// drives row row_of[i] (-1: no axon).
struct Axon {
  std::size_t source = 0, target = 0, synapse = 0;
  std::vector<std::int32_t> row_of;
};

/// A host -> chip input: `dims` values (already divided by the post radius on the host),
/// each on/off spike-encoded, value k driving rows 2k (on) and 2k+1 (off) of a synapse.
struct HostInput {
  std::string label;
  std::size_t slot = 0, dims = 0;  // its values in the chip node's input
  std::size_t target = 0, synapse = 0;
};

/// A chip -> host output read every step into the chip node's output.
struct Readout {
  enum class Kind {
    decoded,  // a non-spiking block of 2 dims compartments: value k = scale (v_2k - v_2k+1)
    spikes,   // the spikes of a block's compartments, 1/dt each (Nengo's spike height)
  } kind = Kind::decoded;
  std::string label;
  std::size_t block = 0;
  std::size_t slot = 0, dims = 0;
  double scale = 1.0;
};

/// PES on the chip (learning.hpp): synapse `synapse` of the readout block `block` (2 dims
/// compartments, on 2k and off 2k+1) learns from the spikes of `pre_block` (axon r is its
/// compartment r) and the error values the host sends every step.
struct LearningSynapse {
  std::string label;
  std::size_t connection = 0;  // the model connection that learns
  std::size_t block = 0, synapse = 0, pre_block = 0;
  std::size_t dims = 0;
  std::size_t error_slot = 0;  // its errors in the chip node's input, after the host inputs
  /// Every 4 steps, the on weight of row j and dimension k moves by -rate trace_j e_k (the
  /// off weight by the opposite), trace_j being pre neuron j's filtered rate in Hz.
  double rate = 0.0;
  double trace_tau_steps = 0.0;  // the rule's pre_synapse tau / dt
  /// Readout value k = scale (v_2k - v_2k+1); weights are decoders x (amplitude / dt) / scale.
  double scale = 1.0, per_spike = 1000.0;
};

/// A weights probe of a learning connection, read from the chip's learning synapse.
struct WeightProbe {
  std::size_t probe = 0;     // the model's probe index
  std::size_t learning = 0;  // into ChipModel::learning
};

/// A spike or voltage probe read straight from a block's compartments.
struct StateProbe {
  std::size_t probe = 0;  // the model's probe index
  std::size_t block = 0;
  std::vector<std::size_t> compartments;
  double spike_value = 1000.0;  // spike probes: amplitude / dt, Nengo's spike height
};

struct ChipModel {
  double dt = 0.001;
  std::vector<Block> blocks;
  std::vector<Axon> axons;
  std::vector<HostInput> inputs;
  std::vector<Readout> readouts;
  std::vector<StateProbe> state_probes;
  std::vector<LearningSynapse> learning;
  std::vector<WeightProbe> weight_probes;
  /// The chip node's input: host_in_size spike-encoded values, then error_in_size PES errors.
  std::size_t host_in_size = 0, host_out_size = 0, error_in_size = 0;
  /// The host's share: the model's nodes, the chip as one more node (index chip_node, to be
  /// set by the simulator), and every connection and probe that is not on the chip.
  BuiltModel host;
  std::size_t chip_node = 0;
  std::vector<std::size_t> host_probe_of;  // model probe -> host probe index, npos for state probes
  /// Decoders solved again against the chip's tuning curves: per model connection, the
  /// solve's RMSE (empty where the connection is not decoded).
  std::vector<std::optional<SolveReport>> solves;
  /// Per model ensemble: the chip's whole-step rates with its (re-tuned) gains and biases.
  std::vector<NeuronTuning> tuning;
  std::vector<std::string> warnings;
};

/// Lowers a built model (lower.cpp). Throws BuildError for what the chip cannot run.
ChipModel lower(const BuiltModel& model);

}  // namespace nefsim::loihi
