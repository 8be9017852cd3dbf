#include "nefsim/core/distributions.hpp"

#include <charconv>
#include <cmath>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"

namespace nefsim {
namespace {

void require_finite(const char* object, const char* attr, double x) {
  if (!std::isfinite(x))
    throw ValidationError(object, attr, "must be finite (got " + format_number(x) + ")");
}

Eigen::Index idx(std::size_t n) { return static_cast<Eigen::Index>(n); }

}  // namespace

// All samplers draw in row-major order, as numpy fills an (n, d) array.

Uniform::Uniform(double low, double high) : low_(low), high_(high) {
  require_finite("Uniform", "low", low);
  require_finite("Uniform", "high", high);
  if (low > high)
    throw ValidationError(
        "Uniform", "high",
        "must be >= low (got low=" + format_number(low) + ", high=" + format_number(high) + ")");
}

Eigen::MatrixXd Uniform::sample(std::size_t n, std::size_t d, Rng& rng) const {
  Eigen::MatrixXd out(idx(n), idx(d));
  for (Eigen::Index i = 0; i < out.rows(); ++i)
    for (Eigen::Index j = 0; j < out.cols(); ++j) out(i, j) = rng.uniform(low_, high_);
  return out;
}

std::string Uniform::describe() const {
  return "Uniform(" + format_number(low_) + ", " + format_number(high_) + ")";
}

Gaussian::Gaussian(double mean, double std) : mean_(mean), std_(std) {
  require_finite("Gaussian", "mean", mean);
  require_finite("Gaussian", "std", std);
  if (std < 0)
    throw ValidationError("Gaussian", "std", "must be >= 0 (got " + format_number(std) + ")");
}

Eigen::MatrixXd Gaussian::sample(std::size_t n, std::size_t d, Rng& rng) const {
  Eigen::MatrixXd out(idx(n), idx(d));
  for (Eigen::Index i = 0; i < out.rows(); ++i)
    for (Eigen::Index j = 0; j < out.cols(); ++j) out(i, j) = mean_ + std_ * rng.normal();
  return out;
}

std::string Gaussian::describe() const {
  return "Gaussian(" + format_number(mean_) + ", " + format_number(std_) + ")";
}

Choice::Choice(Eigen::MatrixXd options, std::vector<double> weights)
    : options_(std::move(options)) {
  const auto k = static_cast<std::size_t>(options_.rows());
  if (k == 0 || options_.cols() == 0)
    throw ValidationError("Choice", "options", "must hold at least one non-empty option");
  if (!options_.allFinite()) throw ValidationError("Choice", "options", "must be finite");
  if (weights.empty()) weights.assign(k, 1.0);
  if (weights.size() != k)
    throw ValidationError(
        "Choice", "weights",
        "has " + std::to_string(weights.size()) + " entries for " + std::to_string(k) + " options");
  double total = 0;
  for (const double w : weights) {
    if (!std::isfinite(w) || w < 0)
      throw ValidationError("Choice", "weights",
                            "must be finite and >= 0 (got " + format_number(w) + ")");
    total += w;
  }
  if (!(total > 0)) throw ValidationError("Choice", "weights", "must not all be zero");
  // Summed in the same order as total, so the entry at the last non-zero weight (and every
  // later one) is exactly 1 and the sampler's search below always stops.
  cumulative_.resize(k);
  double running = 0;
  for (std::size_t i = 0; i < k; ++i) {
    running += weights[i];
    cumulative_[i] = running / total;
  }
}

Eigen::MatrixXd Choice::sample(std::size_t n, std::size_t d, Rng& rng) const {
  if (idx(d) != options_.cols())
    throw Error("Choice: options have dimension " + std::to_string(options_.cols()) + ", but " +
                std::to_string(d) + " dimensions were requested");
  Eigen::MatrixXd out(idx(n), idx(d));
  for (Eigen::Index i = 0; i < out.rows(); ++i) {
    // The first option whose cumulative weight exceeds u: a zero-weight option is never drawn.
    const double u = rng.uniform();
    std::size_t c = 0;
    while (cumulative_[c] <= u) ++c;
    out.row(i) = options_.row(idx(c));
  }
  return out;
}

std::string Choice::describe() const {
  return "Choice(" + std::to_string(options_.rows()) + " options of dimension " +
         std::to_string(options_.cols()) + ")";
}

LinSpace::LinSpace(double low, double high) : low_(low), high_(high) {
  require_finite("LinSpace", "low", low);
  require_finite("LinSpace", "high", high);
}

Eigen::MatrixXd LinSpace::sample(std::size_t n, std::size_t d, Rng&) const {
  // numpy.linspace's arithmetic, so that the values match it bit for bit.
  Eigen::VectorXd col(idx(n));
  const double delta = high_ - low_;
  if (n == 1) {
    col(0) = low_;
  } else if (n > 1) {
    const double div = static_cast<double>(n - 1);
    const double step = delta / div;
    for (std::size_t i = 0; i < n; ++i) {
      const double y = static_cast<double>(i);
      col(idx(i)) = (step == 0 ? y / div * delta : y * step) + low_;
    }
    col(idx(n - 1)) = high_;
  }
  return col.replicate(1, idx(d));
}

std::string LinSpace::describe() const {
  return "LinSpace(" + format_number(low_) + ", " + format_number(high_) + ")";
}

UniformHypersphere::UniformHypersphere(bool surface) : surface_(surface) {}

Eigen::MatrixXd UniformHypersphere::sample(std::size_t n, std::size_t d, Rng& rng) const {
  if (d == 0) throw Error("UniformHypersphere: the dimension must be at least 1");
  // Nengo's order: all n x d normals, then one radius uniform per row.
  Eigen::MatrixXd out(idx(n), idx(d));
  for (Eigen::Index i = 0; i < out.rows(); ++i)
    for (Eigen::Index j = 0; j < out.cols(); ++j) out(i, j) = rng.normal();
  for (Eigen::Index i = 0; i < out.rows(); ++i) {
    const double norm = out.row(i).norm();
    if (norm > 0) {
      out.row(i) /= norm;
    } else {  // all-zero draw (probability ~2^-53 per entry): any unit vector will do
      out.row(i).setZero();
      out(i, 0) = 1.0;
    }
  }
  if (!surface_) {
    const double inv_d = 1.0 / static_cast<double>(d);
    for (Eigen::Index i = 0; i < out.rows(); ++i) out.row(i) *= std::pow(rng.uniform(), inv_d);
  }
  return out;
}

std::string UniformHypersphere::describe() const {
  return surface_ ? "UniformHypersphere(surface=true)" : "UniformHypersphere(surface=false)";
}

Samples::Samples(Eigen::MatrixXd values) : values_(std::move(values)) {
  if (!values_.allFinite()) throw ValidationError("Samples", "values", "must be finite");
}

Eigen::MatrixXd Samples::sample(std::size_t n, std::size_t d, Rng&) const {
  if (values_.cols() == idx(d)) {
    if (values_.rows() == idx(n)) return values_;
    if (values_.rows() == 1) return values_.replicate(idx(n), 1);
  }
  throw Error("explicit values have shape " + std::to_string(values_.rows()) + "x" +
              std::to_string(values_.cols()) + ", expected " + std::to_string(n) + "x" +
              std::to_string(d) + " (or 1x" + std::to_string(d) + " for one value for all)");
}

std::string Samples::describe() const {
  return "Samples(" + std::to_string(values_.rows()) + "x" + std::to_string(values_.cols()) + ")";
}

}  // namespace nefsim
