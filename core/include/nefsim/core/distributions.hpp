#pragma once
// Distributions from which the builder samples encoders, intercepts, max rates and eval
// points (Nengo's nengo.dists). Any parameter that takes a distribution also takes explicit
// values through Samples.

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "nefsim/core/rng.hpp"

namespace nefsim {

class Distribution {
 public:
  virtual ~Distribution() = default;
  /// n samples of dimension d as an n x d matrix. Throws nefsim::Error when the
  /// distribution cannot give that shape (e.g. explicit samples of another shape).
  virtual Eigen::MatrixXd sample(std::size_t n, std::size_t d, Rng& rng) const = 0;
  /// A short description such as "Uniform(-1, 1)", for reports and error messages.
  virtual std::string describe() const = 0;
};
using DistributionPtr = std::shared_ptr<const Distribution>;

/// Uniform on [low, high); low <= high.
class Uniform final : public Distribution {
 public:
  Uniform(double low, double high);
  Eigen::MatrixXd sample(std::size_t n, std::size_t d, Rng& rng) const override;
  std::string describe() const override;
  double low() const { return low_; }
  double high() const { return high_; }

 private:
  double low_, high_;
};

/// Normal with mean and standard deviation std >= 0.
class Gaussian final : public Distribution {
 public:
  Gaussian(double mean, double std);
  Eigen::MatrixXd sample(std::size_t n, std::size_t d, Rng& rng) const override;
  std::string describe() const override;

 private:
  double mean_, std_;
};

/// Draws rows of `options` (k x d) with probabilities proportional to `weights` (all equal
/// when empty). A scalar option list is a k x 1 matrix and samples d = 1 only.
class Choice final : public Distribution {
 public:
  explicit Choice(Eigen::MatrixXd options, std::vector<double> weights = {});
  Eigen::MatrixXd sample(std::size_t n, std::size_t d, Rng& rng) const override;
  std::string describe() const override;

 private:
  Eigen::MatrixXd options_;
  std::vector<double> cumulative_;  // normalised running sum of the weights
};

/// Evenly spaced values from low to high inclusive in every column (numpy.linspace), the
/// paper's "linearly spaced intercepts". Deterministic: draws nothing from the Rng.
class LinSpace final : public Distribution {
 public:
  LinSpace(double low, double high);
  Eigen::MatrixXd sample(std::size_t n, std::size_t d, Rng& rng) const override;
  std::string describe() const override;

 private:
  double low_, high_;
};

/// Uniform on the unit sphere's surface (encoders) or in the unit ball (eval points):
/// normalised Gaussian vectors, scaled by u^(1/d) inside the ball (Nengo's method).
class UniformHypersphere final : public Distribution {
 public:
  explicit UniformHypersphere(bool surface);
  Eigen::MatrixXd sample(std::size_t n, std::size_t d, Rng& rng) const override;
  std::string describe() const override;
  bool surface() const { return surface_; }

 private:
  bool surface_;
};

/// Explicit values: an n x d matrix, returned as given when the requested shape matches.
/// A single row is repeated for any n (one value, or one vector, for every neuron).
class Samples final : public Distribution {
 public:
  explicit Samples(Eigen::MatrixXd values);
  Eigen::MatrixXd sample(std::size_t n, std::size_t d, Rng& rng) const override;
  std::string describe() const override;
  const Eigen::MatrixXd& values() const { return values_; }

 private:
  Eigen::MatrixXd values_;
};

}  // namespace nefsim
