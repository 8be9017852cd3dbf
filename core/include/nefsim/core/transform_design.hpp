#pragma once
// A connection transform computed when the model is built rather than written out: the LQR
// gains -K designed on a plant's linearization, so that a spiking ensemble represents the
// command u = -K x. The design object is a description (the plant and the costs, checked when
// it is made); the builder calls design() and reports the gains beside the decoders.

#include <cstddef>
#include <memory>
#include <string>

#include <Eigen/Dense>

namespace nefsim {

struct DesignedTransform {
  Eigen::MatrixXd matrix;  // size_out x size_in, what the connection applies
  Eigen::MatrixXd gains;   // what the summary reports under `gains` (K of u = -K x)
};

class TransformDesign {
 public:
  virtual ~TransformDesign() = default;
  /// Known before the design runs, so the graph check can size the connection.
  virtual std::size_t size_in() const = 0;
  virtual std::size_t size_out() const = 0;
  /// Throws nefsim::Error when the design fails (an uncontrollable plant, say).
  virtual DesignedTransform design() const = 0;
  /// "lqr(plant=cart_pendulum(...), Q=..., R=...)".
  virtual std::string describe() const = 0;
};
using TransformDesignPtr = std::shared_ptr<const TransformDesign>;

}  // namespace nefsim
