#pragma once
// Learning rules, with Nengo's semantics (nengo/learning_rules.py for the parameters and their
// defaults, nengo/builder/learning_rules.py for the updates). Every step a learning
// connection's matrix W (post rows x pre columns) moves by delta W; a backend applies the
// step's delta after the step's delivery, so delivery in step k uses the deltas of steps
// before k, as Nengo's weights += delta runs before the weights are read and its rules
// compute the next delta after. A rule reads its activities filtered up to and including
// this step's outputs (Nengo builds a rule's synapses in "set" mode), or without a synapse
// this step's outputs.
//
// PES (Prescribed Error Sensitivity, SimPES): W is the transform times the decoders for a
// decoded pre (post x n), or the transform (post x pre slice) for a pre of neurons; then
//   delta W = -(learning_rate * dt / n_pre) * e (x) a,
// where e is the error arriving at the connection's learning rule (a value per post row: for
// a post of neurons, per neuron, so the caller encodes it) and a are the pre neurons' outputs
// (spikes of height 1/dt, so rates in Hz) filtered by pre_synapse, n_pre of them (after the
// slice). An error e = output - target therefore drives the output towards the target.
//
// BCM (Bienenstock-Cooper-Munro, SimBCM) and Oja (SimOja) learn the weights of a connection
// from an ensemble's neurons to an ensemble's neurons, from the pre activities a (filtered by
// pre_synapse) and the post neurons' outputs p (filtered by post_synapse):
//   BCM: delta W = learning_rate * dt * (p * (p - theta)) (x) a, theta the post outputs
//        filtered by theta_synapse (an estimate of their mean);
//   Oja: delta W = learning_rate * dt * (p (x) a - beta * p^2 * W), row by row.
//
// Voja (vector Oja, SimVoja) learns the scaled encoders E (n x d: encoders * gain / radius) of
// the connection's post ensemble, from the ensemble's input x (the sum of every connection into
// it, as it encodes it this step) and its neurons' outputs p filtered by post_synapse:
//   delta E = learning_rate * dt * s * (scale * (p (x) x) - p * E),  row i scaled by p_i,
// where scale_i = gain_i / radius and s = 1 plus the sum of the connections into the rule's
// '<name>.learning_rule' input (a scalar: 0 is normal learning, -1 none).

#include <optional>
#include <string>
#include <variant>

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

struct Bcm {
  double learning_rate = 1e-9;  // Nengo's defaults
  Synapse pre_synapse = Synapse::lowpass(0.005);
  Synapse post_synapse = Synapse::lowpass(0.005);  // Nengo's default: the pre_synapse
  Synapse theta_synapse = Synapse::lowpass(1.0);

  /// Throws ValidationError("bcm", ...) unless learning_rate is finite and >= 0. An unset
  /// post_synapse is the pre_synapse, as in Nengo.
  static Bcm make(double learning_rate, Synapse pre_synapse, std::optional<Synapse> post_synapse,
                  Synapse theta_synapse);
  /// "bcm(learning_rate=1e-09, pre_synapse=..., post_synapse=..., theta_synapse=...)".
  std::string describe() const;
};

struct Oja {
  double learning_rate = 1e-6;  // Nengo's defaults
  double beta = 1.0;
  Synapse pre_synapse = Synapse::lowpass(0.005);
  Synapse post_synapse = Synapse::lowpass(0.005);  // Nengo's default: the pre_synapse

  /// Throws ValidationError("oja", ...) unless learning_rate and beta are finite and >= 0.
  /// An unset post_synapse is the pre_synapse, as in Nengo.
  static Oja make(double learning_rate, Synapse pre_synapse, std::optional<Synapse> post_synapse,
                  double beta);
  /// "oja(learning_rate=1e-06, beta=1, pre_synapse=..., post_synapse=...)".
  std::string describe() const;
};

struct Voja {
  double learning_rate = 1e-2;  // Nengo's defaults
  Synapse post_synapse = Synapse::lowpass(0.005);

  /// Throws ValidationError("voja", ...) unless learning_rate is finite and >= 0.
  static Voja make(double learning_rate, Synapse post_synapse);
  /// "voja(learning_rate=0.01, post_synapse=Lowpass(0.005))".
  std::string describe() const;
};

/// A connection's learning rule.
using LearningRule = std::variant<Pes, Bcm, Oja, Voja>;

/// The rule's describe().
std::string describe(const LearningRule& rule);
/// "PES", "BCM", "Oja", "Voja": for messages.
std::string rule_name(const LearningRule& rule);
/// Whether the rule takes an input (connections into '<name>.learning_rule'): PES its error,
/// Voja its learning signal.
inline bool takes_error(const LearningRule& rule) {
  return std::holds_alternative<Pes>(rule) || std::holds_alternative<Voja>(rule);
}
/// Whether the rule learns the post ensemble's encoders (Voja) rather than the connection's
/// matrix.
inline bool learns_encoders(const LearningRule& rule) { return std::holds_alternative<Voja>(rule); }

}  // namespace nefsim
