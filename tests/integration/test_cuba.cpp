// examples/cuba.yaml, Brian2's CUBA benchmark, fires as Brian2 does: its mean rate within three
// of Brian2's seed-to-seed standard deviations of Brian2's mean over ten seeds, and irregularly.

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "model_runs.hpp"
#include "nefsim/run/load.hpp"

namespace nefsim {
namespace {

// Brian2 2.5.1's CUBA.py in cpp_standalone mode, seeds 1 to 10 (mean and seed-to-seed standard
// deviation, ddof 1), from bench/cuba_vs_brian2.py, which regenerates them (bench/README.md):
//   PYTHONPATH=build/python /usr/bin/python3 bench/cuba_vs_brian2.py --seeds 10
// The statistics are those the script defines: the rate over all 4,000 neurons and the whole
// second; the CV of a neuron's inter-spike intervals averaged over the neurons with at least 3
// spikes (low, ~0.5, because a second holds only a few intervals of a 5.6 Hz neuron, and the
// window cuts the long ones); the pooled CV of all the intervals of the neurons with at least
// 2 spikes together, ~1 for irregular, Poisson-like firing. Three of Brian2's seed-to-seed
// standard deviations: a seed of the same network lands outside that about 0.3% of the time
// (if the spread is normal), so a failure is a different network, not bad luck.
constexpr double kBrianRate = 5.6486, kBrianRateSd = 0.2567;  // Hz
constexpr double kBrianCv = 0.5235, kBrianCvSd = 0.0093;
constexpr double kBrianPooledCv = 0.9744, kBrianPooledCvSd = 0.0120;

struct Firing {
  double rate = 0, cv = 0, pooled_cv = 0;
};

Firing firing_of(const ProbeData& spikes, std::size_t n, double duration) {
  std::vector<std::vector<double>> times(n);
  std::size_t count = 0;
  for (std::size_t s = 0; s < spikes.samples(); ++s)
    for (std::size_t k = spikes.row_start[s]; k < spikes.row_start[s + 1]; ++k) {
      times[spikes.index[k]].push_back(spikes.t[s]);
      ++count;
    }
  Firing f;
  f.rate = static_cast<double>(count) / (static_cast<double>(n) * duration);
  double cv_sum = 0, sum = 0, sum_sq = 0;
  std::size_t cvs = 0, intervals = 0;
  for (const auto& t : times) {
    double m = 0, m2 = 0;
    for (std::size_t k = 1; k < t.size(); ++k) {
      const double isi = t[k] - t[k - 1];
      m += isi;
      m2 += isi * isi;
    }
    const double k = static_cast<double>(t.size()) - 1;
    sum += m;
    sum_sq += m2;
    intervals += t.size() > 1 ? t.size() - 1 : 0;
    if (t.size() < 3) continue;
    const double mean = m / k;
    cv_sum += std::sqrt(m2 / k - mean * mean) / mean;
    ++cvs;
  }
  f.cv = cv_sum / static_cast<double>(cvs);
  const double mean = sum / static_cast<double>(intervals);
  f.pooled_cv = std::sqrt(sum_sq / static_cast<double>(intervals) - mean * mean) / mean;
  return f;
}

TEST(Cuba, FiresAtBrian2sRateAndIrregularly) {
  const frontend::ModelFile file =
      load_model_file((std::filesystem::path(NEFSIM_SOURCE_DIR) / "examples/cuba.yaml").string());
  const test::ModelRun r = test::run_model(file, *file.run.duration);
  const Firing f = firing_of(test::probe_named(*r.sim, "spikes"), 4000, *file.run.duration);
  EXPECT_NEAR(f.rate, kBrianRate, 3 * kBrianRateSd);
  // Irregular firing: each neuron's CV, and the pooled one near 1 (Poisson, 0.97 in Brian2),
  // where Brian2's are.
  EXPECT_NEAR(f.cv, kBrianCv, 3 * kBrianCvSd);
  EXPECT_NEAR(f.pooled_cv, kBrianPooledCv, 3 * kBrianPooledCvSd);
}

}  // namespace
}  // namespace nefsim
