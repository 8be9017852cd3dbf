#include "nefsim/run/sweep.hpp"

#include <chrono>
#include <filesystem>

#include "nefsim/core/errors.hpp"
#include "nefsim/run/run_folder.hpp"

namespace nefsim {

std::size_t SweepResult::failed() const {
  std::size_t n = 0;
  for (const RowResult& r : results) n += r.status != "ok";
  return n;
}

SweepResult run_sweep(const SweepSpec& spec, const SweepOptions& options) {
  if (options.jobs < 1) throw Error("sweep: jobs must be >= 1");
  if (options.executable.empty()) throw Error("sweep: no nefsim executable to run the rows with");
  namespace fs = std::filesystem;
  const std::string& out = options.out_dir;
  prepare_output_folder(out);
  SweepResult r;
  r.rows = expand_rows(spec);
  const bool keep_runs = options.keep_runs || spec.keep_runs;
  const auto t0 = std::chrono::steady_clock::now();
  r.results = run_rows(spec, r.rows, out, options.jobs, keep_runs, options.executable);
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  r.table = make_table(spec, r.rows, r.results, r.missing_columns);
  write_file_atomically(out + "/results.csv", table_csv(r.table));
  write_file_atomically(out + "/results.md", table_markdown(r.table));
  write_file_atomically(out + "/results.json", table_json(r.table));
  write_file_atomically(out + "/sweep.json", sweep_json(spec));
  std::error_code ec;
  if (!keep_runs) fs::remove_all(out + "/runs", ec);
  fs::remove_all(decoder_cache_dir(out), ec);
  return r;
}

}  // namespace nefsim
