#pragma once
// The JSON forms of the library's reports, written with nlohmann-json: summary.json (a run),
// the `nefsim map --json` object, and the sweep's tables. NaN and infinities are written as
// null. Keys keep their order.

#include <string>

#include "nefsim/backends/loihi_report.hpp"
#include "nefsim/run/run_report.hpp"

namespace nefsim {

struct SummaryOptions {
  /// Whether the run folder has probes/<probe>.csv files, which `probes` then lists.
  bool probe_files = true;
};

/// summary.json's text (README "Running a model" describes every key).
std::string summary_json(const RunReport& report, const SummaryOptions& options = {});
/// `nefsim map --json`'s object for a map report of `model`.
std::string map_json(const std::string& model, const loihi::MapReport& report);

}  // namespace nefsim
