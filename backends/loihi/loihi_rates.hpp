#pragma once
// The chip's tuning curves: the steady firing rate of a compartment for a constant input
// current J, counting whole steps as the integer update does (loihi.md §1d, nengo-loihi
// neurons.py loihi_rates). Decoders for the chip are solved against these, not the ideal
// LIF curve: a period of k.3 steps lasts k + 1 steps on the chip.

#include <cstddef>

#include "chip_model.hpp"

namespace nefsim::loihi {

/// Made by chip_lif or chip_integrate_and_fire, which set the derived fields consistently.
struct ChipNeuron {
  CompartmentKind kind = CompartmentKind::lif;
  double retention = 1.0;  // lif: (4096 - decay_v) / 4096 per step
  int held_steps = 0;      // lif: steps v is held at 0 after a spike (refract_delay - 1)
  double dt = 0.001;
  double inv_log_retention = 0.0;  // 1 / ln(retention), precomputed
  /// Spikes per second for input current J (threshold 1).
  double rate(double J) const;
  void rates(const double* J, double* out, std::size_t n) const {
    for (std::size_t i = 0; i < n; ++i) out[i] = rate(J[i]);
  }
};

/// The chip's version of an LIF (tau_rc, tau_ref) or integrate-and-fire neuron at dt.
ChipNeuron chip_lif(double tau_rc, double tau_ref, double dt, const std::string& what);
ChipNeuron chip_integrate_and_fire(double dt);

}  // namespace nefsim::loihi
