#pragma once
// Readings of this process for a run's CPU figures.

#include <optional>
#include <string>

namespace nefsim::detail {

/// Peak resident set size of this process so far, in MiB.
double peak_rss_mib();
/// User plus system CPU time of this process so far (all its threads), in seconds.
double process_cpu_seconds();
/// The peak of live heap bytes in MiB, from the heap meter the program links (the nefsim
/// executable's, frontend/cli/allocation_meter.cpp), and how it is measured; none without one.
std::optional<double> peak_heap_mib();
std::string heap_meter_method();

}  // namespace nefsim::detail
