#pragma once
// A plant: a node model whose output is its state (no direct feedthrough) and whose input is
// the actuation. Controllers that need a model (LQR, SMC, MPC) find it through this interface.

#include "nefsim/core/node_model.hpp"
#include "nefsim/models/linear_model.hpp"

namespace nefsim::models {

class Plant : public NodeModel {
 public:
  bool direct_feedthrough() const final { return false; }
  /// The linearization about the plant's upright (operating) equilibrium, in its state order.
  virtual LinearModel linearize() const = 0;
};

}  // namespace nefsim::models

#include <memory>
#include <string>

#include "nefsim/core/node_model_registry.hpp"
#include "nefsim/core/parameters.hpp"

namespace nefsim::models {

/// The plant named by parameter `param` of `p` (default "plant"), or a ValidationError there
/// when that node is not a plant.
std::shared_ptr<const Plant> resolve_plant(const ParamValues& p, const NodeResolver& resolve,
                                           const std::string& param = "plant");

}  // namespace nefsim::models
