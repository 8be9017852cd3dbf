#pragma once
// The LIF step of lif_kernels.hpp written once over an instruction set `Isa`, which supplies
//   width                                      its vector length in doubles;
//   pass(c, v, rt, J, n, active, partial, np)  step 2 over all n neurons: returns the count
//                                              listed in `active`, appends to `partial` at np;
//   log1p(x, m), expm1(x, m)                   in place on x[0, m) rounded up to whole vectors.
// Each kernel file includes this with its own Isa and its own compiler flags, so the template
// holds only plain loops and no call into a shared inline function (the linker could pick
// another file's copy, compiled for another instruction set).

#include <cstddef>
#include <cstdint>

#include "lif_kernels.hpp"

namespace nefsim::lif_kernels {

// Step 2 one neuron at a time over [begin, n), appending to the lists at k and np: the portable
// pass, and the vector passes' last n % width. Branch-free: the index is always stored and a
// count advances only when the neuron is listed. (A template over Isa only so that each
// kernel file gets its own copy.)
template <class Isa>
std::size_t pass_one_by_one(const Constants& c, double* v, double* rt, const double* J,
                            std::size_t begin, std::size_t n, std::uint32_t* active, std::size_t k,
                            std::uint32_t* partial, std::size_t& np) {
  for (std::size_t i = begin; i < n; ++i) {
    const double r = rt[i] - c.dt;
    rt[i] = r;
    const double vn = v[i] - (J[i] - v[i]) * (r <= 0 ? c.decay : -0.0);
    v[i] = vn < c.v_min ? c.v_min : vn;  // std::max(vn, v_min), which keeps a NaN
    active[k] = static_cast<std::uint32_t>(i);
    k += vn > 1;
    const double next = r - c.dt;
    partial[np] = static_cast<std::uint32_t>(i);
    np += (next > 0) & (next < c.dt);
  }
  return k;
}

template <class Isa>
std::size_t lif_step(const Constants& c, State& s, const double* J, std::size_t n,
                     std::uint32_t* active, double* value) {
  double* const v = s.v;
  double* const rt = s.rt;
  std::uint32_t* const partial = s.partial;
  double* const x = s.scratch;
  const double dt = c.dt, v_min = c.v_min;

  // Pads x[m, m rounded up to whole vectors) with 0 (log1p(0) = expm1(0) = 0), so the
  // vector functions never read an unset value; scratch has room for it (kScratchPad).
  const auto pad = [x](std::size_t m) {
    for (std::size_t f = m; f % Isa::width != 0; ++f) x[f] = 0;
  };

  // 1. Partial steps: rt[i] - dt is this step's clock r, in (0, dt), so clip(dt - r, 0, dt)
  //    is a no-op.
  const std::size_t m = s.n_partial;
  for (std::size_t f = 0; f < m; ++f) x[f] = -(dt - (rt[partial[f]] - dt)) / c.tau_rc;
  pad(m);
  Isa::expm1(x, m);
  for (std::size_t f = 0; f < m; ++f) {
    const std::uint32_t i = partial[f];
    const double vn = v[i] - (J[i] - v[i]) * x[f];
    v[i] = vn < v_min ? v_min : vn;  // std::max(vn, v_min), which keeps a NaN
  }

  // 2. Every neuron.
  std::size_t n_partial = 0;
  const std::size_t k = Isa::pass(c, v, rt, J, n, active, partial, n_partial);

  // 3. Spikes.
  for (std::size_t f = 0; f < k; ++f) {
    const std::uint32_t i = active[f];
    x[f] = -(v[i] - 1) / (J[i] - 1);
  }
  pad(k);
  Isa::log1p(x, k);
  for (std::size_t f = 0; f < k; ++f) {
    const std::uint32_t i = active[f];
    const double clock = c.tau_ref + (dt + c.tau_rc * x[f]);
    v[i] = 0;
    rt[i] = clock;
    value[f] = c.spike;
    // Not listed by the pass (it was not refractory), so the lists stay within n.
    const double next = clock - dt;
    partial[n_partial] = i;
    n_partial += (next > 0) & (next < dt);
  }
  s.n_partial = n_partial;
  return k;
}

}  // namespace nefsim::lif_kernels
