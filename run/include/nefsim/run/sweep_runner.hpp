#pragma once
// Running a sweep's rows: each row is one `nefsim run` child process (a nefsim executable,
// with --set, --seed and --backend), at most `jobs` at a time. A child per row isolates the
// rows (one that crashes or runs out of memory fails alone), gives each row its own peak
// RSS, CPU time and heap figures, and makes a row's numbers independent of the job count.
// The rows share a decoder cache, so decoders are solved once per distinct problem.

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "nefsim/run/sweep_spec.hpp"

namespace nefsim {

struct RowResult {
  std::string status = "ok";  // "ok", or why the row failed
  std::string seed;           // the network seed the row ran with (from its summary)
  /// Columns read from the row's summary.json, in its order: <metric>.<field>, the CPU
  /// figures and <backend>.<figure>; values as the summary wrote them (empty: no value).
  std::vector<std::pair<std::string, std::string>> fields;
};

/// Runs every row into out_dir/runs/<row> as a child `executable run ...` (a nefsim
/// executable) and reads its summary, printing progress (rows done, failed, ETA) to stderr.
/// Throws nefsim::Error only when a child cannot be started.
std::vector<RowResult> run_rows(const SweepSpec& spec, const std::vector<SweepRow>& rows, const std::string& out_dir,
                                std::size_t jobs, bool keep_runs, const std::string& executable);

/// The folder of row i under out_dir.
std::string row_dir(const std::string& out_dir, std::size_t i);
/// The decoder cache the rows share (runtime-only axes reuse their decoders), removed at the
/// end: it is only valid for this executable.
std::string decoder_cache_dir(const std::string& out_dir);

}  // namespace nefsim
