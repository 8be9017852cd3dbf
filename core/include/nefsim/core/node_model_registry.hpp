#pragma once
// The node-model types and computed transforms a model file can name
// (`model: {type: cart_pendulum, ...}`, `transform: {lqr: {...}}`): each a parameter schema
// and a factory. The registry is handed to the model-file loader, so the frontend knows no
// plant or controller: models::shipped_node_models() lists the ones nefsim ships, and a
// program adds its own (docs/cpp-api.md, examples/cpp/custom_plant.cpp).

#include <functional>
#include <string>
#include <vector>

#include "nefsim/core/node_model.hpp"
#include "nefsim/core/parameters.hpp"
#include "nefsim/core/transform_design.hpp"

namespace nefsim {

/// Finds another node's model by name (e.g. the plant an LQR is designed for). Throws a
/// ValidationError at `param` of `from` when there is no such node.
using NodeResolver = std::function<NodeModelPtr(const std::string& name, const ParamValues& from,
                                                const std::string& param)>;

using NodeModelFactory =
    std::function<NodeModelPtr(const ParamValues& params, const NodeResolver& resolve)>;
using TransformDesignFactory =
    std::function<TransformDesignPtr(const ParamValues& params, const NodeResolver& resolve)>;

struct NodeModelType {
  std::string name;
  std::string doc;
  ParamSchema schema;
  NodeModelFactory make;
};

struct TransformDesignType {
  std::string name;
  std::string doc;
  ParamSchema schema;
  TransformDesignFactory make;
};

/// A type whose `make` reads an absent parameter as the schema's default, whoever built the
/// values (the model-file loader, or a program or test calling `make` itself).
NodeModelType node_model_type(std::string name, std::string doc, ParamSchema schema,
                              NodeModelFactory make);
TransformDesignType transform_design_type(std::string name, std::string doc, ParamSchema schema,
                                          TransformDesignFactory make);

class NodeModelRegistry {
 public:
  /// Adds a type; throws nefsim::Error when the name is taken.
  NodeModelRegistry& add(NodeModelType type);
  NodeModelRegistry& add(TransformDesignType type);

  const std::vector<NodeModelType>& node_models() const { return node_models_; }
  const std::vector<TransformDesignType>& transform_designs() const { return transform_designs_; }
  /// nullptr when there is none.
  const NodeModelType* find_node_model(const std::string& name) const;
  const TransformDesignType* find_transform_design(const std::string& name) const;
  std::vector<std::string> node_model_names() const;
  std::vector<std::string> transform_design_names() const;

 private:
  std::vector<NodeModelType> node_models_;
  std::vector<TransformDesignType> transform_designs_;
};

}  // namespace nefsim
