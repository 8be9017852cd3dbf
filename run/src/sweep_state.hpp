#pragma once
// sweep-state.jsonl, a sweep's own record of its finished rows: a header line (the spec and the
// executable), then one JSON line per finished row (its index, identity key, status, seed and
// fields), appended as the row finishes in one write, so that a kill leaves at most a cut-off
// last line, which a resume skips. It is the one place a row's values are held: the sweep keeps
// where each row's line is and reads it back when the tables are rewritten, so that the sweep's
// memory does not grow with its rows.

#include <sys/types.h>

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "nefsim/run/sweep_runner.hpp"

namespace nefsim::detail {

constexpr const char* kSweepStateFile = "sweep-state.jsonl";

/// What an earlier sweep into the folder left in its state file.
struct EarlierSweep {
  std::string build;                        // empty: no earlier sweep (or an unreadable state)
  std::map<std::string, RowResult> by_key;  // its finished rows, by row key
};

EarlierSweep read_sweep_state(const std::string& path);

class SweepStateLog {
 public:
  /// Starts the file afresh (through a temporary file and a rename) with the header, naming
  /// the spec file and the executable's identity, and the rows of `results` that are done
  /// (those kept from an earlier sweep).
  SweepStateLog(std::string path, const std::string& spec_file, const std::string& build,
                const std::vector<RowResult>& results, const std::vector<std::string>& keys);
  ~SweepStateLog();
  SweepStateLog(const SweepStateLog&) = delete;
  SweepStateLog& operator=(const SweepStateLog&) = delete;

  /// Appends row i's result; throws nefsim::Error (a full disk, say) naming the file.
  void append(std::size_t i, const std::string& key, const RowResult& r);
  /// Row i's result as its line holds it, fields included; throws unless row i was logged.
  RowResult read(std::size_t i) const;

 private:
  struct Line {
    off_t offset = 0;
    std::uint32_t bytes = 0;  // 0: row not logged
  };
  std::string path_;
  int fd_ = -1;
  off_t size_ = 0;
  std::vector<Line> lines_;  // per row
};

}  // namespace nefsim::detail
