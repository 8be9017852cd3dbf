#pragma once
// Learning rules on decoded connections.
//
// PES (Prescribed Error Sensitivity), with Nengo's semantics (SimPES in
// nengo/builder/learning_rules.py): every step the weights W (post x n: the transform times
// the decoders) of a connection from an ensemble of n neurons move by
//   delta W = -(learning_rate * dt / n) * e (x) a,
// where e is the error arriving at the connection's learning rule (post dimensions) and a are
// the pre neurons' outputs (spikes of height 1/dt, so rates in Hz) filtered by pre_synapse.
// An error e = output - target therefore drives the output towards the target.

#include <string>

#include "nefsim/core/synapse.hpp"

namespace nefsim {

struct Pes {
  double learning_rate = 1e-4;                    // Nengo's default
  Synapse pre_synapse = Synapse::lowpass(0.005);  // Nengo's default

  /// Throws ValidationError("pes", ...) unless learning_rate is finite and >= 0.
  static Pes make(double learning_rate, Synapse pre_synapse);
  /// "pes(learning_rate=0.0001, pre_synapse=Lowpass(0.005))".
  std::string describe() const;
};

}  // namespace nefsim
