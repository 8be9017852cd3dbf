// A small sweep in one process: the flagship over network seeds and ensemble sizes, each run's
// RunReport kept in memory and read for a table (`nefsim sweep` does the same from a spec, each
// run a child process, and writes results.csv). Fails (exit 1) when a run fails.

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "flagship.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"
#include "nefsim/run/simulation.hpp"

int main() {
  try {
    nefsim::RunOptions options;
    options.duration = 10.0;
    std::vector<nefsim::RunReport> reports;
    for (const int n_neurons : {50, 100, 200})
      for (const std::uint64_t seed : {0, 1, 2}) {
        options.model = "cartpole_spiking_lqr, " + std::to_string(n_neurons) + " neurons";
        reports.push_back(nefsim::run(examples::cartpole_spiking_lqr(seed, n_neurons), options));
      }

    std::printf("%9s %4s %8s %10s %10s %10s %9s %8s\n", "n_neurons", "seed", "status", "theta IAE",
                "settling s", "ISC", "spikes/n", "run s");
    bool all_ok = true;
    for (const nefsim::RunReport& r : reports) {
      std::printf("%9zu %4llu %8s", r.ensembles[0].n_neurons,
                  static_cast<unsigned long long>(r.seed), r.ok() ? "ok" : "failed");
      all_ok = all_ok && r.ok();
      const nefsim::MetricReport& theta = r.metric("theta");
      if (!theta.metrics) {
        std::printf(" theta not computed: %s\n", theta.error.c_str());
        continue;
      }
      const nefsim::models::ControlMetrics& m = *theta.metrics;
      std::printf(" %10.4g %10s %10.4g %9.1f %8.3f\n", m.iae,
                  m.settling_time
                      ? nefsim::format_number(std::round(*m.settling_time * 1e4) / 1e4).c_str()
                      : "none",
                  m.isc.value_or(0), r.ensembles[0].spikes_per_neuron, r.run_seconds);
    }
    return all_ok ? 0 : 1;
  } catch (const nefsim::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
