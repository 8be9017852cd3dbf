// Control metrics: each names its probes, which are looked up by name and their value indices
// checked against the probes' sizes.

#include "build/steps.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"

namespace nefsim::frontend::builder {
namespace {

BuiltMetric build_metric(const Metric& metric, const std::vector<BuiltProbe>& probes) {
  const std::string where = metric.location().prefix() + "metric '" + metric.name() + "': ";
  const auto probe_index = [&](const std::string& name, std::size_t index, const char* key) {
    std::vector<std::string> names;
    for (std::size_t p = 0; p < probes.size(); ++p) {
      if (probes[p].name != name) {
        names.push_back(probes[p].name);
        continue;
      }
      if (index >= probes[p].size)
        throw BuildError(where + key + " " + std::to_string(index) +
                         " is out of range for probe '" + name + "', which records " +
                         std::to_string(probes[p].size) + " value" +
                         (probes[p].size == 1 ? "" : "s"));
      return p;
    }
    throw BuildError(where + "unknown probe '" + name + "'" +
                     (names.empty() ? " (no probes)" : " (probes: " + join(names) + ")"));
  };
  BuiltMetric b;
  b.name = metric.name();
  b.signal = probe_index(metric.signal(), metric.index(), "index");
  b.index = metric.index();
  if (metric.control())
    b.control = probe_index(*metric.control(), metric.control_index(), "control_index");
  b.control_index = metric.control_index();
  b.reference = metric.reference();
  b.band = metric.band();
  b.steady_fraction = metric.steady_fraction();
  return b;
}

}  // namespace

void build_metrics(BuildContext& ctx) {
  for (const Metric& metric : ctx.net.metrics())
    ctx.model.metrics.push_back(build_metric(metric, ctx.model.probes));
}

}  // namespace nefsim::frontend::builder
