// A run's control metrics, from its probes (models::control_metrics on each metric's columns).

#include "nefsim/core/errors.hpp"
#include "report_parts.hpp"

namespace nefsim::detail {
namespace {

std::vector<double> column(const ProbeData& p, std::size_t index) {
  std::vector<double> out(p.samples());
  for (std::size_t s = 0; s < out.size(); ++s) out[s] = p.at(s, index);
  return out;
}

}  // namespace

std::vector<MetricReport> control_metrics(const BuiltModel& model,
                                          const std::vector<ProbeData>& probes) {
  std::vector<MetricReport> results;
  for (const BuiltMetric& m : model.metrics) {
    MetricReport r;
    r.name = m.name;
    r.signal = model.probes[m.signal].name;
    r.index = m.index;
    if (m.control) r.control = model.probes[*m.control].name;
    r.control_index = m.control_index;
    if (m.reference) r.options.reference = *m.reference;
    if (m.band) r.options.band = *m.band;
    if (m.steady_fraction) r.options.steady_fraction = *m.steady_fraction;
    const ProbeData& signal = probes[m.signal];
    const std::vector<double> y = column(signal, m.index);
    std::vector<double> u;
    if (m.control) {
      const ProbeData& control = probes[*m.control];
      if (control.t != signal.t) {
        r.error = "probes '" + signal.name + "' and '" + control.name +
                  "' are sampled at different times; give them the same sample_every";
        results.push_back(std::move(r));
        continue;
      }
      u = column(control, m.control_index);
    }
    try {
      r.metrics = models::control_metrics(signal.t, y, u, r.options);
    } catch (const Error& e) {
      r.error = e.what();
    }
    results.push_back(std::move(r));
  }
  return results;
}

}  // namespace nefsim::detail
