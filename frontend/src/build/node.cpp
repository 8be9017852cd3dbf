// Nodes pass to the backends as their models; a controller that reports its feedback gains
// (lqr, sliding mode, MPC, Lu.i) has them recorded for the run report.

#include "build/steps.hpp"

namespace nefsim::frontend::builder {

void build_nodes(BuildContext& ctx) {
  for (const Node& n : ctx.net.nodes()) {
    ctx.model.nodes.push_back(
        {n.name(), n.size_in(), n.size_out(), n.model()->direct_feedthrough(), n.model()});
    if (auto K = n.model()->feedback_gains()) ctx.model.gains.emplace_back(n.name(), std::move(*K));
  }
}

}  // namespace nefsim::frontend::builder
