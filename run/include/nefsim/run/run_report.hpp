#pragma once
// What a run knows when it ends, as plain data: the probes, spike counts, decoders (the
// backend's own solve where it made one), gains, control metrics, the backend's figures (the
// loihi backend's cores, events and energy), the CPU figures and the backend's tuning curves.
// summary_json (report_json.hpp) writes it as summary.json; README "Running a model" gives
// each key's meaning.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "nefsim/backends/backend.hpp"
#include "nefsim/models/control_metrics.hpp"

namespace nefsim {

struct EnsembleReport {
  std::string name;
  std::size_t n_neurons = 0, dimensions = 0;
  std::string neuron;  // "lif(tau_rc=0.02, tau_ref=0.002, ...)"
  std::uint64_t spikes = 0;
  double spikes_per_neuron = 0;
};

/// A decoded connection's solve: the backend's own where it solved again (the loihi backend,
/// against the chip's tuning curves), else the build's.
struct DecoderReport {
  std::string connection;  // its label
  SolveReport solve;
  bool into_probe = false;    // a probe's decoders (a decoded-value probe)
  bool by_backend = false;    // solved again by the backend
  std::string learning_rule;  // where learning starts from these decoders: the rule, else ""
};

struct MetricReport {
  std::string name;
  std::string signal;  // the probes it was computed from
  std::size_t index = 0;
  std::optional<std::string> control;
  std::size_t control_index = 0;
  models::MetricOptions options;  // with the defaults filled in
  std::optional<models::ControlMetrics> metrics;
  std::string error;  // why there are none (no samples before a failure, say)
};

/// What one probe holds, for figures: its target, kind and the labels and units of its values.
struct ProbeInfo {
  std::string name, target, attr;
  std::size_t size = 0;
  double sample_every = 0;
  std::vector<std::string> labels, units;
  std::string ensemble;                                      // spike and voltage probes
  std::optional<std::pair<std::size_t, std::size_t>> shape;  // a weights probe: [rows, pre neurons]
};

/// A node that names its state and input (a plant).
struct PlantInfo {
  std::string name, model;
  SignalNames state, input;
};

/// An ensemble's tuning curves as its backend runs them: rates (Hz) of up to 256 evenly
/// chosen neurons at 101 inputs from -radius to radius, along x for a 1-D ensemble and along
/// each neuron's own encoder otherwise.
struct TuningCurveTable {
  std::string ensemble;
  std::string along;  // "x" or "encoder"
  double radius = 1;
  std::vector<std::size_t> neurons;
  Eigen::VectorXd x;
  Eigen::MatrixXd rates;  // x.size() x neurons.size()
};

/// The paper's CPU figures: utilization is CPU time over wall time and over the machine's
/// cores, so wall x utilization x TDP is the process's share of the package's power.
struct CpuFigures {
  double wall_seconds = 0, cpu_seconds = 0, utilization = 0, tdp_watts = 0, energy_j = 0;
  double peak_rss_mib = 0;  // of the process so far
  /// The peak of live heap bytes, where this program measures it (the nefsim executable
  /// does; a program of yours does not unless it links a heap meter).
  std::optional<double> peak_allocated_mib;
  std::string peak_allocated_method;
  double spikes_per_neuron = 0;  // over every ensemble
};

struct RunReport {
  std::string model;                   // what ran: a model file's path, or the name a program gave
  std::vector<std::string> overrides;  // "path=value", as applied to the model file
  std::string sweep_row;               // RunOptions::sweep_row: the sweep row it ran as, or ""
  std::string backend, status = "ok";  // "ok", or "failed: <why>"
  std::uint64_t seed = 0;
  double dt = 0.001;
  std::size_t steps = 0;
  double simulated_seconds = 0, build_seconds = 0, run_seconds = 0, real_time_factor = 0;
  CpuFigures cpu;
  std::vector<std::string> nodes;  // their names
  std::vector<EnsembleReport> ensembles;
  std::vector<DecoderReport> decoders;
  std::vector<std::pair<std::string, Eigen::MatrixXd>> gains;  // by node name or connection label
  std::vector<MetricReport> metrics;
  std::vector<ProbeData> probes;  // ProbeData::matrix() gives a probe's samples x values
  std::vector<ProbeInfo> probe_info;
  std::vector<PlantInfo> plants;
  std::vector<std::string> warnings;
  std::vector<TuningCurveTable> tuning;
  /// The backend's own figures, in its order (the loihi backend's; empty for the reference).
  std::vector<std::pair<std::string, double>> backend_figures;

  bool ok() const { return status == "ok"; }
  /// The probe called `name`; throws nefsim::Error naming the probes there are.
  const ProbeData& probe(const std::string& name) const;
  /// The metric called `name`; throws nefsim::Error naming the metrics there are.
  const MetricReport& metric(const std::string& name) const;
};

/// "metric theta: rise time 0.5498 s, overshoot 18.09 %, ..., ISC 16.33", as `nefsim run`
/// prints it, or "metric theta: not computed: <why>".
std::string metric_line(const MetricReport& r);

}  // namespace nefsim
