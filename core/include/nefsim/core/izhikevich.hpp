#pragma once
// Nengo's Izhikevich neuron (nengo.Izhikevich; Izhikevich 2003, in Nengo's names): voltage v in
// mV and recovery u, each step (Nengo's order, with its clip of J at -30 and its time unit, ms,
// as the factor 1000)
//   v += 1000 (0.04 v^2 + 5 v + 140 - u + max(J, -30)) dt
//   spike if v >= 30, then v = reset_voltage
//   u += 1000 tau_recovery (coupling v - u) dt, then u += reset_recovery on a spike
// Initial state as Nengo's: v ~ U(0, 1), u = 0.
//
// Its tuning curve has no closed form, so everything built on it is Nengo's numerical version:
// rate(J) is Nengo's settled_firingrate (from v = u = 0, dt 1 ms, 1 settling step, then the
// spikes of 1000 steps averaged), gain_bias Nengo's NeuronType.gain_bias (a search for the
// threshold and top currents on 101-point grids, then np.interp) and max_rates_intercepts
// Nengo's NeuronType.max_rates_intercepts (the intercept read off a 101-point grid of x), each
// reproduced operation for operation, so the gains, biases and decoders are Nengo's.

#include "nefsim/core/neuron_types.hpp"

namespace nefsim {

class Izhikevich final : public NeuronType {
 public:
  /// Nengo's regular-spiking defaults.
  explicit Izhikevich(double tau_recovery = 0.02, double coupling = 0.2,
                      double reset_voltage = -65.0, double reset_recovery = 8.0);
  std::string name() const override { return "izhikevich"; }
  std::map<std::string, double> params() const override;
  bool spiking() const override { return true; }
  double rate(double J) const override;
  void gain_bias(const Eigen::VectorXd& max_rates, const Eigen::VectorXd& intercepts,
                 Eigen::VectorXd& gain, Eigen::VectorXd& bias) const override;
  void max_rates_intercepts(const Eigen::VectorXd& gain, const Eigen::VectorXd& bias,
                            Eigen::VectorXd& max_rates, Eigen::VectorXd& intercepts) const override;
  /// The lowest current with rate(J) > 0, by bisection to the last bit (computed per call).
  double threshold_current() const override;
  /// "voltage" (~ U(0, 1) by default) and "recovery" (0 by default).
  std::vector<std::string> state_names() const override { return {"voltage", "recovery"}; }

  double tau_recovery() const { return tau_recovery_; }
  double coupling() const { return coupling_; }
  double reset_voltage() const { return reset_voltage_; }
  double reset_recovery() const { return reset_recovery_; }

 private:
  std::unique_ptr<NeuronGroup> new_group(std::size_t n, double dt, Rng& rng,
                                         const NeuronState& initial) const override;
  double tau_recovery_, coupling_, reset_voltage_, reset_recovery_;
};

}  // namespace nefsim
