#pragma once
// The reference backend: a fixed-step, event-driven simulator of a BuiltModel.
//
// One step at time t = (k+1) dt, in this order:
//   1. Units (ensembles and nodes) run in the model's graph order. A unit first gathers its
//      input: for each incoming connection, the value that is visible to it this step, which
//      is the filtered output of the previous step for a connection with a synapse (Nengo's
//      "update" semantics: a synapse delays by one step) and this step's arrivals otherwise.
//      An ensemble then computes J = bias + E x + direct neuron input and steps its neurons,
//      which report the few neurons that fired; a node computes its output.
//   2. Each unit delivers its output as events: a fired neuron adds its output times its
//      fan-out column (precomputed, column-major weights) into the connection's arrival slot
//      for step k + delay, so delivery costs spikes x fan-out, not neurons x targets. A node
//      delivers its whole output the same way; a connection that learns, with its current
//      matrix.
//   3. Nodes advance their state with this step's input (a node without direct feedthrough,
//      such as a plant, reads its input only here).
//   4. Probes record (a filtered probe, like a connection, the previous step's filter
//      output; a weights probe the matrix this step delivered with). Then each learning rule
//      filters this step's activities and adds its delta to its matrix, for the next step's
//      delivery: from those activities (its synapses' outputs including this step; Nengo
//      builds them in "set" mode) and, for PES, the error visible this step. This is Nengo's
//      order: its weights += delta runs before the weights are read, and its rules compute
//      the next delta after. Then synapses filter this step's arrivals, and arrival slots are
//      cleared.
// Nothing in a step allocates: buffers are sized at compile and probe storage is reserved
// before each run.

#include <memory>

#include "nefsim/backends/backend.hpp"

namespace nefsim::reference {

class ReferenceBackend final : public Backend {
 public:
  std::string name() const override { return "reference"; }
  std::unique_ptr<Simulator> compile(const BuiltModel& model,
                                     const BackendOptions& options) const override;
  using Backend::compile;
};

}  // namespace nefsim::reference
