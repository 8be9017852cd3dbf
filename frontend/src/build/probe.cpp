// Probes, by what they record: a learning connection's weights, a neuron state read straight
// from the neurons (voltages, input currents, unfiltered spikes), or a value fed by a connection
// into the probe (decoded values, node outputs, filtered spikes), built by the connection units.

#include <cmath>

#include "build/connection_units.hpp"
#include "build/steps.hpp"
#include "nefsim/core/errors.hpp"

namespace nefsim::frontend::builder {
namespace {

std::size_t period_steps(const Probe& p, double dt) {
  if (!p.sample_every()) return 1;
  const double ratio = *p.sample_every() / dt;
  const double rounded = std::round(ratio);
  if (rounded < 1 || std::abs(ratio - rounded) > 1e-9 * std::max(1.0, ratio))
    throw BuildError(p.location().prefix() + "probe '" + p.name() + "': sample_every " +
                     std::to_string(*p.sample_every()) +
                     " s is not a whole number of steps of dt " + std::to_string(dt) + " s");
  return static_cast<std::size_t>(rounded);
}

void weights_probe(const Probe& probe, const ResolvedEnd& target, BuiltProbe& bp) {
  if (!probe.synapse().is_none())
    throw BuildError(probe.location().prefix() + "probe '" + probe.name() +
                     "': a weights probe records the "
                     "weights themselves; remove its synapse");
  bp.kind = BuiltProbe::Kind::weights;
  bp.connection_index = target.index;
}

void neuron_state_probe(const Probe& probe, const ResolvedEnd& target, BuiltProbe& bp) {
  const Probe::Attr a = probe.attr();
  if (a != Probe::Attr::spikes && !probe.synapse().is_none())
    throw BuildError(probe.location().prefix() + "probe '" + probe.name() + "': a " +
                     Probe::attr_name(a) +
                     " probe records the neurons' state, unfiltered; remove its synapse");
  bp.kind = a == Probe::Attr::voltage   ? BuiltProbe::Kind::voltage
            : a == Probe::Attr::current ? BuiltProbe::Kind::current
                                        : BuiltProbe::Kind::spikes;
  bp.ensemble_index = target.index;
  bp.neuron_slice = target.indices;
}

// The probe's connection: from its target to the probe, through the connection unit of the
// target's kind, with the identity transform and the probe's synapse and solver.
BuiltConnection probe_connection(const Probe& probe, const ResolvedEnd& target, std::size_t index,
                                 std::size_t size, BuildContext& ctx) {
  BuiltConnection bc;
  bc.label = "probe " + probe.name();
  bc.synapse = probe.synapse();
  bc.sink = SinkKind::probe;
  bc.sink_index = index;
  const Sink sink{SinkKind::probe, index, size, iota(size), nullptr};
  const Transform identity = Transform::identity();
  const ValueFunction none;
  const ConnectionRequest request{probe.location().prefix() + "probe '" + probe.name() + "': ",
                                  target,
                                  none,
                                  size,
                                  identity,
                                  sink,
                                  nullptr,
                                  probe.solver(),
                                  0};
  connection_unit(target.kind)(request, ctx, bc);
  return bc;
}

}  // namespace

void build_probes(BuildContext& ctx) {
  for (std::size_t p = 0; p < ctx.net.probes().size(); ++p) {
    const Probe& probe = ctx.net.probes()[p];
    const ResolvedEnd& target = ctx.graph.probe[p];
    BuiltProbe bp;
    bp.name = probe.name();
    bp.size = target.indices.size();
    bp.period_steps = period_steps(probe, ctx.options.dt);
    bp.target = probe.target().describe();
    bp.attr = Probe::attr_name(probe.attr());
    const bool raw_spikes = probe.attr() == Probe::Attr::spikes && probe.synapse().is_none();
    if (target.kind == Endpoint::Kind::connection) weights_probe(probe, target, bp);
    else if (probe.attr() == Probe::Attr::voltage || probe.attr() == Probe::Attr::current ||
             raw_spikes)
      neuron_state_probe(probe, target, bp);
    else
      ctx.model.connections.push_back(
          probe_connection(probe, target, ctx.model.probes.size(), bp.size, ctx));
    ctx.model.probes.push_back(std::move(bp));
  }
}

}  // namespace nefsim::frontend::builder
