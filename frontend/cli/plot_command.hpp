#pragma once
// `nefsim plot RUN_OR_SWEEP_DIR [--out DIR] [--format png|svg|pdf]`: the figures of a run or a
// sweep, drawn by the Python package nefsim_plot (frontend/plot/, installed beside the
// executable under share/nefsim/python) with Debian's matplotlib. The command finds the
// interpreter and the package and hands over to them; the package reads the folder, writes
// the figures and reports what it drew and skipped.

#include <optional>
#include <string>

namespace nefsim::cli {

struct PlotOptions {
  std::string dir;
  std::optional<std::string> out_dir;  // default DIR/figures
  std::string format = "png";
};

/// Replaces this process with the plotter; returns only by throwing nefsim::Error (no
/// interpreter, no package, a bad format, or exec failing).
int plot_command(const PlotOptions& opt);

}  // namespace nefsim::cli
