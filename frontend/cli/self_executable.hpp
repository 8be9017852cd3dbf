#pragma once
// Where this executable lives: sweeps run their rows with it, and plot finds its Python
// package beside it.

#include <string>

namespace nefsim::cli {

/// The path of the running nefsim executable (/proc/self/exe); throws nefsim::Error naming
/// `command` when it cannot be read.
std::string self_executable(const std::string& command);

}  // namespace nefsim::cli
