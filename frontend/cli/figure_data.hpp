#pragma once
// What a run folder carries for its figures (`nefsim plot`), beyond the probe CSVs: each
// probe's target, kind and the labels and units of its values; the plants and what their
// inputs and outputs are; the metrics' signal and control probes; and each ensemble's tuning
// curves on a grid, computed from its own neuron type, gains and biases (so they are exact for
// every type, not re-derived in Python).

#include <string>

#include "nefsim/core/built_model.hpp"
#include "nefsim/frontend/model_file.hpp"

namespace nefsim::cli {

/// {"<probe>": {"target", "attr", "size", "sample_every", "labels", "units"[, "ensemble" for
/// spikes and voltage][, "shape": [rows, pre neurons] for a learning connection's weights]}}.
std::string probe_info_json(const BuiltModel& m);
/// {"<node>": {"state", "state_units", "input", "input_units"}} for nodes that name both.
std::string plants_json(const BuiltModel& m);
/// [{"name", "signal", "index", "control", "control_index", "reference"}].
std::string metric_specs_json(const frontend::ModelFile& file);
/// Writes DIR/tuning/<ensemble>.csv for every ensemble: header "x,n<i>,...", the rates (Hz) of
/// at most 256 evenly chosen neurons at 101 inputs from -radius to radius (along x for a 1-D
/// ensemble, along each neuron's own encoder otherwise). Returns {"<ensemble>": {"file",
/// "along", "radius", "neurons_shown"}}.
std::string write_tuning_curves(const std::string& dir, const BuiltModel& m);

}  // namespace nefsim::cli
