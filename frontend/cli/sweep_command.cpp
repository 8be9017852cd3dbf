#include "sweep_command.hpp"

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"
#include "nefsim/run/sweep.hpp"
#include "self_executable.hpp"

namespace nefsim::cli {
namespace {

// One row at a time: a spec of millions of rows lists without holding them all.
void list_rows(const SweepSpec& spec) {
  const std::size_t n = row_count(spec);
  for (std::size_t i = 0; i < n; ++i) {
    const SweepRow r = row_at(spec, i);
    std::printf("%zu: %sbackend %s, seed %s", r.index,
                spec.models.size() > 1 ? ("model " + spec.model_names[r.model] + ", ").c_str() : "",
                r.backend.c_str(), r.seed ? std::to_string(*r.seed).c_str() : "(model's)");
    for (const auto& o : r.overrides) std::printf(", %s=%s", o.path.c_str(), o.value.c_str());
    std::printf("\n");
  }
}

void print_outcome(const SweepResult& result, const SweepOptions& o, bool keep_runs) {
  for (std::size_t i = 0; i < result.results.size(); ++i)
    if (result.results[i].done && result.results[i].status != "ok")
      std::printf("  row %zu: %s\n", i, result.results[i].status.c_str());
  for (const auto& c : result.missing_columns)
    std::printf("  warning: column '%s' is in no row's summary\n", c.c_str());
  std::printf(
      "  %zu rows (%zu kept from the earlier sweep), %zu failed, in %.2f s; wrote %s/results.csv, "
      "results.md, "
      "results.json and sweep.json%s\n",
      result.finished(), result.kept(), result.failed(), result.wall_seconds, o.out_dir.c_str(),
      keep_runs ? " and runs/<row>/" : "");
}

// Ends the process with the signal that interrupted the sweep, as a shell expects of a
// program that a signal stopped (a script's loop stops at a Ctrl-C).
[[noreturn]] void end_with(int sig, const SweepResult& result, const std::string& out) {
  std::printf(
      "  interrupted by signal %d (%s): %zu of %zu rows finished, written to %s/results.csv; run "
      "the same "
      "command again to run the rest\n",
      sig, strsignal(sig), result.finished(), result.rows.size(), out.c_str());
  std::fflush(stdout);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
  std::_Exit(128 + sig);
}

}  // namespace

int sweep_command(const SweepArguments& opt) {
  if (opt.timeout_seconds && !(*opt.timeout_seconds > 0 && std::isfinite(*opt.timeout_seconds)))
    throw Error("--timeout must be > 0 seconds (got " + format_number(*opt.timeout_seconds) + ")");
  const SweepSpec spec = load_sweep_spec(opt.spec_path);
  if (opt.list) {
    list_rows(spec);
    return 0;
  }
  SweepOptions o;
  o.out_dir = opt.out_dir.value_or("out/" + std::filesystem::path(opt.spec_path).stem().string());
  o.jobs = opt.jobs;
  o.keep_runs = opt.keep_runs;
  o.executable = self_executable("sweep");
  o.timeout_seconds = opt.timeout_seconds;
  o.restart = opt.restart;
  std::printf("nefsim sweep %s: %zu rows of %s on %zu job%s\n", opt.spec_path.c_str(),
              row_count(spec), join(spec.model_names).c_str(), opt.jobs, opt.jobs == 1 ? "" : "s");
  std::fflush(stdout);
  const SweepResult result = run_sweep(spec, o);

  print_outcome(result, o, opt.keep_runs || spec.keep_runs);
  if (result.interrupted_by) end_with(result.interrupted_by, result, o.out_dir);
  if (result.failed() && !(opt.allow_failures || spec.allow_failures)) {
    std::printf(
        "  exit status %d: %zu row%s failed (pass --allow-failures, or set allow_failures: true in "
        "the spec, "
        "when failures are expected)\n",
        kRowsFailedExitStatus, result.failed(), result.failed() == 1 ? "" : "s");
    return kRowsFailedExitStatus;
  }
  return 0;
}

}  // namespace nefsim::cli
