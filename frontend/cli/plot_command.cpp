#include "plot_command.hpp"

#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <vector>

#include "nefsim/core/errors.hpp"
#include "self_executable.hpp"

extern char** environ;

namespace nefsim::cli {
namespace {

namespace fs = std::filesystem;

// Debian's interpreter, where python3-matplotlib installs; the python3 first on PATH may be
// another without it. NEFSIM_PYTHON overrides.
std::string interpreter() {
  const char* env = std::getenv("NEFSIM_PYTHON");
  std::string python = env && *env ? env : "/usr/bin/python3";
  if (::access(python.c_str(), X_OK) != 0)
    throw Error("plot: no Python interpreter at '" + python +
                "'; install Debian's python3-matplotlib (apt-get install python3-matplotlib) or "
                "set NEFSIM_PYTHON");
  return python;
}

// The folder holding the nefsim_plot package: NEFSIM_PLOT_PATH, else share/nefsim/python beside
// the executable's bin/ (the build tree and an installed prefix have the same layout).
std::string package_folder() {
  if (const char* env = std::getenv("NEFSIM_PLOT_PATH"); env && *env) return env;
  const fs::path dir =
      fs::path(self_executable("plot")).parent_path().parent_path() / "share" / "nefsim" / "python";
  if (!fs::exists(dir / "nefsim_plot" / "__main__.py"))
    throw Error("plot: the nefsim_plot package is not at '" + dir.string() +
                "' (build the nefsim_plot target, install nefsim, or set NEFSIM_PLOT_PATH)");
  return dir.string();
}

}  // namespace

int plot_command(const PlotOptions& opt) {
  if (opt.format != "png" && opt.format != "svg" && opt.format != "pdf")
    throw Error("plot: --format must be png, svg or pdf (got '" + opt.format + "')");
  const std::string python = interpreter();
  const std::string folder = package_folder();

  std::vector<std::string> args{python, "-m", "nefsim_plot", opt.dir, "--format", opt.format};
  if (opt.out_dir) args.insert(args.end(), {"--out", *opt.out_dir});
  // The environment, with the package first on PYTHONPATH and a non-interactive backend.
  std::vector<std::string> env{"PYTHONPATH=" + folder, "MPLBACKEND=Agg"};
  for (char** e = environ; *e; ++e) {
    if (std::strncmp(*e, "PYTHONPATH=", 11) == 0) env[0] += ":" + std::string(*e + 11);
    else if (std::strncmp(*e, "MPLBACKEND=", 11) != 0) env.emplace_back(*e);
  }
  std::vector<char*> argv, envp;
  for (auto& a : args) argv.push_back(a.data());
  for (auto& e : env) envp.push_back(e.data());
  argv.push_back(nullptr);
  envp.push_back(nullptr);
  ::execve(python.c_str(), argv.data(), envp.data());
  throw Error("plot: cannot run '" + python + "': " + std::strerror(errno));
}

}  // namespace nefsim::cli
