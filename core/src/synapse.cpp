#include "nefsim/core/synapse.hpp"

#include <charconv>
#include <cmath>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"

namespace nefsim {
namespace {

Synapse checked(Synapse::Kind kind, double tau) {
  if (!(tau > 0))
    throw ValidationError(
        "synapse", "tau",
        "must be > 0 (got " + format_number(tau) + "); use no synapse for a direct connection");
  if (!std::isfinite(tau))
    throw ValidationError("synapse", "tau", "must be finite (got " + format_number(tau) + ")");
  return {kind, tau};
}

}  // namespace

Synapse Synapse::lowpass(double tau) { return checked(Kind::lowpass, tau); }
Synapse Synapse::alpha(double tau) { return checked(Kind::alpha, tau); }

std::string Synapse::describe() const {
  switch (kind) {
    case Kind::lowpass: return "Lowpass(" + format_number(tau) + ")";
    case Kind::alpha: return "Alpha(" + format_number(tau) + ")";
    case Kind::none: break;
  }
  return "none";
}

DiscreteFilter discretize(const Synapse& synapse, double dt) {
  if (!(std::isfinite(dt) && dt > 0))
    throw ValidationError("simulator", "dt", "must be > 0 (got " + format_number(dt) + ")");
  if (synapse.is_none()) return {};
  const double r = dt / synapse.tau;
  const double a = std::exp(-r);
  const double one_minus_a = -std::expm1(-r);  // 1 - a without cancellation for small dt/tau
  if (synapse.kind == Synapse::Kind::lowpass) return {1, a, 0, one_minus_a, 0};
  // Alpha: b0 = 1 - a - r a and b1 = a (r - 1 + a), from the ZOH step response
  // 1 - (1 + t/tau) exp(-t/tau) sampled at t = (k + 1) dt.
  return {2, 2 * a, -a * a, one_minus_a - r * a, a * (r - one_minus_a)};
}

FilterState::FilterState(const DiscreteFilter& filter, std::size_t n) : f_(filter), y1_(n, 0.0) {
  // The first-order loop assumes a2 = b1 = 0; any other first-order filter runs as second order.
  if (f_.order == 1 && (f_.a2 != 0 || f_.b1 != 0)) f_.order = 2;
  if (f_.order >= 2) {
    y2_.assign(n, 0.0);
    x1_.assign(n, 0.0);
  }
}

void FilterState::step(const double* x, double* y) {
  const std::size_t n = y1_.size();
  const DiscreteFilter f = f_;
  // Each element is read before it is written, so x and y may be the same array.
  switch (f.order) {
    case 0:
      for (std::size_t i = 0; i < n; ++i) y[i] = x[i];
      break;
    case 1:
      for (std::size_t i = 0; i < n; ++i) y[i] = y1_[i] = f.a1 * y1_[i] + f.b0 * x[i];
      break;
    default:
      for (std::size_t i = 0; i < n; ++i) {
        const double xi = x[i];
        const double yi = f.a1 * y1_[i] + f.a2 * y2_[i] + f.b0 * xi + f.b1 * x1_[i];
        y2_[i] = y1_[i];
        y1_[i] = yi;
        x1_[i] = xi;
        y[i] = yi;
      }
  }
}

}  // namespace nefsim
