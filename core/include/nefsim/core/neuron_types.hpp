#pragma once
// Neuron types (Nengo's nengo.neurons): the tuning curve used to solve decoders, the
// gain/bias that place a neuron's onset and maximum rate, and the fixed-step update that
// the simulator runs. A type is an immutable description; a NeuronGroup holds the state of
// one population of it.
//
// Adding a type: one class here (or in its own header) plus one line in the registry in
// neuron_types.cpp; the YAML key is its name(). A type that wraps another (a rate-to-spike
// type, rates_to_spikes.hpp) is registered in the registry's list of wrappers instead.

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "nefsim/core/rng.hpp"

namespace nefsim {

/// The running state of n neurons of one type, advanced one fixed step at a time.
class NeuronGroup {
 public:
  virtual ~NeuronGroup() = default;
  /// Advances every neuron by one step with input currents J[0..n). Writes the indices of
  /// neurons whose output is non-zero this step to `active` (ascending) and their outputs to
  /// `value` (rates in Hz; a spike is amplitude / dt), both of capacity n, and returns how
  /// many. Allocation-free.
  virtual std::size_t step(const double* J, std::uint32_t* active, double* value) = 0;
  /// Membrane voltages of the n neurons, or nullptr for a type without one.
  virtual const double* voltage() const = 0;
  virtual std::size_t size() const = 0;
};

/// Initial values of a group's state variables by Nengo's name ("voltage", "refractory_time",
/// ...), one per neuron: Nengo's NeuronType.initial_state, already sampled.
using NeuronState = std::map<std::string, std::vector<double>>;

class NeuronType {
 public:
  virtual ~NeuronType() = default;
  /// Registry and YAML name, e.g. "lif".
  virtual std::string name() const = 0;
  /// Parameters and their values, e.g. {"tau_rc": 0.02, "tau_ref": 0.002}.
  virtual std::map<std::string, double> params() const = 0;
  /// True when the output is spikes (amplitude / dt), false for a continuous rate.
  virtual bool spiking() const = 0;
  /// True when one step may hold several spikes of a neuron (its output value is then a
  /// multiple of amplitude / dt), so spike counts must be read from the values, not the events.
  virtual bool multiple_spikes_per_step() const { return false; }
  /// Nengo's amplitude: the output's scale (a spike is amplitude / dt; a rate is multiplied by it).
  virtual double amplitude() const { return 1.0; }
  /// Steady-state output rate (Hz) for a constant input current J.
  virtual double rate(double J) const = 0;
  /// out[i] = rate(J[i]) for i < n; overridden where a loop without virtual calls is faster.
  virtual void rates(const double* J, double* out, std::size_t n) const;
  /// Gain and bias such that rate(gain * x + bias) is 0 up to x = intercept and equals
  /// max_rate at x = 1 for amplitude 1 (as in Nengo, amplitude scales the output afterwards).
  /// Throws ValidationError naming the first neuron whose values cannot be met (object "neuron",
  /// attr "max_rates" or "intercepts").
  virtual void gain_bias(const Eigen::VectorXd& max_rates, const Eigen::VectorXd& intercepts,
                         Eigen::VectorXd& gain, Eigen::VectorXd& bias) const = 0;
  /// The input current at which the neuron starts to fire: rate(J) > 0 exactly for J above it.
  virtual double threshold_current() const = 0;
  /// The inverse of gain_bias (Nengo's max_rates_intercepts), for ensembles given explicit
  /// gains and biases: intercept = (threshold_current - bias) / gain, max rate = rate(gain + bias)
  /// without the amplitude (which gain_bias ignores).
  /// (Virtual for the types whose Nengo inverts numerically, and the wrappers, which delegate.)
  virtual void max_rates_intercepts(const Eigen::VectorXd& gain, const Eigen::VectorXd& bias,
                                    Eigen::VectorXd& max_rates, Eigen::VectorXd& intercepts) const;
  /// State for n neurons stepped with dt. A state variable given in `initial` starts at those
  /// values; the others start as Nengo's defaults, drawn from rng (LIF: voltage ~ U(0, 1), no
  /// neuron refractory). The draws of the defaults do not depend on what `initial` holds
  /// besides their own variable, so an empty `initial` draws as before. Throws
  /// ValidationError for a bad dt or `initial` (check_initial_state).
  std::unique_ptr<NeuronGroup> make_group(std::size_t n, double dt, Rng& rng,
                                          const NeuronState& initial = {}) const;
  /// Nengo's names of the type's state variables, the keys `initial` may hold (none for a
  /// stateless rate type).
  virtual std::vector<std::string> state_names() const { return {}; }
  /// Throws ValidationError (object name(), attr "initial_state") unless every entry of
  /// `initial` names one of state_names() and holds n finite values.
  void check_initial_state(std::size_t n, const NeuronState& initial) const;
  /// The type this one wraps (a rate-to-spike type's base rate type), or nullptr.
  virtual const NeuronType* base() const { return nullptr; }
  /// "lif(tau_rc=0.02, tau_ref=0.002)"; a wrapper's base is its first argument:
  /// "regular_spiking(tanh(tau_ref=0.0025), amplitude=1)".
  std::string describe() const;

 protected:
  /// make_group's work, after its checks: dt > 0, n fits the active indices, `initial` valid.
  virtual std::unique_ptr<NeuronGroup> new_group(std::size_t n, double dt, Rng& rng,
                                                 const NeuronState& initial) const = 0;
};
using NeuronTypePtr = std::shared_ptr<const NeuronType>;

/// Leaky integrate-and-fire, Nengo-exact: the voltage decays toward J by the exact
/// exponential over the part of the step outside the refractory period, a spike happens when
/// the voltage exceeds 1, its time within the step is interpolated, and the refractory period
/// counts from that time. Voltage is clamped below at min_voltage.
class Lif final : public NeuronType {
 public:
  explicit Lif(double tau_rc = 0.02, double tau_ref = 0.002, double min_voltage = 0.0,
               double amplitude = 1.0);
  std::string name() const override { return "lif"; }
  std::map<std::string, double> params() const override;
  bool spiking() const override { return true; }
  double rate(double J) const override;
  void rates(const double* J, double* out, std::size_t n) const override;
  void gain_bias(const Eigen::VectorXd& max_rates, const Eigen::VectorXd& intercepts,
                 Eigen::VectorXd& gain, Eigen::VectorXd& bias) const override;
  double threshold_current() const override { return 1.0; }
  /// "voltage" (~ U(0, 1) by default) and "refractory_time" (0 by default: not refractory).
  std::vector<std::string> state_names() const override { return {"voltage", "refractory_time"}; }
  double tau_rc() const { return tau_rc_; }
  double tau_ref() const { return tau_ref_; }
  double min_voltage() const { return min_voltage_; }
  double amplitude() const override { return amplitude_; }

 private:
  std::unique_ptr<NeuronGroup> new_group(std::size_t n, double dt, Rng& rng,
                                         const NeuronState& initial) const override;
  double tau_rc_, tau_ref_, min_voltage_, amplitude_;
};

/// The rate of Lif as a continuous output: amplitude / (tau_ref + tau_rc log(1 + 1/(J-1))).
class LifRate final : public NeuronType {
 public:
  explicit LifRate(double tau_rc = 0.02, double tau_ref = 0.002, double amplitude = 1.0);
  std::string name() const override { return "lif_rate"; }
  std::map<std::string, double> params() const override;
  bool spiking() const override { return false; }
  double rate(double J) const override;
  void gain_bias(const Eigen::VectorXd& max_rates, const Eigen::VectorXd& intercepts,
                 Eigen::VectorXd& gain, Eigen::VectorXd& bias) const override;
  double threshold_current() const override { return 1.0; }
  double amplitude() const override { return lif_.amplitude(); }

 private:
  std::unique_ptr<NeuronGroup> new_group(std::size_t n, double dt, Rng& rng,
                                         const NeuronState& initial) const override;
  Lif lif_;  // shares the rate curve and gain/bias
};

/// amplitude * max(J, 0).
class RectifiedLinear final : public NeuronType {
 public:
  explicit RectifiedLinear(double amplitude = 1.0);
  std::string name() const override { return "rectified_linear"; }
  std::map<std::string, double> params() const override;
  bool spiking() const override { return false; }
  double rate(double J) const override;
  void gain_bias(const Eigen::VectorXd& max_rates, const Eigen::VectorXd& intercepts,
                 Eigen::VectorXd& gain, Eigen::VectorXd& bias) const override;
  double threshold_current() const override { return 0.0; }
  double amplitude() const override { return amplitude_; }

 private:
  std::unique_ptr<NeuronGroup> new_group(std::size_t n, double dt, Rng& rng,
                                         const NeuronState& initial) const override;
  double amplitude_;
};

/// Integrate max(J, 0) without leak; emit floor(v) spikes and keep the remainder, so the rate
/// equals RectifiedLinear's. Initial voltage ~ U(0, 1).
class SpikingRectifiedLinear final : public NeuronType {
 public:
  explicit SpikingRectifiedLinear(double amplitude = 1.0);
  std::string name() const override { return "spiking_rectified_linear"; }
  std::map<std::string, double> params() const override;
  bool spiking() const override { return true; }
  bool multiple_spikes_per_step() const override { return true; }
  double rate(double J) const override;
  void gain_bias(const Eigen::VectorXd& max_rates, const Eigen::VectorXd& intercepts,
                 Eigen::VectorXd& gain, Eigen::VectorXd& bias) const override;
  double threshold_current() const override { return 0.0; }
  std::vector<std::string> state_names() const override { return {"voltage"}; }
  double amplitude() const override { return amplitude_; }

 private:
  std::unique_ptr<NeuronGroup> new_group(std::size_t n, double dt, Rng& rng,
                                         const NeuronState& initial) const override;
  double amplitude_;
};

/// Creates a registered neuron type from its name and parameters (unset ones keep their
/// defaults), and for a type that wraps another (neuron_type_takes_base) its base, e.g.
/// make_neuron_type("regular_spiking", {}, make_neuron_type("tanh")). Throws ValidationError for
/// an unknown name or parameter, a bad value, a missing base, or a base given to another type.
NeuronTypePtr make_neuron_type(const std::string& name,
                               const std::map<std::string, double>& params = {},
                               NeuronTypePtr base = nullptr);
/// True for a type made around a base type (regular_spiking, stochastic_spiking,
/// poisson_spiking).
bool neuron_type_takes_base(const std::string& name);
/// The parameters of the registered type `name` (without its base) and their defaults.
std::map<std::string, double> neuron_type_defaults(const std::string& name);
/// Names of the registered neuron types, for help texts and error messages.
std::vector<std::string> neuron_type_names();

}  // namespace nefsim
