#pragma once
// Process resource readings for run summaries, and where this executable lives.

#include <string>

namespace nefsim::cli {

/// Peak resident set size of this process so far, in MiB.
double peak_rss_mib();
/// User plus system CPU time of this process so far (all its threads), in seconds.
double process_cpu_seconds();
/// The path of the running nefsim executable (/proc/self/exe); throws nefsim::Error naming
/// `command` when it cannot be read.
std::string self_executable(const std::string& command);

}  // namespace nefsim::cli
