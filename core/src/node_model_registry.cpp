#include "nefsim/core/node_model_registry.hpp"

#include "nefsim/core/errors.hpp"

namespace nefsim {
namespace {

template <class T>
const T* find(const std::vector<T>& types, const std::string& name) {
  for (const T& t : types)
    if (t.name == name) return &t;
  return nullptr;
}

template <class Factory>
Factory reading_defaults(const ParamSchema& schema, Factory make) {
  return [schema, make = std::move(make)](const ParamValues& p, const NodeResolver& resolve) {
    return make(p.with_schema(schema), resolve);
  };
}

template <class T>
std::vector<std::string> names(const std::vector<T>& types) {
  std::vector<std::string> out;
  out.reserve(types.size());
  for (const T& t : types) out.push_back(t.name);
  return out;
}

}  // namespace

NodeModelType node_model_type(std::string name, std::string doc, ParamSchema schema,
                              NodeModelFactory make) {
  NodeModelFactory reading = reading_defaults(schema, std::move(make));
  return {std::move(name), std::move(doc), std::move(schema), std::move(reading)};
}

TransformDesignType transform_design_type(std::string name, std::string doc, ParamSchema schema,
                                          TransformDesignFactory make) {
  TransformDesignFactory reading = reading_defaults(schema, std::move(make));
  return {std::move(name), std::move(doc), std::move(schema), std::move(reading)};
}

NodeModelRegistry& NodeModelRegistry::add(NodeModelType type) {
  if (find(node_models_, type.name))
    throw Error("node model type '" + type.name + "' is registered twice");
  node_models_.push_back(std::move(type));
  return *this;
}

NodeModelRegistry& NodeModelRegistry::add(TransformDesignType type) {
  if (find(transform_designs_, type.name))
    throw Error("transform design '" + type.name + "' is registered twice");
  transform_designs_.push_back(std::move(type));
  return *this;
}

const NodeModelType* NodeModelRegistry::find_node_model(const std::string& name) const {
  return find(node_models_, name);
}
const TransformDesignType* NodeModelRegistry::find_transform_design(const std::string& name) const {
  return find(transform_designs_, name);
}
std::vector<std::string> NodeModelRegistry::node_model_names() const { return names(node_models_); }
std::vector<std::string> NodeModelRegistry::transform_design_names() const {
  return names(transform_designs_);
}

}  // namespace nefsim
