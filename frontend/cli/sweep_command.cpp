#include "sweep_command.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"
#include "outputs.hpp"
#include "sweep_outputs.hpp"
#include "sweep_runner.hpp"
#include "sweep_spec.hpp"

namespace nefsim::cli {

int sweep_command(const SweepOptions& opt) {
  if (opt.jobs < 1) throw Error("--jobs must be >= 1");
  const SweepSpec spec = load_sweep_spec(opt.spec_path);
  const std::vector<SweepRow> rows = expand_rows(spec);
  if (opt.list) {
    for (const SweepRow& r : rows) {
      std::printf("%zu: %sbackend %s, seed %s", r.index,
                  spec.models.size() > 1 ? ("model " + spec.model_names[r.model] + ", ").c_str() : "", r.backend.c_str(),
                  r.seed ? std::to_string(*r.seed).c_str() : "(model's)");
      for (const auto& o : r.overrides) std::printf(", %s=%s", o.path.c_str(), o.value.c_str());
      std::printf("\n");
    }
    return 0;
  }
  namespace fs = std::filesystem;
  const std::string out = opt.out_dir.value_or("out/" + fs::path(opt.spec_path).stem().string());
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw Error("sweep: cannot create '" + out + "': " + ec.message());

  std::printf("nefsim sweep %s: %zu rows of %s on %zu job%s\n", opt.spec_path.c_str(), rows.size(),
              join(spec.model_names).c_str(), opt.jobs, opt.jobs == 1 ? "" : "s");
  std::fflush(stdout);
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<RowResult> results = run_rows(spec, rows, out, opt.jobs, opt.keep_runs || spec.keep_runs);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::vector<std::string> missing;
  const SweepTable table = make_table(spec, rows, results, missing);
  write_file_atomically(out + "/results.csv", table_csv(table));
  write_file_atomically(out + "/results.md", table_markdown(table));
  write_file_atomically(out + "/results.json", table_json(table));
  write_file_atomically(out + "/sweep.json", sweep_json(spec));
  if (!opt.keep_runs && !spec.keep_runs) fs::remove_all(out + "/runs", ec);
  fs::remove_all(decoder_cache_dir(out), ec);

  std::size_t failed = 0;
  for (std::size_t i = 0; i < results.size(); ++i)
    if (results[i].status != "ok") {
      ++failed;
      std::printf("  row %zu: %s\n", i, results[i].status.c_str());
    }
  for (const auto& c : missing) std::printf("  warning: column '%s' is in no row's summary\n", c.c_str());
  std::printf("  %zu rows, %zu failed, in %.2f s; wrote %s/results.csv, results.md, results.json and sweep.json%s\n", rows.size(),
              failed, wall, out.c_str(), opt.keep_runs || spec.keep_runs ? " and runs/<row>/" : "");
  return 0;
}

}  // namespace nefsim::cli
