#pragma once
// Nengo's saturating rate neurons, Sigmoid and Tanh: continuous rates that approach
// 1 / tau_ref. Their intercept is where the curve crosses its middle (J = 0): the half-maximum
// of a Sigmoid, the zero of a Tanh (whose rate is negative below it), as in Nengo.

#include "nefsim/core/neuron_types.hpp"

namespace nefsim {

/// rate = (1 / tau_ref) / (1 + exp(-J)).
class Sigmoid final : public NeuronType {
 public:
  explicit Sigmoid(double tau_ref = 0.0025);
  std::string name() const override { return "sigmoid"; }
  std::map<std::string, double> params() const override { return {{"tau_ref", tau_ref_}}; }
  bool spiking() const override { return false; }
  double rate(double J) const override;
  void gain_bias(const Eigen::VectorXd& max_rates, const Eigen::VectorXd& intercepts,
                 Eigen::VectorXd& gain, Eigen::VectorXd& bias) const override;
  double threshold_current() const override { return 0.0; }  // the intercept's current

 private:
  std::unique_ptr<NeuronGroup> new_group(std::size_t n, double dt, Rng& rng,
                                         const NeuronState& initial) const override;
  double tau_ref_;
};

/// rate = (1 / tau_ref) tanh(J).
class Tanh final : public NeuronType {
 public:
  explicit Tanh(double tau_ref = 0.0025);
  std::string name() const override { return "tanh"; }
  std::map<std::string, double> params() const override { return {{"tau_ref", tau_ref_}}; }
  bool spiking() const override { return false; }
  double rate(double J) const override;
  void gain_bias(const Eigen::VectorXd& max_rates, const Eigen::VectorXd& intercepts,
                 Eigen::VectorXd& gain, Eigen::VectorXd& bias) const override;
  double threshold_current() const override { return 0.0; }  // the intercept's current

 private:
  std::unique_ptr<NeuronGroup> new_group(std::size_t n, double dt, Rng& rng,
                                         const NeuronState& initial) const override;
  double tau_ref_;
};

}  // namespace nefsim
