#pragma once
// Nengo's rate-to-spike types (RatesToSpikesNeuronType): RegularSpiking, StochasticSpiking and
// PoissonSpiking around a rate type, the base. Each step the base's group runs on the input
// current (with its own state, e.g. an AdaptiveLIFRate's adaptation) and its output r, a rate
// in Hz with the base's amplitude, becomes spikes of amplitude / dt:
//   regular:    v += dt r; k = floor(v); v -= k                (v ~ U(0, 1) at the start)
//   stochastic: q, f = integer and fractional parts of dt |r|; k = q + (u < f), u ~ U(0, 1)
//   poisson:    k ~ Poisson(dt |r|)
// and the output is (amplitude / dt) k, times sign(r) for the stochastic and Poisson ones.
// A base whose rate is negative (Tanh) gives negative spikes: floor rounds toward -inf, as in
// Nengo. The stochastic and Poisson draws come from a stream of the group's rng, so they have
// Nengo's statistics, not numpy's numbers.
//
// The tuning curve, gain/bias, threshold and max_rates_intercepts are the base's (as in Nengo,
// this type's amplitude scales the spikes only: the decoders are solved for the base's rates).

#include "nefsim/core/neuron_types.hpp"

namespace nefsim {

enum class SpikeConversion { regular, stochastic, poisson };

class RatesToSpikes final : public NeuronType {
 public:
  /// Throws ValidationError for a null or spiking base, or an amplitude that is not > 0.
  RatesToSpikes(SpikeConversion conversion, NeuronTypePtr base, double amplitude = 1.0);
  /// "regular_spiking", "stochastic_spiking" or "poisson_spiking".
  std::string name() const override;
  std::map<std::string, double> params() const override { return {{"amplitude", amplitude_}}; }
  bool spiking() const override { return true; }
  bool multiple_spikes_per_step() const override { return true; }
  double amplitude() const override { return amplitude_; }
  double rate(double J) const override { return base_->rate(J); }
  void rates(const double* J, double* out, std::size_t n) const override {
    base_->rates(J, out, n);
  }
  void gain_bias(const Eigen::VectorXd& max_rates, const Eigen::VectorXd& intercepts,
                 Eigen::VectorXd& gain, Eigen::VectorXd& bias) const override {
    base_->gain_bias(max_rates, intercepts, gain, bias);
  }
  void max_rates_intercepts(const Eigen::VectorXd& gain, const Eigen::VectorXd& bias,
                            Eigen::VectorXd& max_rates,
                            Eigen::VectorXd& intercepts) const override {
    base_->max_rates_intercepts(gain, bias, max_rates, intercepts);
  }
  double threshold_current() const override { return base_->threshold_current(); }
  /// The base's state, and for regular_spiking its own "voltage" (~ U(0, 1) by default).
  std::vector<std::string> state_names() const override;
  const NeuronType* base() const override { return base_.get(); }
  SpikeConversion conversion() const { return conversion_; }

 private:
  std::unique_ptr<NeuronGroup> new_group(std::size_t n, double dt, Rng& rng,
                                         const NeuronState& initial) const override;
  SpikeConversion conversion_;
  NeuronTypePtr base_;
  double amplitude_;
};

}  // namespace nefsim
