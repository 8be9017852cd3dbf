// The soak (issue 17): an hour simulated of the flagship at dt 1 ms in one Simulation, run in
// chunks, with the process's current RSS read after each. Recorded data grows by design, so
// the probes are sampled once a second and their buffers are taken out of the RSS before it
// is judged: what is left must stay within 5 % of its value after the warm-up chunks. The
// live heap less the probes is printed too: it separates a leak from memory malloc keeps.
//
//   soak_run [--model FILE] [--chunks N] [--chunk-seconds S] [--warmup K]
//
// Exit status: 0 when RSS stays flat, 1 when it does not, 2 on an error.

#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "nefsim/run/load.hpp"
#include "nefsim/run/simulation.hpp"

namespace {

constexpr double kMiB = 1024.0 * 1024.0;
constexpr double kTolerance = 0.05;

// The resident set now (VmRSS), not the peak: a leak shows as a rise after the warm-up.
double rss_bytes() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::strtod(line.c_str() + 6, nullptr) * 1024.0;
  throw std::runtime_error("no VmRSS in /proc/self/status");
}

// What the probes' buffers hold (their capacity: reserved room is what the run allocated).
double probe_bytes(const std::vector<nefsim::ProbeData>& probes) {
  double b = 0;
  for (const nefsim::ProbeData& p : probes)
    b += 8.0 * (p.t.capacity() + p.values.capacity() + p.row_start.capacity() +
                p.nonzero.capacity()) +
         4.0 * p.index.capacity();
  return b;
}

// The bytes malloc has handed out and not had back. The run is single-threaded, so the main
// arena (and malloc's own mmaps) is the whole heap. Unlike RSS it does not count freed blocks
// malloc keeps: each chunk moves every probe buffer into a larger block, and the old ones stay.
double live_heap_bytes() {
  const struct mallinfo2 mi = mallinfo2();
  return static_cast<double>(mi.uordblks + mi.hblkhd);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) try {
  std::string model = std::string(NEFSIM_SOURCE_DIR) + "/examples/cartpole_spiking_lqr.yaml";
  int chunks = 60, warmup = 5;
  double chunk_seconds = 60;
  if (argc % 2 == 0)
    throw std::runtime_error(std::string("option ") + argv[argc - 1] + " has no value");
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--model") model = value;
    else if (flag == "--chunks") chunks = std::stoi(value);
    else if (flag == "--chunk-seconds") chunk_seconds = std::stod(value);
    else if (flag == "--warmup") warmup = std::stoi(value);
    else throw std::runtime_error("unknown option " + flag);
  }
  if (warmup < 1 || chunks <= warmup) throw std::runtime_error("need 1 <= warmup < chunks");

  // One sample a second: at every step, an hour's probes would record hundreds of MB.
  const nefsim::frontend::ModelFile file =
      nefsim::load_model_file(model, {{"probes.state.sample_every", "1"},
                                      {"probes.force.sample_every", "1"},
                                      {"probes.ctrl_spikes.sample_every", "1"}});
  nefsim::Simulation sim(file.network, nefsim::run_options(file));

  std::printf("%8s %9s %11s %17s %18s %7s\n", "sim s", "RSS MiB", "probes MiB", "RSS-probes MiB",
              "heap-probes MiB", "run s");
  double run_wall = 0, reference = 0, worst = 0, heap_reference = 0, heap_worst = 0;
  for (int c = 1; c <= chunks; ++c) {
    const auto t0 = std::chrono::steady_clock::now();
    sim.run(chunk_seconds);
    run_wall += seconds_since(t0);
    const double rss = rss_bytes(), probes = probe_bytes(sim.probe_data());
    const double rest = rss - probes, heap = live_heap_bytes() - probes;
    std::printf("%8.0f %9.2f %11.3f %17.2f %18.4f %7.2f\n", sim.time(), rss / kMiB, probes / kMiB,
                rest / kMiB, heap / kMiB, run_wall);
    std::fflush(stdout);
    if (c == warmup) reference = rest, heap_reference = heap;
    if (c > warmup) {
      worst = std::max(worst, std::abs(rest - reference) / reference);
      heap_worst = std::max(heap_worst, std::abs(heap - heap_reference) / heap_reference);
    }
  }
  const bool flat = worst <= kTolerance;
  std::printf("soak_run: %.0f simulated s in %.2f wall s, real-time factor %.0fx\n", sim.time(),
              run_wall, sim.time() / run_wall);
  std::printf(
      "soak_run: live heap less probes after chunk %d: %.4f MiB; max deviation after it %.2f %%\n",
      warmup, heap_reference / kMiB, 100 * heap_worst);
  std::printf(
      "soak_run: RSS less probes after chunk %d: %.2f MiB; max deviation after it %.2f %% (limit "
      "%.0f %%): %s\n",
      warmup, reference / kMiB, 100 * worst, 100 * kTolerance, flat ? "flat" : "GROWS");
  return flat ? 0 : 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "soak_run: %s\n", e.what());
  return 2;
}
