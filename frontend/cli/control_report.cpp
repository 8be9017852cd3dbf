#include "control_report.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "nefsim/core/errors.hpp"
#include "outputs.hpp"

namespace nefsim::cli {
namespace {

const ProbeData& find_probe(const std::vector<ProbeData>& probes, const std::string& name) {
  for (const auto& p : probes)
    if (p.name == name) return p;
  throw InternalError("probe '" + name + "' was checked at load but is missing from the run");
}

std::vector<double> column(const ProbeData& p, std::size_t index) {
  std::vector<double> out(p.samples());
  for (std::size_t s = 0; s < out.size(); ++s) out[s] = p.at(s, index);
  return out;
}

/// Row i of K as "k1, k2, ...".
std::string row_text(const Eigen::MatrixXd& K, Eigen::Index i) {
  std::vector<std::string> values;
  for (Eigen::Index j = 0; j < K.cols(); ++j) values.push_back(format_number(K(i, j)));
  return join(values);
}

double or_nan(const std::optional<double>& v) { return v ? *v : std::numeric_limits<double>::quiet_NaN(); }

}  // namespace

void check_metric_indices(const frontend::ModelFile& file, const BuiltModel& model) {
  const auto size_of = [&](const std::string& probe) {
    for (const auto& p : model.probes)
      if (p.name == probe) return p.size;
    throw InternalError("probe '" + probe + "' was checked at load but is missing from the model");
  };
  for (const auto& m : file.metrics) {
    const auto check = [&](const std::string& probe, std::size_t index, const char* key) {
      const std::size_t size = size_of(probe);
      if (index >= size)
        throw ModelFileError(m.location.file, m.location.line, m.location.col, m.location.path,
                             "metric '" + m.name + "': " + key + " " + std::to_string(index) + " is out of range for probe '" +
                                 probe + "', which records " + std::to_string(size) + " value" + (size == 1 ? "" : "s"));
    };
    check(m.signal, m.index, "index");
    if (m.control) check(*m.control, m.control_index, "control_index");
  }
}

std::vector<MetricResult> compute_metrics(const frontend::ModelFile& file, const std::vector<ProbeData>& probes) {
  std::vector<MetricResult> results;
  for (const auto& m : file.metrics) {
    MetricResult r{m.name, std::nullopt, ""};
    const ProbeData& signal = find_probe(probes, m.signal);
    const std::vector<double> y = column(signal, m.index);
    std::vector<double> u;
    if (m.control) {
      const ProbeData& control = find_probe(probes, *m.control);
      if (control.t != signal.t) {
        r.error = "probes '" + m.signal + "' and '" + *m.control + "' are sampled at different times; give them the same sample_every";
        results.push_back(r);
        continue;
      }
      u = column(control, m.control_index);
    }
    try {
      r.metrics = models::control_metrics(signal.t, y, u, m.options);
    } catch (const Error& e) {
      r.error = e.what();
    }
    results.push_back(std::move(r));
  }
  return results;
}

std::string metrics_json(const std::vector<MetricResult>& results) {
  JsonObject all;
  for (const auto& r : results) {
    JsonObject o;
    if (!r.metrics) {
      o.add("error", r.error);
    } else {
      const models::ControlMetrics& c = *r.metrics;
      o.add("rise_time", or_nan(c.rise_time))
          .add("overshoot_percent", or_nan(c.overshoot_percent))
          .add("settling_time", or_nan(c.settling_time))
          .add("steady_state_error", c.steady_state_error)
          .add("iae", c.iae)
          .add("itae", c.itae)
          .add("isc", or_nan(c.isc));
    }
    all.add_raw(r.name, o.str());
  }
  return all.str();
}

std::string gains_json(const frontend::ModelFile& file) {
  JsonObject all;
  for (const auto& [owner, K] : file.gains) {
    std::vector<std::string> rows;
    for (Eigen::Index i = 0; i < K.rows(); ++i) rows.push_back("[" + row_text(K, i) + "]");
    all.add_raw(owner, "[" + join(rows) + "]");
  }
  return all.str();
}

void print_gains(const frontend::ModelFile& file) {
  for (const auto& [owner, K] : file.gains) {
    std::string rows;
    for (Eigen::Index i = 0; i < K.rows(); ++i) rows += (i ? "; " : "") + row_text(K, i);
    std::printf("  gains %s: [%s]\n", owner.c_str(), rows.c_str());
  }
}

void print_metrics(const std::vector<MetricResult>& results) {
  const auto opt = [](const std::optional<double>& v) { return v ? format_number(std::round(*v * 1e4) / 1e4) + " s" : std::string("none"); };
  for (const auto& r : results) {
    if (!r.metrics) {
      std::printf("  metric %s: not computed: %s\n", r.name.c_str(), r.error.c_str());
      continue;
    }
    const models::ControlMetrics& c = *r.metrics;
    char overshoot[32] = "none";
    if (c.overshoot_percent) std::snprintf(overshoot, sizeof overshoot, "%.4g %%", *c.overshoot_percent);
    std::printf("  metric %s: rise time %s, overshoot %s, settling time %s, steady-state error %.4g, "
                "IAE %.4g, ITAE %.4g, ISC %s\n",
                r.name.c_str(), opt(c.rise_time).c_str(), overshoot, opt(c.settling_time).c_str(),
                c.steady_state_error, c.iae, c.itae, c.isc ? format_number(*c.isc).c_str() : "none");
  }
}

}  // namespace nefsim::cli
