#include "nefsim/core/processes.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"
#include "nefsim/core/memory.hpp"
#include "nefsim/core/rng.hpp"

namespace nefsim {
namespace {

void require_finite(const char* object, const char* attr, double x) {
  if (!std::isfinite(x))
    throw ValidationError(object, attr, "must be finite (got " + format_number(x) + ")");
}

void require_positive(const char* object, const char* attr, double x) {
  if (!(std::isfinite(x) && x > 0))
    throw ValidationError(object, attr, "must be finite and > 0 (got " + format_number(x) + ")");
}

void require_size(const char* object, std::size_t n) {
  if (n == 0) throw ValidationError(object, "size", "must be at least 1 (got 0)");
}

/// Every value of one size (`what` names them in the error) and finite.
std::size_t common_size(const char* object, const char* attr, const std::vector<double>& keys,
                        const std::vector<Eigen::VectorXd>& values, const char* key_name) {
  if (values.empty()) throw ValidationError(object, attr, "must not be empty");
  const auto size = values.front().size();
  if (size == 0) throw ValidationError(object, attr, "values must not be empty");
  for (std::size_t i = 0; i < values.size(); ++i) {
    const std::string which = keys.empty() ? "input " + std::to_string(i)
                                           : std::string(key_name) + " " + format_number(keys[i]);
    if (values[i].size() != size)
      throw ValidationError(object, attr,
                            which + " has " + std::to_string(values[i].size()) +
                                " values instead of " + std::to_string(size));
    for (const double v : values[i])
      if (!std::isfinite(v))
        throw ValidationError(object, attr,
                              which + ": values must be finite (got " + format_number(v) + ")");
  }
  return static_cast<std::size_t>(size);
}

// What the processes share: no input, an output that is a function of the step alone (so no
// state for a probe to wait on), and the step (and seed) that for_run gives the copy a run
// uses. Derived::prepare() computes what depends on them; Derived::compute(t, out) the output.
template <class Derived>
class Process : public NodeModel {
 public:
  explicit Process(std::optional<std::uint64_t> seed = {}) : own_seed_(seed) {}
  std::size_t size_in() const final { return 0; }
  bool direct_feedthrough() const final { return false; }
  bool stateful() const final { return false; }
  std::unique_ptr<NodeModel> clone() const final {
    return std::make_unique<Derived>(static_cast<const Derived&>(*this));
  }
  std::unique_ptr<NodeModel> for_run(std::uint64_t seed, double dt) const final {
    auto copy = std::make_unique<Derived>(static_cast<const Derived&>(*this));
    copy->dt_ = dt;
    copy->seed_ = own_seed_.value_or(seed);
    copy->prepare();
    return copy;
  }
  void output(double t, std::span<const double>, std::span<double> out) final {
    // Only the builder's copy knows its step; this is a bug in whatever ran the model directly.
    if (!(dt_ > 0)) throw InternalError(describe() + " run without NodeModel::for_run");
    static_cast<Derived&>(*this).compute(t, out);
  }

 protected:
  void prepare() {}
  /// The step of time t, as Nengo counts them (t = step * dt).
  double step_of(double t) const { return std::round(t / dt_); }
  std::string seed_text() const {
    return own_seed_ ? ", seed=" + std::to_string(*own_seed_) : std::string();
  }
  double dt_ = 0.0;
  std::uint64_t seed_ = 0;

 private:
  std::optional<std::uint64_t> own_seed_;
};

class WhiteNoise final : public Process<WhiteNoise> {
 public:
  WhiteNoise(std::size_t size, double mean, double stddev, bool scale,
             std::optional<std::uint64_t> seed)
      : Process(seed), size_(size), mean_(mean), std_(stddev), scale_(scale) {}
  std::size_t size_out() const override { return size_; }
  std::string describe() const override {
    return "white_noise(size=" + std::to_string(size_) + ", mean=" + format_number(mean_) +
           ", std=" + format_number(std_) + ", scale=" + (scale_ ? "true" : "false") + seed_text() +
           ")";
  }
  void prepare() { alpha_ = scale_ ? 1.0 / std::sqrt(dt_) : 1.0; }
  // Each step's draws from a stream of their own, so that the output at t is the same however
  // often and in whatever order it is asked for.
  void compute(double t, std::span<double> out) const {
    Rng rng(derive_seed_at(seed_, static_cast<std::uint64_t>(std::max(0.0, step_of(t)))));
    rng.normals(out);
    for (double& v : out) v = alpha_ * (mean_ + std_ * v);
  }

 private:
  std::size_t size_;
  double mean_, std_;
  bool scale_;
  double alpha_ = 1.0;
};

class WhiteSignal final : public Process<WhiteSignal> {
 public:
  WhiteSignal(std::size_t size, double period, double high, double rms, std::optional<double> y0,
              std::optional<std::uint64_t> seed)
      : Process(seed), size_(size), period_(period), high_(high), rms_(rms), y0_(y0) {}
  std::size_t size_out() const override { return size_; }
  std::string describe() const override {
    std::string s = "white_signal(size=" + std::to_string(size_) +
                    ", period=" + format_number(period_) + ", high=" + format_number(high_) +
                    ", rms=" + format_number(rms_);
    if (y0_) s += ", y0=" + format_number(*y0_);
    return s + seed_text() + ")";
  }

  // Nengo's make_step: N + 1 complex coefficients at frequencies k / (2 N dt), zero at k = 0
  // and above `high`, real at k = N, rescaled so that the kept ones carry all the power, then
  // the inverse real FFT of length 2 N, summed directly over the kept coefficients.
  void prepare() {
    const double nyquist = 0.5 / dt_;
    if (high_ > nyquist)
      throw ValidationError("white_signal", "high",
                            "must not exceed the Nyquist frequency 0.5 / dt = " +
                                format_number(nyquist) + " (got " + format_number(high_) + ")");
    const double half = std::ceil(period_ / dt_ / 2.0);
    require_memory(16.0 * half * static_cast<double>(size_ + 2),
                   "white_signal: one period of " + format_number(2 * half) + " steps");
    const auto n = static_cast<std::size_t>(half);
    const std::size_t length = 2 * n;
    // numpy's rfftfreq: k * (1 / (L dt)); the kept ones, k = 1 .. kept, are those <= high.
    const double df = 1.0 / (static_cast<double>(length) * dt_);
    std::size_t kept = 0;
    while (kept < n && static_cast<double>(kept + 1) * df <= high_) ++kept;
    // The direct sum costs a step of the period per kept coefficient and signal: beyond about
    // a minute's work it is refused rather than left to run.
    const double cost = static_cast<double>(kept) * static_cast<double>(length * size_);
    if (cost > 1e11)
      throw ValidationError("white_signal", "period",
                            "one period of " + std::to_string(length) + " steps with " +
                                std::to_string(kept) + " frequencies up to high takes " +
                                format_number(cost) +
                                " operations to compute (more than 1e11); shorten the period, "
                                "lower high or use a larger dt");
    // Nengo counts the zeroed coefficients over n (of n + 1, the first of which it keeps).
    const double correction = std::sqrt(static_cast<double>(kept) / static_cast<double>(n));
    const double sigma = rms_ * std::sqrt(0.5), gain = std::sqrt(2.0 * static_cast<double>(n));
    std::vector<double> cos_table(length), sin_table(length);
    for (std::size_t j = 0; j < length; ++j) {
      const double angle =
          2 * std::numbers::pi * static_cast<double>(j) / static_cast<double>(length);
      cos_table[j] = std::cos(angle);
      sin_table[j] = std::sin(angle);
    }
    samples_.assign(length * size_, 0.0);
    Rng rng(derive_seed(seed_, "white_signal"));
    std::vector<double> x(length);
    for (std::size_t d = 0; d < size_; ++d) {
      std::fill(x.begin(), x.end(), 0.0);
      for (std::size_t k = 1; k <= kept; ++k) {
        const double re = rng.normal() * sigma * gain / correction;
        const double im = k == n ? 0.0 : rng.normal() * sigma * gain / correction;
        // irfft: x_m = (1/L) (c_0 + 2 sum_{0<k<n} Re(c_k e^{2 pi i k m / L}) + Re(c_n) (-1)^m)
        const double weight = (k == n ? 1.0 : 2.0) / static_cast<double>(length);
        for (std::size_t m = 0, j = 0; m < length; ++m, j = (j + k) % length)
          x[m] += weight * (re * cos_table[j] - im * sin_table[j]);
      }
      // y0: Nengo's roll(x, 1 - argmin |y0 - x|), so that step 1 (t = dt) reads the sample
      // nearest y0.
      std::size_t shift = 0;
      if (y0_) {
        std::size_t nearest = 0;
        for (std::size_t m = 1; m < length; ++m)
          if (std::abs(*y0_ - x[m]) < std::abs(*y0_ - x[nearest])) nearest = m;
        shift = (nearest + length - 1) % length;
      }
      for (std::size_t m = 0; m < length; ++m) samples_[m * size_ + d] = x[(m + shift) % length];
    }
  }
  void compute(double t, std::span<double> out) const {
    const std::size_t length = samples_.size() / size_;
    const auto i = static_cast<std::size_t>(std::max(0.0, step_of(t))) % length;
    std::copy_n(samples_.begin() + static_cast<std::ptrdiff_t>(i * size_), size_, out.begin());
  }

 private:
  std::size_t size_;
  double period_, high_, rms_;
  std::optional<double> y0_;
  std::vector<double> samples_;  // one period, step-major: samples_[step * size + d]
};

class Piecewise final : public Process<Piecewise> {
 public:
  Piecewise(std::vector<double> times, std::vector<Eigen::VectorXd> values,
            Interpolation interpolation)
      : times_(std::move(times)), values_(std::move(values)), interpolation_(interpolation) {}
  std::size_t size_out() const override { return static_cast<std::size_t>(values_[0].size()); }
  std::string describe() const override {
    return "piecewise(" + std::to_string(times_.size()) + " times from " +
           format_number(times_.front()) + " to " + format_number(times_.back()) +
           ", interpolation=" + (interpolation_ == Interpolation::zero ? "zero" : "linear") + ")";
  }
  void compute(double t, std::span<double> out) const {
    const auto set = [&](const Eigen::VectorXd& v) {
      std::copy(v.data(), v.data() + v.size(), out.begin());
    };
    const std::size_t n = times_.size();
    if (interpolation_ == Interpolation::zero) {
      // Nengo: searchsorted(tp, t + dt / 2) - 1, half a step early so that a value given at a
      // step's time is there at that step.
      const auto i = static_cast<std::size_t>(
          std::lower_bound(times_.begin(), times_.end(), t + 0.5 * dt_) - times_.begin());
      if (i == 0) std::fill(out.begin(), out.end(), 0.0);
      else set(values_[i - 1]);
      return;
    }
    // scipy's interp1d(kind="linear", bounds_error=False, fill_value=0), as Nengo uses it.
    if (t < times_.front() || t > times_.back()) {
      std::fill(out.begin(), out.end(), 0.0);
      return;
    }
    const auto hi = std::clamp<std::size_t>(
        static_cast<std::size_t>(std::lower_bound(times_.begin(), times_.end(), t) -
                                 times_.begin()),
        1, n - 1);
    const std::size_t lo = hi - 1;
    const double dx = t - times_[lo], width = times_[hi] - times_[lo];
    for (std::size_t d = 0; d < out.size(); ++d) {
      const auto k = static_cast<Eigen::Index>(d);
      out[d] = (values_[hi][k] - values_[lo][k]) / width * dx + values_[lo][k];
    }
  }

 private:
  std::vector<double> times_;  // increasing
  std::vector<Eigen::VectorXd> values_;
  Interpolation interpolation_;
};

class PresentInput final : public Process<PresentInput> {
 public:
  PresentInput(std::vector<Eigen::VectorXd> inputs, double presentation_time)
      : inputs_(std::move(inputs)), presentation_time_(presentation_time) {}
  std::size_t size_out() const override { return static_cast<std::size_t>(inputs_[0].size()); }
  std::string describe() const override {
    return "present_input(" + std::to_string(inputs_.size()) +
           " inputs, presentation_time=" + format_number(presentation_time_) + ")";
  }
  void compute(double t, std::span<double> out) const {
    // Nengo: int((t - dt) / presentation_time + 1e-7), the step starting at t - dt.
    const double i = std::floor((t - dt_) / presentation_time_ + 1e-7);
    const auto k = static_cast<std::size_t>(std::max(0.0, i)) % inputs_.size();
    std::copy(inputs_[k].data(), inputs_[k].data() + inputs_[k].size(), out.begin());
  }

 private:
  std::vector<Eigen::VectorXd> inputs_;
  double presentation_time_;
};

}  // namespace

NodeModelPtr white_noise_node(std::size_t size, double mean, double stddev, bool scale,
                              std::optional<std::uint64_t> seed) {
  require_size("white_noise", size);
  require_finite("white_noise", "mean", mean);
  require_positive("white_noise", "std", stddev);
  return std::make_shared<WhiteNoise>(size, mean, stddev, scale, seed);
}

NodeModelPtr white_signal_node(std::size_t size, double period, double high, double rms,
                               std::optional<double> y0, std::optional<std::uint64_t> seed) {
  require_size("white_signal", size);
  require_positive("white_signal", "period", period);
  require_positive("white_signal", "high", high);
  require_positive("white_signal", "rms", rms);
  if (y0) require_finite("white_signal", "y0", *y0);
  if (high < 1.0 / period)
    throw ValidationError("white_signal", "high",
                          "must be >= 1 / period = " + format_number(1.0 / period) +
                              " for a nonzero signal (got " + format_number(high) + ")");
  return std::make_shared<WhiteSignal>(size, period, high, rms, y0, seed);
}

NodeModelPtr piecewise_node(std::vector<std::pair<double, Eigen::VectorXd>> data,
                            Interpolation interpolation) {
  std::sort(data.begin(), data.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<double> times;
  std::vector<Eigen::VectorXd> values;
  for (auto& [time, value] : data) {
    require_finite("piecewise", "data", time);
    if (!times.empty() && time == times.back())
      throw ValidationError("piecewise", "data",
                            "time " + format_number(time) + " is given more than once");
    times.push_back(time);
    values.push_back(std::move(value));
  }
  common_size("piecewise", "data", times, values, "time");
  if (interpolation == Interpolation::linear && times.size() < 2)
    throw ValidationError("piecewise", "data",
                          "linear interpolation needs at least two times (got 1)");
  return std::make_shared<Piecewise>(std::move(times), std::move(values), interpolation);
}

NodeModelPtr present_input_node(std::vector<Eigen::VectorXd> inputs, double presentation_time) {
  common_size("present_input", "inputs", {}, inputs, "");
  require_positive("present_input", "presentation_time", presentation_time);
  return std::make_shared<PresentInput>(std::move(inputs), presentation_time);
}

}  // namespace nefsim
