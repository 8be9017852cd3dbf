#include "nefsim/core/izhikevich.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "neuron_support.hpp"

namespace nefsim {
namespace {

using namespace neuron_support;

constexpr const char* kType = "izhikevich";

// Nengo's Izhikevich.step for one neuron, written as Nengo's numpy expressions evaluate (the
// same bits); returns whether it spiked.
inline bool izhikevich_step(const Izhikevich& t, double dt, double J, double& v, double& u) {
  J = J < -30.0 ? -30.0 : J;  // np.maximum(-30, J), which keeps a NaN
  const double dV = (0.04 * (v * v) + 5 * v + 140 - u + J) * 1000;
  v += dV * dt;
  const bool spiked = v >= 30;
  if (spiked) v = t.reset_voltage();
  const double dU = (t.tau_recovery() * (t.coupling() * v - u)) * 1000;
  u += dU * dt;
  if (spiked) u += t.reset_recovery();
  return spiked;
}

// Nengo's settled_firingrate(step, J, zero state, dt=0.001, settle_time=0.001, sim_time=1.0).
double settled_rate(const Izhikevich& t, double J) {
  constexpr double dt = 0.001;
  constexpr int settle_steps = 1, sim_steps = 1000;  // int(0.001 / 0.001), int(1.0 / 0.001)
  double v = 0, u = 0, total = 0;
  for (int s = 0; s < settle_steps; ++s) izhikevich_step(t, dt, J, v, u);
  for (int s = 0; s < sim_steps; ++s)
    if (izhikevich_step(t, dt, J, v, u)) total += 1 / dt;  // Nengo's output, (v >= 30) / dt
  return total / static_cast<double>(sim_steps);
}

// np.linspace(start, stop, num) for num >= 2, as numpy 1.24 computes it.
std::vector<double> linspace(double start, double stop, int num) {
  const int div = num - 1;
  const double delta = stop - start, step = delta / div;
  std::vector<double> y(static_cast<std::size_t>(num));
  for (int i = 0; i < num; ++i)
    y[static_cast<std::size_t>(i)] =
        (step == 0 ? static_cast<double>(i) / div * delta : static_cast<double>(i) * step) + start;
  y.back() = stop;
  return y;
}

// numpy's binary_search_with_guess (numpy/core/src/multiarray/compiled_base.c), which np.interp
// uses; its answer depends on the guess only where xp is not sorted.
std::ptrdiff_t binary_search_with_guess(double key, const std::vector<double>& arr,
                                        std::ptrdiff_t guess) {
  constexpr std::ptrdiff_t likely_in_cache = 8;
  const auto len = static_cast<std::ptrdiff_t>(arr.size());
  std::ptrdiff_t imin = 0, imax = len;
  if (key > arr[len - 1]) return len;
  if (key < arr[0]) return -1;
  if (len <= 4) {
    std::ptrdiff_t i = 1;
    while (i < len && key >= arr[i]) ++i;
    return i - 1;
  }
  guess = std::clamp(guess, std::ptrdiff_t{1}, len - 3);
  if (key < arr[guess]) {
    if (key < arr[guess - 1]) {
      imax = guess - 1;
      if (guess > likely_in_cache && key >= arr[guess - likely_in_cache])
        imin = guess - likely_in_cache;
    } else {
      return guess - 1;
    }
  } else {
    if (key < arr[guess + 1]) return guess;
    if (key < arr[guess + 2]) return guess + 1;
    imin = guess + 2;
    if (guess < len - likely_in_cache - 1 && key < arr[guess + likely_in_cache])
      imax = guess + likely_in_cache;
  }
  while (imin < imax) {
    const std::ptrdiff_t imid = imin + ((imax - imin) >> 1);
    if (key >= arr[imid]) imin = imid + 1;
    else imax = imid;
  }
  return imin - 1;
}

// np.interp(x, xp, fp) for the x in order (its guess carries from one to the next), with
// numpy's left and right values and its choices at the grid points.
Eigen::VectorXd interp(const Eigen::VectorXd& x, const std::vector<double>& xp,
                       const std::vector<double>& fp) {
  const auto len = static_cast<std::ptrdiff_t>(xp.size());
  Eigen::VectorXd out(x.size());
  std::ptrdiff_t j = 0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double xv = x[i];
    if (std::isnan(xv)) {
      out[i] = xv;
      continue;
    }
    j = binary_search_with_guess(xv, xp, j);
    if (j == -1) {
      out[i] = fp.front();
    } else if (j == len) {
      out[i] = fp.back();
    } else if (j == len - 1 || xp[j] == xv) {
      out[i] = fp[j];
    } else {
      const double slope = (fp[j + 1] - fp[j]) / (xp[j + 1] - xp[j]);
      double r = slope * (xv - xp[j]) + fp[j];
      if (std::isnan(r)) {
        r = slope * (xv - xp[j + 1]) + fp[j + 1];
        if (std::isnan(r) && fp[j] == fp[j + 1]) r = fp[j];
      }
      out[i] = r;
    }
  }
  return out;
}

class IzhikevichGroup final : public NeuronGroup {
 public:
  IzhikevichGroup(const Izhikevich& type, std::size_t n, double dt, Rng& rng,
                  const NeuronState& initial)
      : type_(type),
        dt_(dt),
        spike_(1 / dt),
        v_(initial_or(initial, "voltage", n, [&] { return rng.uniform(); })),
        u_(initial_or(initial, "recovery", n, [] { return 0.0; })) {}

  std::size_t step(const double* J, std::uint32_t* active, double* value) override {
    return compact_outputs(v_.size(), active, value, [&](std::size_t i) {
      return izhikevich_step(type_, dt_, J[i], v_[i], u_[i]) ? spike_ : 0.0;
    });
  }
  const double* voltage() const override { return v_.data(); }
  std::size_t size() const override { return v_.size(); }

 private:
  Izhikevich type_;
  double dt_, spike_;
  std::vector<double> v_, u_;
};

}  // namespace

Izhikevich::Izhikevich(double tau_recovery, double coupling, double reset_voltage,
                       double reset_recovery)
    : tau_recovery_(tau_recovery),
      coupling_(coupling),
      reset_voltage_(reset_voltage),
      reset_recovery_(reset_recovery) {
  require(std::isfinite(tau_recovery) && tau_recovery > 0, kType, "tau_recovery", "> 0",
          tau_recovery);
  require(std::isfinite(coupling) && coupling >= 0, kType, "coupling", ">= 0", coupling);
  require(std::isfinite(reset_voltage), kType, "reset_voltage", "finite", reset_voltage);
  require(std::isfinite(reset_recovery), kType, "reset_recovery", "finite", reset_recovery);
}

std::map<std::string, double> Izhikevich::params() const {
  return {{"tau_recovery", tau_recovery_},
          {"coupling", coupling_},
          {"reset_voltage", reset_voltage_},
          {"reset_recovery", reset_recovery_}};
}

double Izhikevich::rate(double J) const { return settled_rate(*this, J); }

// Nengo's NeuronType.gain_bias with the rates above: the grid J = linspace(-Jr, Jr, 101),
// Jr = 10, 20, ... (up to 10 times) until some rate is <= 0 (the threshold, the last such J of
// the first grid that has one) and some reaches the largest max rate (the top, the first such J);
// then the rates on linspace(threshold, top, 101), and each neuron's top current interpolated
// on them.
void Izhikevich::gain_bias(const Eigen::VectorXd& max_rates, const Eigen::VectorXd& intercepts,
                           Eigen::VectorXd& gain, Eigen::VectorXd& bias) const {
  check_sizes(max_rates, intercepts);
  for (Eigen::Index i = 0; i < max_rates.size(); ++i) check_tuning(i, max_rates[i], intercepts[i]);
  gain.resize(max_rates.size());
  bias.resize(max_rates.size());
  if (max_rates.size() == 0) return;
  constexpr int steps = 101;
  const double max_rate = max_rates.maxCoeff();
  bool have_threshold = false, have_max = false;
  double j_threshold = 0, j_max = 0, jr = 10;
  for (int attempt = 0; attempt < 10 && !(have_threshold && have_max); ++attempt, jr *= 2) {
    const std::vector<double> J = linspace(-jr, jr, steps);
    std::vector<double> r(J.size());
    for (std::size_t k = 0; k < J.size(); ++k) r[k] = rate(J[k]);
    if (!have_threshold)
      for (std::size_t k = J.size(); k-- > 0;)
        if (r[k] <= 0) {
          j_threshold = J[k];
          have_threshold = true;
          break;
        }
    if (!have_max)
      for (std::size_t k = 0; k < J.size(); ++k)
        if (r[k] >= max_rate) {
          j_max = J[k];
          have_max = true;
          break;
        }
  }
  if (!have_threshold)
    throw ValidationError("neuron", "intercepts", "could not find the firing threshold");
  if (!have_max)
    throw ValidationError("neuron", "max_rates",
                          "could not find the current for the max rate " + format_number(max_rate) +
                              " Hz (up to J = " + format_number(jr / 2) + ")");
  const std::vector<double> J = linspace(j_threshold, j_max, steps);
  std::vector<double> r(J.size());
  for (std::size_t k = 0; k < J.size(); ++k) r[k] = rate(J[k]);
  const Eigen::VectorXd j_tops = interp(max_rates, r, J);
  for (Eigen::Index i = 0; i < max_rates.size(); ++i) {
    gain[i] = (j_threshold - j_tops[i]) / (intercepts[i] - 1);
    bias[i] = j_tops[i] - gain[i];
    check_gain(i, gain[i], bias[i], max_rates[i], intercepts[i]);
  }
}

// Nengo's NeuronType.max_rates_intercepts: the max rate at x = 1, and the intercept the grid
// point of linspace(-1, 1, 101) before the first that fires (-1 when none does, or the first).
void Izhikevich::max_rates_intercepts(const Eigen::VectorXd& gain, const Eigen::VectorXd& bias,
                                      Eigen::VectorXd& max_rates,
                                      Eigen::VectorXd& intercepts) const {
  const std::vector<double> x = linspace(-1, 1, 101);
  max_rates.resize(gain.size());
  intercepts.resize(gain.size());
  for (Eigen::Index i = 0; i < gain.size(); ++i) {
    max_rates[i] = rate(gain[i] * 1.0 + bias[i]);
    std::size_t first = 0;  // np.argmax(rates > 0): 0 when none fires
    for (std::size_t k = 0; k < x.size(); ++k)
      if (rate(gain[i] * x[k] + bias[i]) > 0) {
        first = k;
        break;
      }
    intercepts[i] = x[first == 0 ? 0 : first - 1];
  }
}

double Izhikevich::threshold_current() const {
  // Below -30 every current is -30 (the clip), which does not fire.
  double lo = -30.0, hi = 1.0;
  while (!(rate(hi) > 0)) {
    lo = hi;
    hi *= 2;
    if (!std::isfinite(hi)) return hi;  // never fires
  }
  while (true) {
    const double mid = lo + (hi - lo) / 2;
    if (mid <= lo || mid >= hi) return lo;
    (rate(mid) > 0 ? hi : lo) = mid;
  }
}

std::unique_ptr<NeuronGroup> Izhikevich::new_group(std::size_t n, double dt, Rng& rng,
                                                   const NeuronState& initial) const {
  return std::make_unique<IzhikevichGroup>(*this, n, dt, rng, initial);
}

}  // namespace nefsim
