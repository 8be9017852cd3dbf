// summary.json and `nefsim map --json`, with nlohmann-json's ordered objects so that keys keep
// the order a reader expects (and summary.json has had since its first version).

#include "nefsim/run/report_json.hpp"

#include <array>
#include <cmath>

#include "json_text.hpp"

namespace nefsim {
namespace {

using Json = nlohmann::ordered_json;

// JSON has no NaN or infinity; null says "no value" without breaking parsers.
Json number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }
Json number(const std::optional<double>& v) { return v ? number(*v) : Json(nullptr); }

Json rows(const Eigen::MatrixXd& K) {
  Json out = Json::array();
  for (Eigen::Index i = 0; i < K.rows(); ++i) {
    Json row = Json::array();
    for (Eigen::Index j = 0; j < K.cols(); ++j) row.push_back(number(K(i, j)));
    out.push_back(std::move(row));
  }
  return out;
}

Json cpu_json(const CpuFigures& c) {
  return Json{{"wall_seconds", number(c.wall_seconds)},
              {"cpu_seconds", number(c.cpu_seconds)},
              {"cpu_utilization", number(c.utilization)},
              {"tdp_watts", number(c.tdp_watts)},
              {"cpu_energy_j", number(c.energy_j)},
              {"peak_rss_mib", number(c.peak_rss_mib)},
              {"peak_allocated_mib", number(c.peak_allocated_mib)},
              {"peak_allocated_method", c.peak_allocated_method},
              {"spikes_per_neuron", number(c.spikes_per_neuron)}};
}

Json metrics_json(const std::vector<MetricReport>& metrics) {
  Json all = Json::object();
  for (const MetricReport& r : metrics) {
    if (!r.metrics) {
      all[r.name] = Json{{"error", r.error}};
      continue;
    }
    const models::ControlMetrics& c = *r.metrics;
    all[r.name] = Json{{"rise_time", number(c.rise_time)},
                       {"overshoot_percent", number(c.overshoot_percent)},
                       {"settling_time", number(c.settling_time)},
                       {"steady_state_error", number(c.steady_state_error)},
                       {"iae", number(c.iae)},
                       {"itae", number(c.itae)},
                       {"isc", number(c.isc)}};
  }
  return all;
}

Json metric_specs_json(const std::vector<MetricReport>& metrics) {
  Json all = Json::array();
  for (const MetricReport& r : metrics)
    all.push_back(Json{{"name", r.name},
                       {"signal", r.signal},
                       {"index", r.index},
                       {"control", r.control ? Json(*r.control) : Json(nullptr)},
                       {"control_index", r.control_index},
                       {"reference", number(r.options.reference)}});
  return all;
}

Json probe_info_json(const std::vector<ProbeInfo>& probes) {
  Json all = Json::object();
  for (const ProbeInfo& p : probes) {
    Json o{{"target", p.target}, {"attr", p.attr},
           {"size", p.size},     {"sample_every", number(p.sample_every)},
           {"labels", p.labels}, {"units", p.units}};
    if (!p.ensemble.empty()) o["ensemble"] = p.ensemble;
    if (p.shape) o["shape"] = Json::array({p.shape->first, p.shape->second});
    all[p.name] = std::move(o);
  }
  return all;
}

Json plants_json(const std::vector<PlantInfo>& plants) {
  Json all = Json::object();
  for (const PlantInfo& p : plants)
    all[p.name] = Json{{"model", p.model},
                       {"state", p.state.labels},
                       {"state_units", p.state.units},
                       {"input", p.input.labels},
                       {"input_units", p.input.units}};
  return all;
}

}  // namespace

std::uint32_t crc32(const std::string& text) {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (const unsigned char b : text) c = table[(c ^ b) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::string summary_json(const RunReport& r, const SummaryOptions& options) {
  Json ensembles = Json::object();
  for (const EnsembleReport& e : r.ensembles)
    ensembles[e.name] = Json{{"n_neurons", e.n_neurons},
                             {"dimensions", e.dimensions},
                             {"neuron", e.neuron},
                             {"spikes", e.spikes},
                             {"spikes_per_neuron", number(e.spikes_per_neuron)}};
  Json decoders = Json::object();
  for (const DecoderReport& d : r.decoders) {
    Json o{{"solver", d.solve.solver},
           {"method", d.solve.method},
           {"n_eval_points", d.solve.n_eval_points},
           // null for explicit decoders, which no eval points measure
           {"rmse", d.solve.rmses.size() ? number(d.solve.rmses.mean()) : Json(nullptr)},
           {"seconds", number(d.solve.seconds)}};
    // A learning connection's decoders are where learning starts; its weights probe shows the rest.
    if (!d.learning_rule.empty()) o["learning_rule"] = d.learning_rule;
    decoders[d.connection] = std::move(o);
  }
  Json gains = Json::object();
  for (const auto& [owner, K] : r.gains) gains[owner] = rows(K);
  Json probes = Json::object();
  if (options.probe_files)
    for (const ProbeData& p : r.probes) probes[p.name] = "probes/" + p.name + ".csv";
  Json tuning = Json::object();
  for (const TuningCurveTable& t : r.tuning)
    tuning[t.ensemble] = Json{{"file", "tuning/" + t.ensemble + ".csv"},
                              {"along", t.along},
                              {"radius", number(t.radius)},
                              {"neurons_shown", t.neurons.size()}};
  Json s{{"model", r.model},
         {"status", r.status},
         {"backend", r.backend},
         {"seed", r.seed},
         {"dt", number(r.dt)},
         {"steps", r.steps},
         {"simulated_seconds", number(r.simulated_seconds)},
         {"build_seconds", number(r.build_seconds)},
         {"run_seconds", number(r.run_seconds)},
         {"real_time_factor", number(r.real_time_factor)},
         {"peak_rss_mib", number(r.cpu.peak_rss_mib)},
         {"cpu", cpu_json(r.cpu)},
         {"overrides", r.overrides},
         {"ensembles", std::move(ensembles)},
         {"decoders", std::move(decoders)},
         {"gains", std::move(gains)},
         {"metrics", metrics_json(r.metrics)},
         {"probes", std::move(probes)},
         {"warnings", r.warnings},
         // For figures (nefsim plot): what each probe holds, the plants, the metrics' probes and
         // the ensembles' tuning curves.
         {"probe_info", probe_info_json(r.probe_info)},
         {"plants", plants_json(r.plants)},
         {"metric_specs", metric_specs_json(r.metrics)},
         {"tuning", std::move(tuning)}};
  if (!options.files.empty()) {
    Json files = Json::object();
    for (const RunFile& f : options.files)
      files[f.path] = Json{{"bytes", f.bytes}, {"crc32", f.crc32}};
    s["files"] = std::move(files);
  }
  if (!r.sweep_row.empty()) s["sweep_row"] = r.sweep_row;
  if (!r.backend_figures.empty()) {
    Json figures = Json::object();
    for (const auto& [key, value] : r.backend_figures) figures[key] = number(value);
    s[r.backend] = std::move(figures);
  }
  return detail::json_text(s) + "\n";
}

std::string map_json(const std::string& model, const loihi::MapReport& r) {
  const auto block_name = [](const loihi::BlockReport& b) {
    return b.pieces > 1 ? b.name + " " + std::to_string(b.piece) + "/" + std::to_string(b.pieces)
                        : b.name;
  };
  Json blocks = Json::array(), synapses = Json::array(), decoders = Json::array(),
       learning = Json::array();
  for (const auto& b : r.blocks)
    blocks.push_back(Json{{"name", block_name(b)},
                          {"object", b.object},
                          {"piece", b.piece},
                          {"pieces", b.pieces},
                          {"compartments", b.compartments},
                          {"input_axons", b.input_axons},
                          {"output_axons", b.output_axons},
                          {"synapse_bits", b.synapse_bits},
                          {"core", b.core}});
  for (const auto& s : r.synapses)
    synapses.push_back(Json{{"name", s.label},
                            {"block", s.block},
                            {"weight_exponent", s.weight_exponent},
                            {"quantization_rmse", number(s.rmse)},
                            {"max_weight", number(s.max_abs)},
                            {"zeroed_weights", s.zeroed}});
  for (const auto& [label, rmse] : r.decoder_rmse)
    decoders.push_back(Json{{"name", label}, {"rmse", number(rmse)}});
  for (const auto& l : r.learning)
    learning.push_back(Json{{"name", l.label},
                            {"rule", l.rule},
                            {"readout_scale", number(l.readout_scale)},
                            {"weight_step", number(l.weight_step)},
                            {"weight_limit", number(l.weight_limit)},
                            {"trace_increment", number(l.trace_increment)}});
  const Json o{{"model", model},
               {"chip", r.chip},
               {"cores", r.cores},
               {"chips", r.chips},
               {"compartments", r.compartments},
               {"utilization", number(r.utilization)},
               {"area_theoretical_mm2", number(r.area_theoretical_mm2)},
               {"area_experimental_mm2", number(r.area_experimental_mm2)},
               {"map_seconds", number(r.map_seconds)},
               {"blocks", std::move(blocks)},
               {"connections", std::move(synapses)},
               {"decoders", std::move(decoders)},
               {"learning", std::move(learning)},
               {"warnings", r.warnings}};
  return detail::json_text(o);
}

}  // namespace nefsim
