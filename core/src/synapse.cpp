#include "nefsim/core/synapse.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <utility>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/MatrixFunctions>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"

namespace nefsim {
namespace {

// Triangle(t) at a dt with more taps than this is refused rather than allocated.
constexpr double kMaxTaps = 1 << 20;

Synapse checked(Synapse::Kind kind, double tau, const char* attr) {
  if (!(tau >= 0))
    throw ValidationError("synapse", attr,
                          "must be >= 0 (got " + format_number(tau) +
                              "); 0 does not filter but still delays by one step, and no "
                              "synapse (none) connects directly");
  if (!std::isfinite(tau))
    throw ValidationError("synapse", attr, "must be finite (got " + format_number(tau) + ")");
  Synapse s;
  s.kind = kind;
  s.tau = tau + 0.0;  // -0 is 0
  return s;
}

std::string list(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + format_number(v[i]);
  return s + "]";
}

void check_coefficients(const std::vector<double>& v, const char* attr) {
  if (v.empty())
    throw ValidationError("synapse", attr,
                          std::string("must have at least one coefficient") +
                              (attr[0] == 'n' ? " (use [0] for a filter whose output is 0)" : ""));
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw ValidationError("synapse", attr,
                            "must be finite (got " + format_number(v[i]) + " at index " +
                                std::to_string(i) + " of " + list(v) + ")");
}

// The coefficients of prod_i (z - roots[i]), highest power first; real for roots that come
// in conjugate pairs, as a real matrix's eigenvalues do.
std::vector<double> poly(const Eigen::VectorXcd& roots) {
  std::vector<std::complex<double>> c{1.0};
  for (Eigen::Index i = 0; i < roots.size(); ++i) {
    c.emplace_back(0.0);
    for (std::size_t k = c.size() - 1; k > 0; --k) c[k] -= roots[i] * c[k - 1];
  }
  std::vector<double> r(c.size());
  for (std::size_t k = 0; k < c.size(); ++k) r[k] = c[k].real();
  return r;
}

// Nengo's LinearFilter: normalize(num, den) (den[0] = 1, numerator coefficients within 1e-14
// of 0 dropped from the front, as numpy's allclose decides), tf2ss's controllable canonical
// form, cont2discrete's zero-order hold (analog), and the stepper's choice: without direct
// feedthrough (D = 0, num shorter than den) the state is advanced before the output is read
// (NoD), which drops the discrete numerator's leading zero.
DiscreteFilter linear_filter(const Synapse& s, double dt) {
  const double d0 = s.den[0];
  std::vector<double> den(s.den.size());
  for (std::size_t i = 0; i < den.size(); ++i) den[i] = s.den[i] / d0;
  std::vector<double> num(s.num.size());
  for (std::size_t i = 0; i < num.size(); ++i) num[i] = s.num[i] / d0;
  std::size_t lead = 0;
  while (num.size() - lead > 1 && std::abs(num[lead]) <= 1e-14 + 1e-5 * std::abs(num[lead])) ++lead;
  num.erase(num.begin(), num.begin() + static_cast<std::ptrdiff_t>(lead));

  const std::size_t K = den.size(), n = K - 1;
  const bool strictly_proper = num.size() < K;
  std::vector<double> padded(K - num.size(), 0.0);
  padded.insert(padded.end(), num.begin(), num.end());
  const double D = padded[0];
  DiscreteFilter f;
  if (n == 0) {
    f.b = {D};
    return f;
  }

  std::vector<double> alpha, beta;  // the discrete denominator (alpha[0] = 1) and numerator
  if (!s.analog) {
    alpha = den;
    beta = padded;
  } else if (n == 1 && strictly_proper) {
    // c / (d0 s + d1) in closed form, from the unnormalised coefficients, so that
    // LinearFilter([1], [tau, 1]) is Lowpass(tau) bit for bit: e = exp(-r), r = dt d1 / d0,
    // y[k] = e y[k-1] + (c / d1) (1 - e) x[k]; an integrator (d1 = 0) adds c dt / d0.
    const double c = s.num.back(), d1 = s.den[1];
    const double r = dt * d1 / d0;
    alpha = {1.0, -std::exp(-r)};
    beta = {0.0, d1 == 0 ? c * dt / d0 : (c / d1) * -std::expm1(-r)};
  } else {
    // The controllable canonical form scaled by T = diag(w^(n-1), ..., w, 1), w a bound of
    // the poles' magnitudes: T^-1 A T, T^-1 B and C T, the same filter, with entries of one
    // magnitude (those of A alone span w^n, 2e7 for a third-order filter of milliseconds),
    // which the matrix exponential needs to be accurate in every entry.
    double w = 0;
    for (std::size_t k = 1; k < K; ++k)
      w = std::max(w, std::pow(std::abs(den[k]), 1.0 / static_cast<double>(k)));
    if (!(w > 0 && std::isfinite(w))) w = 1;
    const auto N = static_cast<Eigen::Index>(n);
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(N, N);
    Eigen::VectorXd C(N);
    double t = 1;  // w^j
    for (Eigen::Index j = 0; j < N; ++j) {
      const auto u = static_cast<std::size_t>(j) + 1;
      A(0, j) = -den[u] / t;
      if (j > 0) A(j, j - 1) = w;
      t *= w;
    }
    t = 1;
    for (Eigen::Index j = N - 1; j >= 0; --j) {
      const auto u = static_cast<std::size_t>(j) + 1;
      C(j) = (padded[u] - D * den[u]) * t;  // C T, T_jj = w^(n-1-j)
      t *= w;
    }
    // exp([[A, B], [0, 0]] dt) = [[Ad, Bd], [0, 1]], with B = T^-1 e_0 = e_0 / w^(n-1).
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(N + 1, N + 1);
    M.topLeftCorner(N, N) = A * dt;
    M(0, N) = dt / std::pow(w, static_cast<double>(n - 1));
    const Eigen::MatrixXd E = M.exp();
    const Eigen::MatrixXd Ad = E.topLeftCorner(N, N);
    Eigen::VectorXd v = E.topRightCorner(N, 1);
    // The discrete poles are exp(p dt) for the continuous poles p, the eigenvalues of A.
    const Eigen::VectorXcd poles = Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues();
    alpha = poly((poles * dt).array().exp().matrix());
    // The numerator from the impulse response h[0] = D, h[k] = C Ad^(k-1) Bd (Cayley-Hamilton):
    // beta_k = sum_{j <= k} alpha_j h[k - j].
    std::vector<double> h(K);
    h[0] = D;
    for (std::size_t k = 1; k < K; ++k) {
      h[k] = C.dot(v);
      v = Ad * v;
    }
    beta.assign(K, 0.0);
    for (std::size_t k = 0; k < K; ++k)
      for (std::size_t j = 0; j <= k; ++j) beta[k] += alpha[j] * h[k - j];
    if (strictly_proper) beta[0] = 0.0;
  }
  f.a.resize(n);
  for (std::size_t i = 0; i < n; ++i) f.a[i] = -alpha[i + 1];
  f.b.assign(beta.begin() + (strictly_proper ? 1 : 0), beta.end());
  for (const auto* v : {&f.a, &f.b})
    for (double x : *v)
      if (!std::isfinite(x))
        throw ValidationError(
            "synapse", "den",
            s.describe() + " at dt " + format_number(dt) + " has non-finite discrete coefficients");
  return f;
}

DiscreteFilter triangle(double t, double dt) {
  const double steps = std::nearbyint(t / dt);  // numpy's round: halves to even
  if (!(steps < kMaxTaps))
    throw ValidationError("synapse", "t",
                          "Triangle(" + format_number(t) + ") at dt " + format_number(dt) +
                              " would need " + format_number(steps + 1) + " taps; at most " +
                              format_number(kMaxTaps) + " are supported");
  const auto n_taps = static_cast<std::size_t>(steps) + 1;
  DiscreteFilter f;
  f.b.resize(n_taps);
  double sum = 0;
  for (std::size_t i = 0; i < n_taps; ++i) sum += static_cast<double>(n_taps - i);
  for (std::size_t i = 0; i < n_taps; ++i) f.b[i] = static_cast<double>(n_taps - i) / sum;
  return f;
}

}  // namespace

Synapse Synapse::lowpass(double tau) { return checked(Kind::lowpass, tau, "tau"); }
Synapse Synapse::alpha(double tau) { return checked(Kind::alpha, tau, "tau"); }
Synapse Synapse::triangle(double t) { return checked(Kind::triangle, t, "t"); }

Synapse Synapse::linear_filter(std::vector<double> num, std::vector<double> den, bool analog) {
  check_coefficients(den, "den");
  check_coefficients(num, "num");
  if (den[0] == 0)
    throw ValidationError(
        "synapse", "den",
        "its leading coefficient must be non-zero (got " + list(den) + "); drop the leading zeros");
  if (num.size() > den.size())
    throw ValidationError("synapse", "num",
                          "has " + std::to_string(num.size()) + " coefficients, more than den's " +
                              std::to_string(den.size()) + " (got " + list(num) + " / " +
                              list(den) + "): the filter must be proper, len(num) <= len(den)");
  Synapse s;
  s.kind = Kind::linear_filter;
  s.num = std::move(num);
  s.den = std::move(den);
  s.analog = analog;
  return s;
}

std::string Synapse::describe() const {
  switch (kind) {
    case Kind::lowpass: return "Lowpass(" + format_number(tau) + ")";
    case Kind::alpha: return "Alpha(" + format_number(tau) + ")";
    case Kind::triangle: return "Triangle(" + format_number(tau) + ")";
    case Kind::linear_filter:
      return "LinearFilter(" + list(num) + ", " + list(den) + (analog ? ")" : ", analog=False)");
    case Kind::none: break;
  }
  return "none";
}

std::size_t DiscreteFilter::order() const {
  return std::max(a.size(), b.empty() ? std::size_t{0} : b.size() - 1);
}

DiscreteFilter discretize(const Synapse& synapse, double dt) {
  if (!(std::isfinite(dt) && dt > 0))
    throw ValidationError("simulator", "dt", "must be > 0 (got " + format_number(dt) + ")");
  switch (synapse.kind) {
    case Synapse::Kind::none: return {};
    case Synapse::Kind::linear_filter: return linear_filter(synapse, dt);
    case Synapse::Kind::triangle: return triangle(synapse.tau, dt);
    case Synapse::Kind::lowpass:
    case Synapse::Kind::alpha: break;
  }
  if (synapse.tau == 0) return {};  // Nengo's normalize drops den's leading zeros: y = x
  const double r = dt / synapse.tau;
  const double a = std::exp(-r);
  const double one_minus_a = -std::expm1(-r);  // 1 - a without cancellation for small dt/tau
  if (synapse.kind == Synapse::Kind::lowpass) return {{a}, {one_minus_a}};
  // Alpha: b0 = 1 - a - r a and b1 = a (r - 1 + a), from the ZOH step response
  // 1 - (1 + t/tau) exp(-t/tau) sampled at t = (k + 1) dt.
  return {{2 * a, -a * a}, {one_minus_a - r * a, a * (r - one_minus_a)}};
}

FilterState::FilterState(const DiscreteFilter& filter, std::size_t n) : n_(n) {
  const std::size_t na = filter.a.size(), nb = filter.b.size();
  if (nb == 0) throw ValidationError("synapse", "b", "a discrete filter needs b[0]");
  const auto a = [&](std::size_t i) { return i < na ? filter.a[i] : 0.0; };
  const auto b = [&](std::size_t i) { return i < nb ? filter.b[i] : 0.0; };
  a1_ = a(0);
  a2_ = a(1);
  b0_ = b(0);
  b1_ = b(1);
  if (na == 0 && nb == 1) {
    mode_ = Mode::gain;
  } else if (na == 1 && nb == 1) {
    mode_ = Mode::first_order;
    y1_.assign(n, 0.0);
  } else if (na <= 2 && nb <= 2) {
    mode_ = Mode::second_order;
    y1_.assign(n, 0.0);
    y2_.assign(n, 0.0);
    x1_.assign(n, 0.0);
  } else {
    mode_ = Mode::general;
    f_ = filter;
    rows_ = filter.order();
    if (nb > 1) xs_.assign(rows_ * n, 0.0);
    if (na > 0) ys_.assign(rows_ * n, 0.0);
    acc_.assign(n, 0.0);
  }
}

void FilterState::step(const double* x, double* y) {
  const std::size_t n = n_;
  // Each element is read before it is written, so x and y may be the same array.
  switch (mode_) {
    case Mode::gain: {
      const double b0 = b0_;
      if (b0 == 1.0)
        for (std::size_t i = 0; i < n; ++i) y[i] = x[i];
      else
        for (std::size_t i = 0; i < n; ++i) y[i] = b0 * x[i];
      break;
    }
    case Mode::first_order: {
      const double a1 = a1_, b0 = b0_;
      for (std::size_t i = 0; i < n; ++i) y[i] = y1_[i] = a1 * y1_[i] + b0 * x[i];
      break;
    }
    case Mode::second_order: {
      const double a1 = a1_, a2 = a2_, b0 = b0_, b1 = b1_;
      for (std::size_t i = 0; i < n; ++i) {
        const double xi = x[i];
        const double yi = a1 * y1_[i] + a2 * y2_[i] + b0 * xi + b1 * x1_[i];
        y2_[i] = y1_[i];
        y1_[i] = yi;
        x1_[i] = xi;
        y[i] = yi;
      }
      break;
    }
    case Mode::general: {
      const std::size_t R = rows_, na = f_.a.size(), nb = f_.b.size();
      double* acc = acc_.data();
      const double b0 = f_.b[0];
      for (std::size_t i = 0; i < n; ++i) acc[i] = b0 * x[i];
      // Lag j (from 1) is ring row head_ + j - 1, wrapped.
      for (std::size_t j = 1; j < nb; ++j) {
        std::size_t r = head_ + j - 1;
        if (r >= R) r -= R;
        const double* row = xs_.data() + r * n;
        const double bj = f_.b[j];
        for (std::size_t i = 0; i < n; ++i) acc[i] += bj * row[i];
      }
      for (std::size_t j = 1; j <= na; ++j) {
        std::size_t r = head_ + j - 1;
        if (r >= R) r -= R;
        const double* row = ys_.data() + r * n;
        const double aj = f_.a[j - 1];
        for (std::size_t i = 0; i < n; ++i) acc[i] += aj * row[i];
      }
      // The oldest row, no longer needed, becomes lag 1.
      head_ = head_ == 0 ? R - 1 : head_ - 1;
      if (nb > 1) std::copy(x, x + n, xs_.data() + head_ * n);
      if (na > 0) std::copy(acc, acc + n, ys_.data() + head_ * n);
      std::copy(acc, acc + n, y);
      break;
    }
  }
}

}  // namespace nefsim
