#pragma once
// The kernels behind LifGroup::step (neuron_types.cpp): Nengo's LIF.step restructured so that
// its cost follows the spikes and every loop over many neurons is vectorised, with one kernel
// per instruction set and the fastest one this CPU runs chosen once, at start-up.
//
// Per step:
//   1. the neurons listed last step as leaving their refractory period within this step
//      (0 < rt - dt < dt after this step's decrement) integrate over the rest of it:
//      v = max(v - (J - v) expm1(-(dt - r) / tau_rc), v_min);
//   2. one pass over every neuron decrements its refractory clock r = rt - dt and gives it
//      the whole-step update v = max(v - (J - v) f, v_min), where f is the constant
//      expm1(-dt / tau_rc) for a neuron no longer refractory (r <= 0) and -0 for one still
//      refractory (which leaves its voltage unchanged exactly, and lets the voltages of step
//      1 through), listing the neurons above 1 (ascending) and those that will be partial
//      next step (0 < r - dt < dt);
//   3. the listed neurons spike: t = dt + tau_rc log1p(-(v - 1) / (J - 1)), v = 0,
//      rt = tau_ref + t, and one whose new clock ends within the next step is listed too.
// For finite currents this is Nengo's formula operation for operation, so a kernel differs from
// it only in its log1p and expm1 (an infinite current can give NaN where Nengo spikes): the vector
// kernels use SLEEF's deterministic ("finz", 1-ulp) functions, which give the same bits at every
// vector width, so every CPU with AVX2 and FMA gives the same spikes and voltages; the portable
// kernel uses the C library's (as Nengo's numpy does).

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace nefsim {
class Lif;
class NeuronGroup;
class Rng;
using NeuronState = std::map<std::string, std::vector<double>>;
}  // namespace nefsim

namespace nefsim::lif_kernels {

struct Constants {
  double dt, tau_rc, tau_ref;
  double decay;  // expm1(-dt / tau_rc), the whole-step factor
  double v_min;  // <= 0
  double spike;  // amplitude / dt
};

// A group's arrays, each of capacity n; `scratch` has n + kScratchPad, so that a kernel can
// round its lists up to whole vectors.
struct State {
  double* v;
  double* rt;
  std::uint32_t* partial;  // the neurons leaving their refractory period in the next step
  std::size_t n_partial;
  double* scratch;
};
inline constexpr std::size_t kScratchPad = 8;

// One step of n neurons with input currents J: writes the spiking neurons (ascending) to
// `active` and their outputs to `value` (capacity n) and returns how many.
using Kernel = std::size_t (*)(const Constants& c, State& s, const double* J, std::size_t n,
                               std::uint32_t* active, double* value);

struct Named {
  const char* name;
  Kernel kernel;
  // The kernel's log1p and expm1 one value at a time, with the bits of its vector ones: the
  // group computes its whole-step factor expm1(-dt / tau_rc) with this expm1, and a test
  // transcribes Nengo's formula with both.
  double (*log1p)(double);
  double (*expm1)(double);
};

// The kernels this CPU can run, fastest first; Lif::make_group uses the first.
const std::vector<Named>& available();

// n neurons of `type` stepped by `kernel`, with the voltages and refractory times in `initial`
// (valid for n neurons), else voltages U(0, 1) drawn from rng and none refractory.
std::unique_ptr<NeuronGroup> make_lif_group(const Lif& type, std::size_t n, double dt, Rng& rng,
                                            const Named& kernel, const NeuronState& initial = {});

// The per-instruction-set kernels (defined on x86-64 only).
std::size_t step_avx2(const Constants& c, State& s, const double* J, std::size_t n,
                      std::uint32_t* active, double* value);
std::size_t step_avx512(const Constants& c, State& s, const double* J, std::size_t n,
                        std::uint32_t* active, double* value);

}  // namespace nefsim::lif_kernels
