#pragma once
// Process resource readings for run summaries.

namespace nefsim::cli {

/// Peak resident set size of this process so far, in MiB.
double peak_rss_mib();

}  // namespace nefsim::cli
