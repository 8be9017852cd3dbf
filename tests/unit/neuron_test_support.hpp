#pragma once
// Shared by the neuron-type tests (test_neuron_types.cpp, test_adaptive_lif.cpp): Nengo's
// LIF.step transcribed, stepping a NeuronGroup into plain vectors, and catching a
// ValidationError.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/neuron_types.hpp"

namespace nefsim::neuron_test {

// log1p and expm1, as a pair: a kernel's own (lif_kernels::Named), or the C library's, which
// Nengo's numpy calls.
struct Math {
  double (*log1p)(double);
  double (*expm1)(double);
};
inline const Math kLibm{[](double x) { return std::log1p(x); },
                        [](double x) { return std::expm1(x); }};

// Nengo's LIF.step (Nengo 3's, unchanged in 4.0.0), transcribed line by line over whole arrays,
// with the given log1p and expm1.
struct ReferenceLif {
  double dt, tau_rc, tau_ref, min_voltage, amplitude;
  Math math;
  std::vector<double> voltage, refractory_time;

  std::vector<std::uint32_t> step(const std::vector<double>& J) {
    std::vector<std::uint32_t> spikes;
    for (std::size_t i = 0; i < J.size(); ++i) {
      double& v = voltage[i];
      double& rt = refractory_time[i];
      rt -= dt;
      const double delta_t = std::clamp(dt - rt, 0.0, dt);
      v -= (J[i] - v) * math.expm1(-delta_t / tau_rc);
      const bool spiked = v > 1;
      double t_spike = 0;
      if (spiked) t_spike = dt + tau_rc * math.log1p(-(v - 1) / (J[i] - 1));
      if (v < min_voltage) v = min_voltage;
      if (spiked) {
        v = 0;
        rt = tau_ref + t_spike;
        spikes.push_back(static_cast<std::uint32_t>(i));
      }
    }
    return spikes;
  }
};

struct Outputs {
  std::vector<std::uint32_t> active;
  std::vector<double> value;
};

inline Outputs step(NeuronGroup& g, const std::vector<double>& J) {
  Outputs out{std::vector<std::uint32_t>(g.size()), std::vector<double>(g.size())};
  const std::size_t k = g.step(J.data(), out.active.data(), out.value.data());
  out.active.resize(k);
  out.value.resize(k);
  return out;
}

template <class F>
ValidationError validation_error(F f) {
  try {
    f();
  } catch (const ValidationError& e) {
    return e;
  }
  ADD_FAILURE() << "no ValidationError";
  return ValidationError("", "", "");
}

}  // namespace nefsim::neuron_test
