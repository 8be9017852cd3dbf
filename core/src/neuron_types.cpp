#include "nefsim/core/neuron_types.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <utility>

#include "lif_kernels.hpp"
#include "nefsim/core/adaptive_lif.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"
#include "nefsim/core/izhikevich.hpp"
#include "nefsim/core/membrane_lif.hpp"
#include "nefsim/core/rates_to_spikes.hpp"
#include "nefsim/core/saturating_rates.hpp"
#include "neuron_support.hpp"
#include "registry.hpp"

namespace nefsim {
namespace {

using namespace neuron_support;

// Nengo's SpikingRectifiedLinear.step.
class SpikingRectifiedLinearGroup final : public NeuronGroup {
 public:
  SpikingRectifiedLinearGroup(double amplitude, std::size_t n, double dt, Rng& rng,
                              const NeuronState& initial)
      : dt_(dt),
        spike_(amplitude / dt),
        v_(initial_or(initial, "voltage", n, [&] { return rng.uniform(); })) {}
  std::size_t step(const double* J, std::uint32_t* active, double* value) override {
    return compact_outputs(v_.size(), active, value, [&](std::size_t i) {
      // std::max(J, 0) keeps a NaN current, as numpy.maximum does.
      const double v = v_[i] + std::max(J[i], 0.0) * dt_;
      const double spikes = std::floor(v);
      v_[i] = v - spikes;
      return spike_ * spikes;
    });
  }
  const double* voltage() const override { return v_.data(); }
  std::size_t size() const override { return v_.size(); }

 private:
  double dt_, spike_;
  std::vector<double> v_;
};

// Nengo's LIFRate.gain_bias. Like Nengo, it ignores the amplitude, which scales the output.
void lif_gain_bias(double tau_rc, double tau_ref, const Eigen::VectorXd& max_rates,
                   const Eigen::VectorXd& intercepts, Eigen::VectorXd& gain,
                   Eigen::VectorXd& bias) {
  const double inv_tau_ref = tau_ref > 0 ? 1.0 / tau_ref : std::numeric_limits<double>::infinity();
  fill_gain_bias(
      max_rates, intercepts, gain, bias,
      [&](Eigen::Index i, double r, double c, double& g, double& b) {
        if (r > inv_tau_ref)  // (at 1/tau_ref exactly the gain is infinite, caught below)
          throw ValidationError("neuron", "max_rates",
                                neuron_prefix(i) + "max rate " + format_number(r) +
                                    " Hz exceeds 1/tau_ref = " + format_number(inv_tau_ref) +
                                    " Hz; lower the max rate or tau_ref");
        const double x = 1.0 / (1 - std::exp((tau_ref - 1.0 / r) / tau_rc));
        g = (1 - x) / (c - 1.0);
        b = 1 - g * c;
        check_gain(i, g, b, r, c);
      });
}

// Nengo's RectifiedLinear.gain_bias, shared with the spiking version.
void relu_gain_bias(const Eigen::VectorXd& max_rates, const Eigen::VectorXd& intercepts,
                    Eigen::VectorXd& gain, Eigen::VectorXd& bias) {
  fill_gain_bias(max_rates, intercepts, gain, bias,
                 [](Eigen::Index i, double r, double c, double& g, double& b) {
                   g = r / (1 - c);
                   b = -c * g;
                   check_gain(i, g, b, r, c);
                 });
}

}  // namespace

void NeuronType::rates(const double* J, double* out, std::size_t n) const {
  for (std::size_t i = 0; i < n; ++i) out[i] = rate(J[i]);
}

void NeuronType::max_rates_intercepts(const Eigen::VectorXd& gain, const Eigen::VectorXd& bias,
                                      Eigen::VectorXd& max_rates,
                                      Eigen::VectorXd& intercepts) const {
  const double j_th = threshold_current();
  intercepts = (j_th - bias.array()) / gain.array();
  // gain_bias ignores the amplitude (as Nengo does), so its inverse leaves it out too.
  const double scale = 1.0 / amplitude();
  max_rates.resize(gain.size());
  for (Eigen::Index i = 0; i < gain.size(); ++i) max_rates[i] = scale * rate(gain[i] + bias[i]);
}

std::unique_ptr<NeuronGroup> NeuronType::make_group(std::size_t n, double dt, Rng& rng,
                                                    const NeuronState& initial) const {
  check_group_args(n, dt);
  check_initial_state(n, initial);
  return new_group(n, dt, rng, initial);
}

void NeuronType::check_initial_state(std::size_t n, const NeuronState& initial) const {
  const std::vector<std::string> names = state_names();
  for (const auto& [key, values] : initial) {
    if (std::find(names.begin(), names.end(), key) == names.end())
      throw ValidationError(name(), "initial_state",
                            "unknown state variable '" + key + "'; " + name() + " has " +
                                (names.empty() ? std::string("none") : join(names)));
    if (values.size() != n)
      throw ValidationError(name(), "initial_state",
                            "'" + key + "' has " + std::to_string(values.size()) + " values for " +
                                std::to_string(n) + " neurons");
    for (std::size_t i = 0; i < n; ++i)
      if (!std::isfinite(values[i]))
        throw ValidationError(name(), "initial_state",
                              "'" + key + "' of neuron " + std::to_string(i) + " is " +
                                  format_number(values[i]) + "; it must be finite");
  }
}

std::string NeuronType::describe() const {
  std::string call = describe_call(name(), params());  // not const: returned by move
  if (!base()) return call;
  // The base first, as Nengo's RegularSpiking(Tanh()) takes it.
  const std::size_t open = call.find('(') + 1;
  return call.substr(0, open) + base()->describe() + (call[open] == ')' ? "" : ", ") +
         call.substr(open);
}

// --- Lif

Lif::Lif(double tau_rc, double tau_ref, double min_voltage, double amplitude)
    : tau_rc_(tau_rc), tau_ref_(tau_ref), min_voltage_(min_voltage), amplitude_(amplitude) {
  check_lif_params("lif", tau_rc, tau_ref, amplitude);
  // Nengo's bound; the step relies on it (a voltage above 1 is always a spike). -inf is no
  // floor at all, as in Nengo.
  require(!std::isnan(min_voltage) && min_voltage <= 0, "lif", "min_voltage", "<= 0", min_voltage);
}

Params Lif::params() const {
  return {{"tau_rc", tau_rc_},
          {"tau_ref", tau_ref_},
          {"min_voltage", min_voltage_},
          {"amplitude", amplitude_}};
}

double Lif::rate(double J) const {
  const double j = J - 1;
  return j > 0 ? amplitude_ / (tau_ref_ + tau_rc_ * std::log1p(1.0 / j)) : 0.0;
}

void Lif::rates(const double* J, double* out, std::size_t n) const {
  for (std::size_t i = 0; i < n; ++i) out[i] = Lif::rate(J[i]);
}

void Lif::gain_bias(const Eigen::VectorXd& max_rates, const Eigen::VectorXd& intercepts,
                    Eigen::VectorXd& gain, Eigen::VectorXd& bias) const {
  lif_gain_bias(tau_rc_, tau_ref_, max_rates, intercepts, gain, bias);
}

std::unique_ptr<NeuronGroup> Lif::new_group(std::size_t n, double dt, Rng& rng,
                                            const NeuronState& initial) const {
  return lif_kernels::make_lif_group(*this, n, dt, rng, lif_kernels::available().front(), initial);
}

// --- LifRate

namespace {
Lif checked_lif_rate(double tau_rc, double tau_ref, double amplitude) {
  check_lif_params("lif_rate", tau_rc, tau_ref, amplitude);  // named as this type, not "lif"
  return Lif(tau_rc, tau_ref, 0.0, amplitude);
}
}  // namespace

LifRate::LifRate(double tau_rc, double tau_ref, double amplitude)
    : lif_(checked_lif_rate(tau_rc, tau_ref, amplitude)) {}

Params LifRate::params() const {
  return {{"tau_rc", lif_.tau_rc()}, {"tau_ref", lif_.tau_ref()}, {"amplitude", lif_.amplitude()}};
}

double LifRate::rate(double J) const { return lif_.rate(J); }

void LifRate::gain_bias(const Eigen::VectorXd& max_rates, const Eigen::VectorXd& intercepts,
                        Eigen::VectorXd& gain, Eigen::VectorXd& bias) const {
  lif_.gain_bias(max_rates, intercepts, gain, bias);
}

std::unique_ptr<NeuronGroup> LifRate::new_group(std::size_t n, double, Rng&,
                                                const NeuronState&) const {
  return std::make_unique<RateGroup<Lif>>(lif_, n);
}

// --- RectifiedLinear and SpikingRectifiedLinear

RectifiedLinear::RectifiedLinear(double amplitude) : amplitude_(amplitude) {
  require(std::isfinite(amplitude) && amplitude > 0, "rectified_linear", "amplitude", "> 0",
          amplitude);
}

Params RectifiedLinear::params() const { return {{"amplitude", amplitude_}}; }

double RectifiedLinear::rate(double J) const { return amplitude_ * std::max(J, 0.0); }

void RectifiedLinear::gain_bias(const Eigen::VectorXd& max_rates, const Eigen::VectorXd& intercepts,
                                Eigen::VectorXd& gain, Eigen::VectorXd& bias) const {
  relu_gain_bias(max_rates, intercepts, gain, bias);
}

std::unique_ptr<NeuronGroup> RectifiedLinear::new_group(std::size_t n, double, Rng&,
                                                        const NeuronState&) const {
  return std::make_unique<RateGroup<RectifiedLinear>>(*this, n);
}

SpikingRectifiedLinear::SpikingRectifiedLinear(double amplitude) : amplitude_(amplitude) {
  require(std::isfinite(amplitude) && amplitude > 0, "spiking_rectified_linear", "amplitude", "> 0",
          amplitude);
}

Params SpikingRectifiedLinear::params() const { return {{"amplitude", amplitude_}}; }

double SpikingRectifiedLinear::rate(double J) const { return amplitude_ * std::max(J, 0.0); }

void SpikingRectifiedLinear::gain_bias(const Eigen::VectorXd& max_rates,
                                       const Eigen::VectorXd& intercepts, Eigen::VectorXd& gain,
                                       Eigen::VectorXd& bias) const {
  relu_gain_bias(max_rates, intercepts, gain, bias);
}

std::unique_ptr<NeuronGroup> SpikingRectifiedLinear::new_group(std::size_t n, double dt, Rng& rng,
                                                               const NeuronState& initial) const {
  return std::make_unique<SpikingRectifiedLinearGroup>(amplitude_, n, dt, rng, initial);
}

// --- Registry

namespace {

template <class T>
NeuronTypePtr make_default() {
  return std::make_shared<T>();
}

const RegistryEntry<NeuronTypePtr> kRegistry[] = {
    {"lif", make_default<Lif>,
     [](const Params& p) -> NeuronTypePtr {
       return std::make_shared<Lif>(p.at("tau_rc"), p.at("tau_ref"), p.at("min_voltage"),
                                    p.at("amplitude"));
     }},
    {"lif_rate", make_default<LifRate>,
     [](const Params& p) -> NeuronTypePtr {
       return std::make_shared<LifRate>(p.at("tau_rc"), p.at("tau_ref"), p.at("amplitude"));
     }},
    {"rectified_linear", make_default<RectifiedLinear>,
     [](const Params& p) -> NeuronTypePtr {
       return std::make_shared<RectifiedLinear>(p.at("amplitude"));
     }},
    {"spiking_rectified_linear", make_default<SpikingRectifiedLinear>,
     [](const Params& p) -> NeuronTypePtr {
       return std::make_shared<SpikingRectifiedLinear>(p.at("amplitude"));
     }},
    {"membrane_lif", make_default<MembraneLif>,
     [](const Params& p) -> NeuronTypePtr {
       return std::make_shared<MembraneLif>(p.at("c_mem"), p.at("g_leak"), p.at("v_leak"),
                                            p.at("v_th"), p.at("v_reset"), p.at("v_min"),
                                            p.at("tau_ref"), p.at("amplitude"));
     }},
    {"adaptive_lif", make_default<AdaptiveLif>,
     [](const Params& p) -> NeuronTypePtr {
       return std::make_shared<AdaptiveLif>(p.at("tau_n"), p.at("inc_n"), p.at("tau_rc"),
                                            p.at("tau_ref"), p.at("min_voltage"),
                                            p.at("amplitude"));
     }},
    {"adaptive_lif_rate", make_default<AdaptiveLifRate>,
     [](const Params& p) -> NeuronTypePtr {
       return std::make_shared<AdaptiveLifRate>(p.at("tau_n"), p.at("inc_n"), p.at("tau_rc"),
                                                p.at("tau_ref"), p.at("amplitude"));
     }},
    {"sigmoid", make_default<Sigmoid>,
     [](const Params& p) -> NeuronTypePtr { return std::make_shared<Sigmoid>(p.at("tau_ref")); }},
    {"tanh", make_default<Tanh>,
     [](const Params& p) -> NeuronTypePtr { return std::make_shared<Tanh>(p.at("tau_ref")); }},
    {"izhikevich", make_default<Izhikevich>,
     [](const Params& p) -> NeuronTypePtr {
       return std::make_shared<Izhikevich>(p.at("tau_recovery"), p.at("coupling"),
                                           p.at("reset_voltage"), p.at("reset_recovery"));
     }},
};

// The types made around a base type (YAML `base:`, Python `base=`): each from its base and its
// own numeric parameters, over the defaults make_default gives.
struct WrapperEntry {
  const char* name;
  NeuronTypePtr (*make_default)(NeuronTypePtr base);
  NeuronTypePtr (*make)(NeuronTypePtr base, const Params& p);  // p holds every parameter
};

template <SpikeConversion C>
constexpr WrapperEntry rates_to_spikes(const char* name) {
  return {name,
          [](NeuronTypePtr base) -> NeuronTypePtr {
            return std::make_shared<RatesToSpikes>(C, std::move(base));
          },
          [](NeuronTypePtr base, const Params& p) -> NeuronTypePtr {
            return std::make_shared<RatesToSpikes>(C, std::move(base), p.at("amplitude"));
          }};
}

const WrapperEntry kWrappers[] = {
    rates_to_spikes<SpikeConversion::regular>("regular_spiking"),
    rates_to_spikes<SpikeConversion::stochastic>("stochastic_spiking"),
    rates_to_spikes<SpikeConversion::poisson>("poisson_spiking"),
};

const WrapperEntry* find_wrapper(const std::string& name) {
  for (const WrapperEntry& w : kWrappers)
    if (name == w.name) return &w;
  return nullptr;
}

}  // namespace

std::vector<std::string> neuron_type_names() {
  std::vector<std::string> names = registered_names<NeuronTypePtr>(kRegistry);
  for (const WrapperEntry& w : kWrappers) names.emplace_back(w.name);
  return names;
}

bool neuron_type_takes_base(const std::string& name) { return find_wrapper(name) != nullptr; }

Params neuron_type_defaults(const std::string& name) {
  if (const WrapperEntry* w = find_wrapper(name))
    return w->make_default(std::make_shared<LifRate>())->params();  // any rate base will do
  return make_neuron_type(name)->params();
}

NeuronTypePtr make_neuron_type(const std::string& name, const Params& params, NeuronTypePtr base) {
  if (const WrapperEntry* w = find_wrapper(name)) {
    if (!base)
      throw ValidationError(name, "base",
                            "needs a base rate type, e.g. {type: " + name + ", base: lif_rate}");
    const Params merged = merged_params(name, w->make_default(base)->params(), params);
    return w->make(std::move(base), merged);
  }
  const std::vector<std::string> names = neuron_type_names();
  if (std::find(names.begin(), names.end(), name) == names.end())
    throw ValidationError("neuron", "type",
                          "unknown neuron type '" + name + "'; known: " + join(names));
  if (base) {
    std::vector<std::string> wrappers;
    for (const WrapperEntry& w : kWrappers) wrappers.emplace_back(w.name);
    throw ValidationError(name, "base", "takes no base type (only " + join(wrappers) + " do)");
  }
  return make_registered<NeuronTypePtr>(kRegistry, "neuron", "neuron type", name, params);
}

}  // namespace nefsim
