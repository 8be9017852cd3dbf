#include "nefsim/core/adaptive_lif.hpp"

#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "neuron_support.hpp"

namespace nefsim {
namespace {

using namespace neuron_support;
using Params = std::map<std::string, double>;

// Nengo's adaptation around a LIF or LIFRate group: the inner group steps with J - n, then
// n += (dt / tau_n) (inc_n output - n) for every neuron, written as Nengo writes it so that
// the bits are Nengo's. The inner group is the type's own (for AdaptiveLif, Lif's fastest
// kernel), untouched.
class AdaptiveGroup final : public NeuronGroup {
 public:
  AdaptiveGroup(std::unique_ptr<NeuronGroup> inner, double dt, double tau_n, double inc_n,
                const NeuronState& initial)
      : inner_(std::move(inner)),
        dt_over_tau_n_(dt / tau_n),
        inc_n_(inc_n),
        n_(initial_or(initial, "adaptation", inner_->size(), [] { return 0.0; })),
        J_(inner_->size()),
        output_(inner_->size(), 0.0) {}

  std::size_t step(const double* J, std::uint32_t* active, double* value) override {
    const std::size_t size = n_.size();
    for (std::size_t i = 0; i < size; ++i) J_[i] = J[i] - n_[i];
    const std::size_t k = inner_->step(J_.data(), active, value);
    // The outputs, dense, so that the update is one plain loop over every neuron.
    for (std::size_t f = 0; f < k; ++f) output_[active[f]] = value[f];
    for (std::size_t i = 0; i < size; ++i) n_[i] += dt_over_tau_n_ * (inc_n_ * output_[i] - n_[i]);
    for (std::size_t f = 0; f < k; ++f) output_[active[f]] = 0.0;
    return k;
  }

  const double* voltage() const override { return inner_->voltage(); }
  std::size_t size() const override { return n_.size(); }
  const double* adaptation() const { return n_.data(); }

 private:
  std::unique_ptr<NeuronGroup> inner_;
  double dt_over_tau_n_, inc_n_;
  std::vector<double> n_;       // the adaptation state
  std::vector<double> J_;       // this step's J - n
  std::vector<double> output_;  // zero between steps
};

void check_adaptation(const char* type, double tau_n, double inc_n) {
  require(std::isfinite(tau_n) && tau_n > 0, type, "tau_n", "> 0", tau_n);
  require(std::isfinite(inc_n) && inc_n >= 0, type, "inc_n", ">= 0", inc_n);
}

Params with_adaptation(Params p, double tau_n, double inc_n) {
  p["tau_n"] = tau_n;
  p["inc_n"] = inc_n;
  return p;
}

// The LIF parameters checked as this type's, so that an error names "adaptive_lif", not "lif".
Lif checked_lif(double tau_rc, double tau_ref, double min_voltage, double amplitude) {
  check_lif_params("adaptive_lif", tau_rc, tau_ref, amplitude);
  require(!std::isnan(min_voltage) && min_voltage <= 0, "adaptive_lif", "min_voltage", "<= 0",
          min_voltage);
  return Lif(tau_rc, tau_ref, min_voltage, amplitude);
}

LifRate checked_lif_rate(double tau_rc, double tau_ref, double amplitude) {
  check_lif_params("adaptive_lif_rate", tau_rc, tau_ref, amplitude);
  return LifRate(tau_rc, tau_ref, amplitude);
}

// The inner LIF's part of an AdaptiveLIF's initial state.
NeuronState without_adaptation(NeuronState initial) {
  initial.erase("adaptation");
  return initial;
}

}  // namespace

// --- AdaptiveLif

AdaptiveLif::AdaptiveLif(double tau_n, double inc_n, double tau_rc, double tau_ref,
                         double min_voltage, double amplitude)
    : lif_(checked_lif(tau_rc, tau_ref, min_voltage, amplitude)), tau_n_(tau_n), inc_n_(inc_n) {
  check_adaptation("adaptive_lif", tau_n, inc_n);
}

Params AdaptiveLif::params() const { return with_adaptation(lif_.params(), tau_n_, inc_n_); }

void AdaptiveLif::gain_bias(const Eigen::VectorXd& max_rates, const Eigen::VectorXd& intercepts,
                            Eigen::VectorXd& gain, Eigen::VectorXd& bias) const {
  lif_.gain_bias(max_rates, intercepts, gain, bias);
}

std::unique_ptr<NeuronGroup> AdaptiveLif::new_group(std::size_t n, double dt, Rng& rng,
                                                    const NeuronState& initial) const {
  return std::make_unique<AdaptiveGroup>(lif_.make_group(n, dt, rng, without_adaptation(initial)),
                                         dt, tau_n_, inc_n_, initial);
}

// --- AdaptiveLifRate

AdaptiveLifRate::AdaptiveLifRate(double tau_n, double inc_n, double tau_rc, double tau_ref,
                                 double amplitude)
    : lif_rate_(checked_lif_rate(tau_rc, tau_ref, amplitude)), tau_n_(tau_n), inc_n_(inc_n) {
  check_adaptation("adaptive_lif_rate", tau_n, inc_n);
}

Params AdaptiveLifRate::params() const {
  return with_adaptation(lif_rate_.params(), tau_n_, inc_n_);
}

void AdaptiveLifRate::gain_bias(const Eigen::VectorXd& max_rates, const Eigen::VectorXd& intercepts,
                                Eigen::VectorXd& gain, Eigen::VectorXd& bias) const {
  lif_rate_.gain_bias(max_rates, intercepts, gain, bias);
}

std::unique_ptr<NeuronGroup> AdaptiveLifRate::new_group(std::size_t n, double dt, Rng& rng,
                                                        const NeuronState& initial) const {
  return std::make_unique<AdaptiveGroup>(lif_rate_.make_group(n, dt, rng), dt, tau_n_, inc_n_,
                                         initial);
}

const double* adaptation(const NeuronGroup& group) {
  const auto* adaptive = dynamic_cast<const AdaptiveGroup*>(&group);
  return adaptive ? adaptive->adaptation() : nullptr;
}

}  // namespace nefsim
