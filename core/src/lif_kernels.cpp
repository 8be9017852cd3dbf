// The LIF group, the portable kernel and the choice of kernel.

#include "lif_kernels.hpp"

#include <cmath>

#include <sleef.h>

#include "lif_step.hpp"
#include "nefsim/core/neuron_types.hpp"
#include "nefsim/core/rng.hpp"
#include "neuron_support.hpp"

namespace nefsim::lif_kernels {
namespace {

// Plain C++, with the C library's log1p and expm1: on glibc, Nengo's bits exactly.
struct Portable {
  static constexpr std::size_t width = 1;

  static std::size_t pass(const Constants& c, double* v, double* rt, const double* J, std::size_t n,
                          std::uint32_t* active, std::uint32_t* partial, std::size_t& n_partial) {
    return pass_one_by_one<Portable>(c, v, rt, J, 0, n, active, 0, partial, n_partial);
  }
  static void log1p(double* x, std::size_t m) {
    for (std::size_t f = 0; f < m; ++f) x[f] = std::log1p(x[f]);
  }
  static void expm1(double* x, std::size_t m) {
    for (std::size_t f = 0; f < m; ++f) x[f] = std::expm1(x[f]);
  }
};

std::size_t step_portable(const Constants& c, State& s, const double* J, std::size_t n,
                          std::uint32_t* active, double* value) {
  return lif_step<Portable>(c, s, J, n, active, value);
}

// Nengo's LIF: its state, and the step of the kernel it was given.
class LifGroup final : public NeuronGroup {
 public:
  LifGroup(const Lif& type, std::size_t n, double dt, Rng& rng, const Named& kernel,
           const NeuronState& initial)
      : constants_{dt,
                   type.tau_rc(),
                   type.tau_ref(),
                   kernel.expm1(-dt / type.tau_rc()),
                   type.min_voltage(),
                   type.amplitude() / dt},
        kernel_(kernel.kernel),
        v_(neuron_support::initial_or(initial, "voltage", n, [&] { return rng.uniform(); })),
        rt_(neuron_support::initial_or(initial, "refractory_time", n, [] { return 0.0; })),
        partial_(n),
        scratch_(n + kScratchPad) {
    // The kernel integrates the part of a step after the refractory period only for the
    // neurons listed in partial_; a given refractory time may end within the first step.
    for (std::size_t i = 0; i < n; ++i) {
      const double r = rt_[i] - dt;
      partial_[n_partial_] = static_cast<std::uint32_t>(i);
      n_partial_ += (r > 0) & (r < dt);
    }
  }

  std::size_t step(const double* J, std::uint32_t* active, double* value) override {
    State s{v_.data(), rt_.data(), partial_.data(), n_partial_, scratch_.data()};
    const std::size_t k = kernel_(constants_, s, J, v_.size(), active, value);
    n_partial_ = s.n_partial;
    return k;
  }

  const double* voltage() const override { return v_.data(); }
  std::size_t size() const override { return v_.size(); }

 private:
  Constants constants_;
  Kernel kernel_;
  std::vector<double> v_, rt_;
  std::vector<std::uint32_t> partial_;
  std::size_t n_partial_ = 0;  // neurons listed in partial_ for the next step
  std::vector<double> scratch_;
};

double libm_log1p(double x) { return std::log1p(x); }
double libm_expm1(double x) { return std::expm1(x); }
#if NEFSIM_X86_KERNELS
// SLEEF's scalar finz functions (they need FMA, as the vector kernels do).
double sleef_log1p(double x) { return Sleef_finz_log1pd1_u10purecfma(x); }
double sleef_expm1(double x) { return Sleef_finz_expm1d1_u10purecfma(x); }
#endif

std::vector<Named> detect() {
  std::vector<Named> kernels;
#if NEFSIM_X86_KERNELS
  // SLEEF's finz functions use FMA at every width.
  __builtin_cpu_init();
  const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  if (avx2 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl"))
    kernels.push_back({"avx512", step_avx512, sleef_log1p, sleef_expm1});
  if (avx2) kernels.push_back({"avx2", step_avx2, sleef_log1p, sleef_expm1});
#endif
  kernels.push_back({"portable", step_portable, libm_log1p, libm_expm1});
  return kernels;
}

}  // namespace

std::unique_ptr<NeuronGroup> make_lif_group(const Lif& type, std::size_t n, double dt, Rng& rng,
                                            const Named& kernel, const NeuronState& initial) {
  return std::make_unique<LifGroup>(type, n, dt, rng, kernel, initial);
}

const std::vector<Named>& available() {
  static const std::vector<Named> kernels = detect();
  return kernels;
}

}  // namespace nefsim::lif_kernels
