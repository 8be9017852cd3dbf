#include "nefsim/models/plant.hpp"

namespace nefsim::models {

std::shared_ptr<const Plant> resolve_plant(const ParamValues& p, const NodeResolver& resolve,
                                           const std::string& param) {
  const std::string& name = p.text(param);
  const NodeModelPtr model = resolve(name, p, param);
  auto plant = std::dynamic_pointer_cast<const Plant>(model);
  if (!plant)
    p.fail(param, "node '" + name + "' is not a plant (it computes " + model->describe() + ")");
  return plant;
}

}  // namespace nefsim::models
