#include "figure_data.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <vector>

#include "nefsim/core/errors.hpp"
#include "outputs.hpp"

namespace nefsim::cli {
namespace {

std::string strings_json(const std::vector<std::string>& items) {
  std::vector<std::string> quoted;
  for (const auto& s : items) quoted.push_back(json_string(s));
  return json_array(quoted);
}

const BuiltNode* node_named(const BuiltModel& m, const std::string& name) {
  for (const auto& n : m.nodes)
    if (n.name == name) return &n;
  return nullptr;
}

// Labels and units of a probe's values: a whole node output the node names, or the target's
// name with an index.
SignalNames probe_names(const BuiltModel& m, const BuiltProbe& p) {
  if (p.kind == BuiltProbe::Kind::connection && p.attr == "output")
    if (const BuiltNode* n = node_named(m, p.target)) {
      SignalNames names = n->model->output_names();
      if (names.labels.size() == p.size && names.units.size() == p.size) return names;
    }
  SignalNames names;
  for (std::size_t i = 0; i < p.size; ++i) {
    names.labels.push_back(p.target + "[" + std::to_string(i) + "]");
    names.units.push_back(p.attr == "spikes" ? "1/s" : "");
  }
  return names;
}

}  // namespace

std::string probe_info_json(const BuiltModel& m) {
  JsonObject all;
  for (const auto& p : m.probes) {
    const SignalNames names = probe_names(m, p);
    JsonObject o;
    o.add("target", p.target)
        .add("attr", p.attr)
        .add("size", static_cast<std::uint64_t>(p.size))
        .add("sample_every", static_cast<double>(p.period_steps) * m.dt)
        .add_raw("labels", strings_json(names.labels))
        .add_raw("units", strings_json(names.units));
    if (p.kind == BuiltProbe::Kind::spikes || p.kind == BuiltProbe::Kind::voltage)
      o.add("ensemble", m.ensembles[p.ensemble_index].name);
    if (p.kind == BuiltProbe::Kind::weights) {  // L, row-major: [rows, pre neurons]
      const Eigen::MatrixXd& L = m.connections[p.connection_index].learning->initial;
      o.add_raw("shape", "[" + std::to_string(L.rows()) + ", " + std::to_string(L.cols()) + "]");
    }
    all.add_raw(p.name, o.str());
  }
  return all.str();
}

std::string plants_json(const BuiltModel& m) {
  JsonObject all;
  for (const auto& n : m.nodes) {
    const SignalNames out = n.model->output_names(), in = n.model->input_names();
    if (out.labels.empty() || in.labels.empty()) continue;
    JsonObject o;
    o.add("model", n.model->describe())
        .add_raw("state", strings_json(out.labels))
        .add_raw("state_units", strings_json(out.units))
        .add_raw("input", strings_json(in.labels))
        .add_raw("input_units", strings_json(in.units));
    all.add_raw(n.name, o.str());
  }
  return all.str();
}

std::string metric_specs_json(const frontend::ModelFile& file) {
  std::vector<std::string> items;
  for (const auto& s : file.metrics) {
    JsonObject o;
    o.add("name", s.name)
        .add("signal", s.signal)
        .add("index", static_cast<std::uint64_t>(s.index))
        .add_raw("control", s.control ? json_string(*s.control) : "null")
        .add("control_index", static_cast<std::uint64_t>(s.control_index))
        .add("reference", s.options.reference);
    items.push_back(o.str());
  }
  return json_array(items);
}

std::string write_tuning_curves(const std::string& dir, const BuiltModel& m) {
  constexpr std::size_t kMaxNeurons = 256, kPoints = 101;
  JsonObject all;
  if (m.ensembles.empty()) return all.str();
  std::error_code ec;
  std::filesystem::create_directories(dir + "/tuning", ec);
  if (ec) throw Error("cannot create output folder '" + dir + "/tuning': " + ec.message());
  for (const auto& e : m.ensembles) {
    const std::size_t shown = std::min(e.n_neurons, kMaxNeurons);
    std::vector<std::size_t> neurons(shown);
    for (std::size_t k = 0; k < shown; ++k)
      neurons[k] = shown == 1 ? 0 : static_cast<std::size_t>(std::llround(static_cast<double>(k) * static_cast<double>(e.n_neurons - 1) / static_cast<double>(shown - 1)));
    const bool along_x = e.dimensions == 1;
    std::string csv = "x";
    for (const std::size_t i : neurons) csv += ",n" + std::to_string(i);
    csv += "\n";
    for (std::size_t k = 0; k < kPoints; ++k) {
      const double x = e.radius * (-1.0 + 2.0 * static_cast<double>(k) / static_cast<double>(kPoints - 1));
      csv += format_number(x);
      for (const std::size_t i : neurons) {
        const auto ii = static_cast<Eigen::Index>(i);
        const double along = along_x ? e.encoders(ii, 0) * x : x;
        csv += "," + format_number(e.neuron->rate(e.gain[ii] * along / e.radius + e.bias[ii]));
      }
      csv += "\n";
    }
    write_file_atomically(dir + "/tuning/" + e.name + ".csv", csv);
    JsonObject o;
    o.add("file", "tuning/" + e.name + ".csv")
        .add("along", along_x ? "x" : "encoder")
        .add("radius", e.radius)
        .add("neurons_shown", static_cast<std::uint64_t>(shown));
    all.add_raw(e.name, o.str());
  }
  return all.str();
}

}  // namespace nefsim::cli
