#include "sweep_command.hpp"

#include <cstdio>
#include <filesystem>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"
#include "nefsim/run/sweep.hpp"
#include "self_executable.hpp"

namespace nefsim::cli {

int sweep_command(const SweepArguments& opt) {
  if (opt.jobs < 1) throw Error("--jobs must be >= 1");
  const SweepSpec spec = load_sweep_spec(opt.spec_path);
  if (opt.list) {
    for (const SweepRow& r : expand_rows(spec)) {
      std::printf("%zu: %sbackend %s, seed %s", r.index,
                  spec.models.size() > 1 ? ("model " + spec.model_names[r.model] + ", ").c_str() : "", r.backend.c_str(),
                  r.seed ? std::to_string(*r.seed).c_str() : "(model's)");
      for (const auto& o : r.overrides) std::printf(", %s=%s", o.path.c_str(), o.value.c_str());
      std::printf("\n");
    }
    return 0;
  }
  SweepOptions o;
  o.out_dir = opt.out_dir.value_or("out/" + std::filesystem::path(opt.spec_path).stem().string());
  o.jobs = opt.jobs;
  o.keep_runs = opt.keep_runs;
  o.executable = self_executable("sweep");
  std::printf("nefsim sweep %s: %zu rows of %s on %zu job%s\n", opt.spec_path.c_str(), expand_rows(spec).size(),
              join(spec.model_names).c_str(), opt.jobs, opt.jobs == 1 ? "" : "s");
  std::fflush(stdout);
  const SweepResult result = run_sweep(spec, o);

  for (std::size_t i = 0; i < result.results.size(); ++i)
    if (result.results[i].status != "ok") std::printf("  row %zu: %s\n", i, result.results[i].status.c_str());
  for (const auto& c : result.missing_columns) std::printf("  warning: column '%s' is in no row's summary\n", c.c_str());
  std::printf("  %zu rows, %zu failed, in %.2f s; wrote %s/results.csv, results.md, results.json and sweep.json%s\n",
              result.rows.size(), result.failed(), result.wall_seconds, o.out_dir.c_str(),
              opt.keep_runs || spec.keep_runs ? " and runs/<row>/" : "");
  return 0;
}

}  // namespace nefsim::cli
