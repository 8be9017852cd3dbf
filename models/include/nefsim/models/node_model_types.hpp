#pragma once
// The node-model types a model file can name (`model: {type: cart_pendulum, ...}`): each a
// parameter schema and a factory. Adding a plant or controller is its class plus one line in
// models/src/node_model_types.cpp.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "nefsim/core/node_model.hpp"
#include "nefsim/core/parameters.hpp"

namespace nefsim::models {

/// Finds another node's model by name (e.g. the plant an LQR is designed for). Throws a
/// ValidationError at `param` of `from` when there is no such node.
using NodeResolver = std::function<NodeModelPtr(const std::string& name, const ParamValues& from,
                                                const std::string& param)>;

struct MadeNode {
  NodeModelPtr model;
  std::optional<Eigen::MatrixXd> gains;  // a controller's feedback gains K (u = -K x), reported in summaries
};

struct NodeModelType {
  std::string name;
  std::string doc;
  ParamSchema schema;
  MadeNode (*make)(const ParamValues& params, const NodeResolver& resolve);
};

const std::vector<NodeModelType>& node_model_types();
/// The type named `name`, or a ValidationError listing the known ones.
const NodeModelType& node_model_type(const std::string& name);

}  // namespace nefsim::models
