#pragma once
// Process resource readings for run summaries.

namespace nefsim::cli {

/// Peak resident set size of this process so far, in MiB.
double peak_rss_mib();
/// User plus system CPU time of this process so far (all its threads), in seconds.
double process_cpu_seconds();

}  // namespace nefsim::cli
