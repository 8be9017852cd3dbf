#include "nefsim/run/sweep.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>

#include <nlohmann/json.hpp>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"
#include "nefsim/run/run_folder.hpp"
#include "sweep_state.hpp"
#include "sweep_tables.hpp"

namespace nefsim {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// An exclusive lock on the output folder while the sweep runs: two sweeps into one folder
// would take each other's rows for their own. The kernel drops it when the process ends,
// however it ends.
class FolderLock {
 public:
  explicit FolderLock(const std::string& dir)
      : fd_(open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)) {
    if (fd_ < 0) throw Error("sweep: cannot open '" + dir + "': " + std::strerror(errno));
    if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      close(fd_);
      throw Error("sweep: another sweep is running into '" + dir +
                  "'; wait for it to end, or give this one another --out");
    }
  }
  ~FolderLock() { close(fd_); }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_;
};

// FNV-1a 64 of `text` and a NUL after it, so that the parts ("a", "bc") and ("ab", "c") differ.
std::uint64_t mix(std::uint64_t h, std::string_view text) {
  for (const unsigned char c : text) h = (h ^ c) * 0x100000001b3ULL;
  return h * 0x100000001b3ULL;
}

std::string hex(std::uint64_t v) {
  char s[17];
  std::snprintf(s, sizeof s, "%016llx", static_cast<unsigned long long>(v));
  return s;
}

// The executable that runs the rows, as its path, size and modification time: a rebuilt
// nefsim may give other numbers, so an earlier sweep's rows are kept only for the same one.
std::string build_identity(const std::string& exe) {
  struct stat st {};
  if (stat(exe.c_str(), &st) != 0)
    throw Error("sweep: cannot read the nefsim executable '" + exe + "': " + std::strerror(errno));
  return exe + ", " + std::to_string(st.st_size) + " bytes, modified " +
         std::to_string(st.st_mtim.tv_sec) + "." + std::to_string(st.st_mtim.tv_nsec);
}

std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "(unreadable)";
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Each row's identity: a hash of everything its result depends on, the executable, the model
// file's text and the row's command (overrides, seed, backend, duration, TDP, chip). Not its
// index, so that a row whose values stay keeps its result when an axis gains a value.
std::vector<std::string> row_keys(const SweepSpec& spec, const std::vector<SweepRow>& rows,
                                  const std::string& build) {
  std::vector<std::uint64_t> models;
  for (const std::string& m : spec.models)
    models.push_back(mix(0xcbf29ce484222325ULL, file_text(m)));
  std::vector<std::string> keys;
  for (const SweepRow& row : rows) {
    std::uint64_t h = mix(models[row.model], build);
    for (const std::string& a : row_command(spec, row)) h = mix(h, a);
    keys.push_back(hex(h));
  }
  return keys;
}

// The sweep_row a row folder's summary.json was written for; empty if none.
std::string summary_row_id(const std::string& dir) {
  try {
    std::ifstream in(dir + "/summary.json");
    if (!in) return "";
    const nlohmann::json s = nlohmann::json::parse(in);
    return s.contains("sweep_row") && s["sweep_row"].is_string() ? s["sweep_row"].get<std::string>()
                                                                 : "";
  } catch (const nlohmann::json::exception&) {
    return "";
  }
}

// Takes the earlier sweep's result of every row it ran. With keep_runs the row's folder must
// hold that row's summary too: a row whose index moved, or whose folder was not kept, runs again.
void keep_earlier_rows(const detail::EarlierSweep& earlier, const std::vector<std::string>& keys,
                       const std::vector<std::string>& ids, const std::string& out, bool keep_runs,
                       std::vector<RowResult>& results) {
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const auto it = earlier.by_key.find(keys[i]);
    if (it == earlier.by_key.end()) continue;
    if (keep_runs && summary_row_id(row_dir(out, i)) != ids[i]) continue;
    results[i] = it->second;
  }
}

std::optional<double> row_timeout(const SweepSpec& spec, const SweepOptions& options) {
  const std::optional<double> t =
      options.timeout_seconds ? options.timeout_seconds : spec.timeout_seconds;
  if (t && !(*t > 0 && std::isfinite(*t)))
    throw Error("sweep: the timeout must be > 0 seconds (got " + format_number(*t) + ")");
  return t;
}

// --restart: what an earlier sweep left for a resume goes.
void forget_earlier_sweep(const std::string& out) {
  std::error_code ec;
  fs::remove(out + "/" + detail::kSweepStateFile, ec);
  fs::remove_all(out + "/runs", ec);
  fs::remove_all(decoder_cache_dir(out), ec);
}

void report_resume(const std::string& out, std::size_t kept, std::size_t rows) {
  std::fprintf(stderr,
               "nefsim sweep: resuming the sweep in %s: %zu of %zu rows kept (the same row, model "
               "file and nefsim "
               "executable), %zu to run; --restart runs every row\n",
               out.c_str(), kept, rows, rows - kept);
}

}  // namespace

std::size_t SweepResult::failed() const {
  std::size_t n = 0;
  for (const RowResult& r : results) n += r.done && r.status != "ok";
  return n;
}

std::size_t SweepResult::finished() const {
  std::size_t n = 0;
  for (const RowResult& r : results) n += r.done;
  return n;
}

std::size_t SweepResult::kept() const {
  std::size_t n = 0;
  for (const RowResult& r : results) n += r.kept;
  return n;
}

SweepResult run_sweep(const SweepSpec& spec, const SweepOptions& options) {
  if (options.jobs < 1) throw Error("sweep: jobs must be >= 1");
  if (options.executable.empty()) throw Error("sweep: no nefsim executable to run the rows with");
  const std::optional<double> timeout = row_timeout(spec, options);
  const std::string& out = options.out_dir;
  prepare_output_folder(out);
  const FolderLock lock(out);
  const auto t0 = Clock::now();
  SweepResult r;
  r.rows = expand_rows(spec);
  r.results.resize(r.rows.size());
  const std::string build = build_identity(options.executable);
  const std::vector<std::string> keys = row_keys(spec, r.rows, build);
  std::vector<std::string> ids;
  for (std::size_t i = 0; i < keys.size(); ++i) ids.push_back(keys[i] + ":" + std::to_string(i));
  const bool keep_runs = options.keep_runs || spec.keep_runs;

  if (options.restart) forget_earlier_sweep(out);
  const std::string state_file = out + "/" + detail::kSweepStateFile;
  std::error_code ec;
  {
    const detail::EarlierSweep earlier = detail::read_sweep_state(state_file);
    // Decoders solved by another executable, or by one unknown, may not be this one's.
    if (earlier.build != build) fs::remove_all(decoder_cache_dir(out), ec);
    keep_earlier_rows(earlier, keys, ids, out, keep_runs, r.results);
    if (!earlier.build.empty()) report_resume(out, r.kept(), r.rows.size());
  }
  detail::SweepStateLog log(state_file, fs::absolute(spec.file).lexically_normal().string(), build,
                            r.results, keys);
  // A row's values live in the state log from here on, not in memory: a long sweep's memory
  // stays flat. Only a transient result (not logged: the row runs again on a resume) is kept.
  const auto drop_fields = [](RowResult& row) {
    std::vector<std::pair<std::string, std::string>>().swap(row.fields);
  };
  for (RowResult& row : r.results) drop_fields(row);
  write_file_atomically(out + "/sweep.json", sweep_json(spec));
  detail::SweepTables tables(spec, r.rows, out, [&](std::size_t i) {
    return r.results[i].transient ? r.results[i] : log.read(i);
  });
  tables.rewrite(r.results);

  const RowRunOptions run{out, options.jobs, keep_runs, options.executable, timeout, ids};
  r.interrupted_by = run_rows(spec, r.rows, r.results, run, [&](std::size_t i) {
    RowResult& row = r.results[i];
    if (!row.transient) log.append(i, keys[i], row);
    tables.append(i, row, r.results);
    if (!row.transient) drop_fields(row);
  });
  // In row order (rows running at once finish in any order), with every column.
  tables.rewrite(r.results);
  r.missing_columns = tables.missing_columns();
  r.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  if (!keep_runs) fs::remove_all(out + "/runs", ec);
  // An interrupted sweep keeps its decoders for the resume (sweep-state.jsonl names their
  // executable).
  if (!r.interrupted_by) fs::remove_all(decoder_cache_dir(out), ec);
  return r;
}

}  // namespace nefsim
