// The build: the order of its steps, each in its own file in build/ (one per kind of object,
// as Nengo's builder has one build function per object type).

#include "nefsim/frontend/builder.hpp"

#include <chrono>
#include <cmath>

#include "build/steps.hpp"
#include "nefsim/core/errors.hpp"

namespace nefsim::frontend {

BuiltModel build(const Network& net, const BuildOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!(options.dt > 0) || !std::isfinite(options.dt))
    throw ValidationError("build", "dt", "must be > 0 (got " + std::to_string(options.dt) + ")");
  builder::check_sizes(net);
  const GraphCheck graph = check_graph(net);

  BuiltModel m;
  m.dt = options.dt;
  m.seed = net.seed();
  m.order = graph.order;
  builder::BuildContext ctx{net, graph, options, m, {}, std::nullopt};
  if (!options.decoder_cache.empty()) ctx.store.emplace(options.decoder_cache);
  builder::build_ensembles(ctx);
  builder::build_nodes(ctx);
  builder::build_connections(ctx);
  builder::build_probes(ctx);
  builder::build_metrics(ctx);
  // Last, so that its hidden nodes and connections follow every user object's, moving none.
  builder::build_ensemble_noise(ctx);
  m.build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return m;
}

}  // namespace nefsim::frontend
