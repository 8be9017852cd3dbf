// examples/cartpole_spiking_lqr.yaml rebuilt with the C++ API alone: the same network, run
// for the same 10 s at the same dt, its metric printed as `nefsim run` prints it and its run
// folder written as `nefsim run --out` writes it (summary.json differs only in timings and in
// "model").
//   cartpole_spiking_lqr OUT_DIR

#include <cstdio>

#include "flagship.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/run/run_folder.hpp"
#include "nefsim/run/simulation.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
    return 2;
  }
  try {
    nefsim::prepare_output_folder(argv[1]);  // before the run: it must not end in "cannot write"
    nefsim::RunOptions options;
    options.dt = 0.001;
    options.duration = 10.0;
    options.model = "cartpole_spiking_lqr (C++)";
    const nefsim::RunReport report = nefsim::run(examples::cartpole_spiking_lqr(), options);
    std::printf("cartpole_spiking_lqr: %s, %zu steps in %.3f s\n", report.status.c_str(),
                report.steps, report.run_seconds);
    for (const nefsim::MetricReport& m : report.metrics)
      std::printf("  %s\n", nefsim::metric_line(m).c_str());
    nefsim::write_run_folder(argv[1], report);
    std::printf("  wrote %s/summary.json and %zu probe files\n", argv[1], report.probes.size());
    return report.ok() ? 0 : 1;
  } catch (const nefsim::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
