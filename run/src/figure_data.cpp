// What a run report carries for figures (`nefsim plot`): each probe's target, kind and the
// labels and units of its values; the plants; and each ensemble's tuning curves on a grid,
// computed from the backend's own tuning, so they are exact for every neuron type and, on the
// loihi backend, are the chip's.

#include <algorithm>
#include <cmath>

#include "report_parts.hpp"

namespace nefsim::detail {
namespace {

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
    names.units.emplace_back(p.attr == "spikes" ? "1/s" : "");
  }
  return names;
}

}  // namespace

std::vector<ProbeInfo> probe_info(const BuiltModel& m) {
  std::vector<ProbeInfo> out;
  for (const auto& p : m.probes) {
    const SignalNames names = probe_names(m, p);
    ProbeInfo info{
        p.name,       p.target,    p.attr, p.size,      static_cast<double>(p.period_steps) * m.dt,
        names.labels, names.units, "",     std::nullopt};
    if (p.kind == BuiltProbe::Kind::spikes || p.kind == BuiltProbe::Kind::voltage ||
        p.kind == BuiltProbe::Kind::current)
      info.ensemble = m.ensembles[p.ensemble_index].name;
    if (p.kind == BuiltProbe::Kind::weights) {  // L, row-major: [rows, columns]
      const BuiltConnection& c = m.connections[p.connection_index];
      if (c.learned_encoders) {  // the post's scaled encoders: [neurons, dimensions]
        const BuiltEnsemble& e = m.ensembles[c.learned_encoders->ensemble];
        info.shape = {e.n_neurons, e.dimensions};
      } else {
        const Eigen::MatrixXd& L = c.learned()->initial;
        info.shape = {static_cast<std::size_t>(L.rows()), static_cast<std::size_t>(L.cols())};
      }
    }
    out.push_back(std::move(info));
  }
  return out;
}

std::vector<PlantInfo> plants(const BuiltModel& m) {
  std::vector<PlantInfo> out;
  for (const auto& n : m.nodes) {
    SignalNames state = n.model->output_names(), input = n.model->input_names();
    if (state.labels.empty() || input.labels.empty()) continue;
    out.push_back({n.name, n.model->describe(), std::move(state), std::move(input)});
  }
  return out;
}

std::vector<TuningCurveTable> tuning_curves(const BuiltModel& m, const Simulator& sim) {
  constexpr std::size_t kMaxNeurons = 256, kPoints = 101;
  std::vector<TuningCurveTable> out;
  for (std::size_t e = 0; e < m.ensembles.size(); ++e) {
    const BuiltEnsemble& ens = m.ensembles[e];
    const NeuronTuning tuning = sim.tuning(e);
    TuningCurveTable t;
    t.ensemble = ens.name;
    t.radius = ens.radius;
    const bool along_x = ens.dimensions == 1;
    t.along = along_x ? "x" : "encoder";
    const std::size_t shown = std::min(ens.n_neurons, kMaxNeurons);
    for (std::size_t k = 0; k < shown; ++k)
      t.neurons.push_back(
          shown == 1 ? 0
                     : static_cast<std::size_t>(std::llround(
                           static_cast<double>(k) * static_cast<double>(ens.n_neurons - 1) /
                           static_cast<double>(shown - 1))));
    t.x.resize(kPoints);
    t.rates.resize(static_cast<Eigen::Index>(kPoints), static_cast<Eigen::Index>(shown));
    std::vector<double> J(shown), rates(shown);
    for (std::size_t k = 0; k < kPoints; ++k) {
      const double x =
          ens.radius * (-1.0 + 2.0 * static_cast<double>(k) / static_cast<double>(kPoints - 1));
      t.x[static_cast<Eigen::Index>(k)] = x;
      for (std::size_t j = 0; j < shown; ++j) {
        const auto i = static_cast<Eigen::Index>(t.neurons[j]);
        const double along = along_x ? ens.encoders(i, 0) * x : x;
        J[j] = tuning.gain[i] * along / ens.radius + tuning.bias[i];
      }
      tuning.rates(J.data(), rates.data(), shown);
      for (std::size_t j = 0; j < shown; ++j)
        t.rates(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(j)) = rates[j];
    }
    out.push_back(std::move(t));
  }
  return out;
}

}  // namespace nefsim::detail
