#pragma once
// A run's folder: probes/<probe>.csv, tuning/<ensemble>.csv and summary.json. Each file is
// written under a temporary name and renamed into place, so a failed or interrupted run never
// leaves a half-written file where a good one was.

#include <fstream>
#include <string>

#include "nefsim/run/report_json.hpp"
#include "nefsim/run/run_report.hpp"

namespace nefsim {

/// Creates `dir` (and its parents) and checks that a file can be written in it, before
/// anything is built or simulated: a long run must not end in "cannot write". Throws
/// nefsim::Error naming the folder, for '' too.
void prepare_output_folder(const std::string& dir);

/// Writes the run's files into `dir` (prepared or not): the probe CSVs unless
/// options.probe_files is false, the tuning curves, then summary.json.
void write_run_folder(const std::string& dir, const RunReport& report,
                      const SummaryOptions& options = {});

/// DIR/<name>.csv with header "t,<name>[0],..." and one row per sample.
void write_probe_csv(const std::string& dir, const ProbeData& probe);
/// Writes `text` to `path` through a temporary file and a rename; throws nefsim::Error.
void write_file_atomically(const std::string& path, const std::string& text);

/// A file written in pieces under a temporary name beside `path` and renamed into place by
/// commit(); one that is never committed is removed, and `path` keeps what it held.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);  // throws nefsim::Error when it cannot be opened
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& out() { return file_; }
  /// Flushes and renames into place; throws nefsim::Error naming the file.
  void commit();

 private:
  std::string path_, tmp_;
  std::ofstream file_;
  bool committed_ = false;
};

}  // namespace nefsim
