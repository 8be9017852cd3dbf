#include "loihi_rates.hpp"

#include <cmath>

#include "discretize.hpp"

namespace nefsim::loihi {

double ChipNeuron::rate(double J) const {
  if (kind == CompartmentKind::integrate_and_fire) {
    // v grows by dt J per step and spikes once v > 1, resetting to 0.
    if (!(J > 0)) return 0.0;
    return 1.0 / (dt * (std::floor(1.0 / (dt * J)) + 1.0));
  }
  // From v = 0, v_k = J (1 - retention^k); the spike is the first k with v_k > 1.
  if (!(J > 1)) return 0.0;
  const double k = std::floor(std::log1p(-1.0 / J) * inv_log_retention) + 1.0;
  return 1.0 / (dt * (held_steps + k));
}

ChipNeuron chip_lif(double tau_rc, double tau_ref, double dt, const std::string& what) {
  ChipNeuron n;
  n.kind = CompartmentKind::lif;
  n.retention = (4096.0 - voltage_decay(tau_rc, dt, what)) / 4096.0;
  n.held_steps = refract_delay(tau_ref, dt, what) - 1;
  n.inv_log_retention = 1.0 / std::log(n.retention);
  n.dt = dt;
  return n;
}

ChipNeuron chip_integrate_and_fire(double dt) {
  ChipNeuron n;
  n.kind = CompartmentKind::integrate_and_fire;
  n.dt = dt;
  return n;
}

}  // namespace nefsim::loihi
