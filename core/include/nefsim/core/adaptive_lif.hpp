#pragma once
// Nengo's AdaptiveLIF and AdaptiveLIFRate: LIF (LIFRate) with an adaptation state n that is
// subtracted from the input current, rises with each spike (with the output) and decays with
// tau_n. Each step is Nengo's, in Nengo's order:
//   output = LIF step with the current J - n     (n as the steps before left it)
//   n += (dt / tau_n) (inc_n output - n)          (output is amplitude / dt on a spike)
// n starts at 0 (Nengo's Choice([0])); the LIF state starts as LIF's does.
//
// As in Nengo, the rate curve and gain/bias are LIF's, without adaptation: the decoders are
// solved for the unadapted neuron, so an adapting ensemble fires below the rates its decoders
// assume.

#include "nefsim/core/neuron_types.hpp"

namespace nefsim {

class AdaptiveLif final : public NeuronType {
 public:
  explicit AdaptiveLif(double tau_n = 1.0, double inc_n = 0.01, double tau_rc = 0.02,
                       double tau_ref = 0.002, double min_voltage = 0.0, double amplitude = 1.0);
  std::string name() const override { return "adaptive_lif"; }
  std::map<std::string, double> params() const override;
  bool spiking() const override { return true; }
  double rate(double J) const override { return lif_.rate(J); }
  void rates(const double* J, double* out, std::size_t n) const override { lif_.rates(J, out, n); }
  void gain_bias(const Eigen::VectorXd& max_rates, const Eigen::VectorXd& intercepts,
                 Eigen::VectorXd& gain, Eigen::VectorXd& bias) const override;
  double threshold_current() const override { return 1.0; }
  double amplitude() const override { return lif_.amplitude(); }
  /// LIF's state (voltages ~ U(0, 1), drawn from rng as Lif draws them) and "adaptation",
  /// 0 by default.
  std::vector<std::string> state_names() const override {
    return {"voltage", "refractory_time", "adaptation"};
  }
  double tau_n() const { return tau_n_; }
  double inc_n() const { return inc_n_; }

 private:
  std::unique_ptr<NeuronGroup> new_group(std::size_t n, double dt, Rng& rng,
                                         const NeuronState& initial) const override;
  Lif lif_;  // the step (its fastest kernel), the rate curve and gain/bias
  double tau_n_, inc_n_;
};

class AdaptiveLifRate final : public NeuronType {
 public:
  explicit AdaptiveLifRate(double tau_n = 1.0, double inc_n = 0.01, double tau_rc = 0.02,
                           double tau_ref = 0.002, double amplitude = 1.0);
  std::string name() const override { return "adaptive_lif_rate"; }
  std::map<std::string, double> params() const override;
  bool spiking() const override { return false; }
  double rate(double J) const override { return lif_rate_.rate(J); }
  void gain_bias(const Eigen::VectorXd& max_rates, const Eigen::VectorXd& intercepts,
                 Eigen::VectorXd& gain, Eigen::VectorXd& bias) const override;
  double threshold_current() const override { return 1.0; }
  double amplitude() const override { return lif_rate_.amplitude(); }
  std::vector<std::string> state_names() const override { return {"adaptation"}; }
  double tau_n() const { return tau_n_; }
  double inc_n() const { return inc_n_; }

 private:
  std::unique_ptr<NeuronGroup> new_group(std::size_t n, double dt, Rng& rng,
                                         const NeuronState& initial) const override;
  LifRate lif_rate_;
  double tau_n_, inc_n_;
};

/// The adaptation state n of a group that AdaptiveLif or AdaptiveLifRate made (Nengo's probeable
/// "adaptation"), or nullptr for a group of another type.
const double* adaptation(const NeuronGroup& group);

}  // namespace nefsim
