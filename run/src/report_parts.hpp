#pragma once
// The parts of a run report computed from the built model and the simulator when the report
// is made: control metrics (control_metrics.cpp), and what figures need (figure_data.cpp).

#include <vector>

#include "nefsim/backends/backend.hpp"
#include "nefsim/run/run_report.hpp"

namespace nefsim::detail {

std::vector<MetricReport> control_metrics(const BuiltModel& model,
                                          const std::vector<ProbeData>& probes);
std::vector<ProbeInfo> probe_info(const BuiltModel& model);
/// The nodes that name both their outputs and inputs (plants).
std::vector<PlantInfo> plants(const BuiltModel& model);
/// Every ensemble's tuning curves from the simulator's own tuning (NeuronTuning).
std::vector<TuningCurveTable> tuning_curves(const BuiltModel& model, const Simulator& sim);

}  // namespace nefsim::detail
