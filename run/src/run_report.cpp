#include "nefsim/run/run_report.hpp"

#include <cmath>
#include <cstdio>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"

namespace nefsim {

namespace {

// The item called `name`, or an Error naming the `kind`s there are.
template <class T>
const T& named(const std::vector<T>& items, const std::string& name, const std::string& kind) {
  std::vector<std::string> names;
  for (const T& item : items) {
    if (item.name == name) return item;
    names.push_back(item.name);
  }
  throw Error("no " + kind + " '" + name + "' in the run report (" + kind +
              "s: " + (names.empty() ? "none" : join(names)) + ")");
}

}  // namespace

const ProbeData& RunReport::probe(const std::string& name) const {
  return named(probes, name, "probe");
}
const MetricReport& RunReport::metric(const std::string& name) const {
  return named(metrics, name, "metric");
}

std::string metric_line(const MetricReport& r) {
  if (!r.metrics) return "metric " + r.name + ": not computed: " + r.error;
  const auto seconds = [](const std::optional<double>& v) {
    return v ? format_number(std::round(*v * 1e4) / 1e4) + " s" : std::string("none");
  };
  const auto g4 = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v);
    return std::string(buf);
  };
  const models::ControlMetrics& c = *r.metrics;
  return "metric " + r.name + ": rise time " + seconds(c.rise_time) + ", overshoot " +
         (c.overshoot_percent ? g4(*c.overshoot_percent) + " %" : std::string("none")) +
         ", settling time " + seconds(c.settling_time) + ", steady-state error " +
         g4(c.steady_state_error) + ", IAE " + g4(c.iae) + ", ITAE " + g4(c.itae) + ", ISC " +
         (c.isc ? format_number(*c.isc) : std::string("none"));
}

}  // namespace nefsim
