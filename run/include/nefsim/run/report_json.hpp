#pragma once
// The JSON forms of the library's reports, written with nlohmann-json: summary.json (a run),
// the `nefsim map --json` object, and the sweep's tables. NaN and infinities are written as
// null. Keys keep their order.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "nefsim/backends/loihi_report.hpp"
#include "nefsim/run/run_report.hpp"

namespace nefsim {

/// A file of a run folder as its run wrote it, for summary.json's `files`: readers (nefsim
/// plot) trust a file only when it matches, so a folder that mixes two runs, or holds a file
/// cut short, is refused rather than drawn.
struct RunFile {
  std::string path;  // relative to the folder: "probes/state.csv"
  std::size_t bytes = 0;
  std::uint32_t crc32 = 0;  // CRC-32 (IEEE, as zlib.crc32)
};

struct SummaryOptions {
  /// Whether the run folder has probes/<probe>.csv files, which `probes` then lists.
  bool probe_files = true;
  /// The folder's other files, written before summary.json (write_run_folder fills this).
  std::vector<RunFile> files;
};

/// CRC-32 of `text` (IEEE 802.3, the checksum zlib.crc32 computes).
std::uint32_t crc32(const std::string& text);

/// summary.json's text (README "Running a model" describes every key).
std::string summary_json(const RunReport& report, const SummaryOptions& options = {});
/// `nefsim map --json`'s object for a map report of `model`.
std::string map_json(const std::string& model, const loihi::MapReport& report);

}  // namespace nefsim
