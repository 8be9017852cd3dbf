#pragma once
// The leaky integrate-and-fire neuron in physical units, as the paper's MATLAB experiment and
// the Lu.i board write it:
//   C_mem dV/dt = -g_leak (V - V_leak) + I,   a spike when V reaches V_th, then V = V_reset
// (and, optionally, a refractory period). With tau_mem = C_mem / g_leak long (100 s in the
// paper) the neuron is nearly a perfect integrator, so its rate is nearly proportional to its
// input current: rate ~ I / (C_mem (V_th - V_reset)). That is the rate-coded regime in which two
// of them compute u = -K x from state-encoded spike trains (examples/two_neuron/).
//
// The membrane has a lower rail, v_min (Nengo's min_voltage; default 0 = V_reset): without one, a
// neuron driven by a large negative current would sink so far that it could not fire for many
// seconds after the current turned positive, which is not what the two-neuron controller, whose
// neurons take turns, nor an analog board's bounded membrane does.
//
// A non-finite current silences a neuron for good and leaves its voltage NaN.
//
// The input J is the current I. A synapse in front of it gives the paper's synaptic kernel
// (Lowpass(tau_syn), normalised to unit area, so a weight w delivers a charge w per spike); no
// synapse is the paper's summing-junction limit, where each input spike adds w / C_mem to V.

#include "nefsim/core/neuron_types.hpp"

namespace nefsim {

class MembraneLif final : public NeuronType {
 public:
  /// Defaults: C_mem 1, g_leak 0.01 (tau_mem 100 s), V_leak 0, V_th 1, V_reset 0, V_min 0, no
  /// refractory period, amplitude 1.
  explicit MembraneLif(double c_mem = 1.0, double g_leak = 0.01, double v_leak = 0.0,
                       double v_th = 1.0, double v_reset = 0.0, double v_min = 0.0,
                       double tau_ref = 0.0, double amplitude = 1.0);
  std::string name() const override { return "membrane_lif"; }
  std::map<std::string, double> params() const override;
  bool spiking() const override { return true; }
  bool multiple_spikes_per_step() const override { return true; }
  /// amplitude / (tau_ref + tau_mem ln((V_inf - V_reset) / (V_inf - V_th))), V_inf = V_leak + J /
  /// g_leak.
  double rate(double J) const override;
  void gain_bias(const Eigen::VectorXd& max_rates, const Eigen::VectorXd& intercepts,
                 Eigen::VectorXd& gain, Eigen::VectorXd& bias) const override;
  /// g_leak (V_th - V_leak): the current that holds V at threshold.
  double threshold_current() const override { return g_leak_ * (v_th_ - v_leak_); }
  /// "voltage" (~ U(V_reset, V_th) by default) and "refractory_time" (0 by default), as LIF's.
  std::vector<std::string> state_names() const override { return {"voltage", "refractory_time"}; }

  double c_mem() const { return c_mem_; }
  double g_leak() const { return g_leak_; }
  double v_leak() const { return v_leak_; }
  double v_th() const { return v_th_; }
  double v_reset() const { return v_reset_; }
  double v_min() const { return v_min_; }
  double tau_ref() const { return tau_ref_; }
  double amplitude() const override { return amplitude_; }
  double tau_mem() const { return c_mem_ / g_leak_; }

 private:
  std::unique_ptr<NeuronGroup> new_group(std::size_t n, double dt, Rng& rng,
                                         const NeuronState& initial) const override;
  double c_mem_, g_leak_, v_leak_, v_th_, v_reset_, v_min_, tau_ref_, amplitude_;
};

}  // namespace nefsim
