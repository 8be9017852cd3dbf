#pragma once
// `nefsim sweep SPEC.yaml [--jobs N] [--out DIR] [--list] [--keep-runs]`: runs every row of a
// sweep spec through the library's sweep (nefsim/run/sweep.hpp) and prints what it wrote.

#include <cstddef>
#include <optional>
#include <string>

namespace nefsim::cli {

struct SweepArguments {
  std::string spec_path;
  std::size_t jobs = 1;
  std::optional<std::string> out_dir;  // default: out/<spec name>
  bool list = false;                   // print the rows, run nothing
  bool keep_runs = false;              // keep DIR/runs/<row> (also the spec's keep_runs)
};

int sweep_command(const SweepArguments& arguments);

}  // namespace nefsim::cli
