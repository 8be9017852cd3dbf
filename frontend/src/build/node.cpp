// Nodes pass to the backends as their models, or as the copy a model makes for the run when
// it needs the step or a seed (Nengo's processes): its seed comes from the network seed and
// the node's name, as an ensemble's does. A controller that reports its feedback gains (lqr,
// sliding mode, MPC, Lu.i) has them recorded for the run report.

#include "build/steps.hpp"
#include "nefsim/core/errors.hpp"

namespace nefsim::frontend::builder {

NodeModelPtr model_for_run(const NodeModelPtr& model, const std::string& name,
                           const BuildContext& ctx, const std::string& where) {
  try {
    std::unique_ptr<NodeModel> run =
        model->for_run(derive_seed(ctx.net.seed(), "node/" + name), ctx.options.dt);
    return run ? NodeModelPtr(std::move(run)) : model;
  } catch (const ValidationError& e) {
    throw BuildError(where + e.attr() + ": " + e.message());
  } catch (const Error& e) {  // require_memory's
    throw BuildError(where + e.what());
  }
}

void build_nodes(BuildContext& ctx) {
  for (const Node& n : ctx.net.nodes()) {
    const NodeModelPtr model = model_for_run(n.model(), n.name(), ctx,
                                             n.location().prefix() + "node '" + n.name() + "': ");
    ctx.model.nodes.push_back(
        {n.name(), n.size_in(), n.size_out(), model->direct_feedthrough(), model});
    if (auto K = n.model()->feedback_gains()) ctx.model.gains.emplace_back(n.name(), std::move(*K));
  }
}

}  // namespace nefsim::frontend::builder
