// nefsim: the command line. `nefsim COMMAND [options]`; each command parses its own options
// with Boost.program_options. Every error ends the process with one line on stderr and a
// non-zero exit code.

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <boost/program_options.hpp>

#include "map_command.hpp"
#include "models_command.hpp"
#include "nefsim/backends/backend.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"
#include "plot_command.hpp"
#include "run_command.hpp"
#include "sweep_command.hpp"

namespace po = boost::program_options;

namespace {

constexpr const char* kUsage =
    "nefsim: spiking neural networks in the Neural Engineering Framework\n"
    "\n"
    "usage: nefsim COMMAND [options]\n"
    "\n"
    "commands:\n"
    "  run MODEL.yaml   build and simulate a model file, print a summary, write probes\n"
    "  map MODEL.yaml   compile a model for Loihi: cores, axons, synapse memory, area, "
    "quantization\n"
    "  sweep SPEC.yaml  run a model over axes of values, seeds and backends; write a results "
    "table\n"
    "  plot DIR         draw the figures of a run or sweep folder (matplotlib)\n"
    "  models           list the node-model types (plants, controllers) and their parameters\n"
    "\n"
    "options:\n"
    "  -h [ --help ]    show this help (or `nefsim COMMAND --help`)\n"
    "  --version        print the version\n";

// Parses a command's options, those it does not list in its help (`unlisted`) and its one
// positional argument (named `what` in messages: MODEL.yaml, SPEC.yaml, RUN_OR_SWEEP_DIR) into
// vm["input"]; prints the help and returns false for --help.
bool parse_command(const std::string& command, const std::string& what,
                   const std::vector<std::string>& args, const po::options_description& opts,
                   po::variables_map& vm,
                   const po::options_description& unlisted = po::options_description()) {
  po::options_description hidden;
  hidden.add(unlisted);
  hidden.add_options()("input", po::value<std::string>());
  po::options_description all;
  all.add(opts).add(hidden);
  po::positional_options_description pos;
  pos.add("input", 1);
  po::store(po::command_line_parser(args).options(all).positional(pos).run(), vm);
  po::notify(vm);
  if (vm.count("help")) {
    std::cout << opts;
    return false;
  }
  if (!vm.count("input"))
    throw nefsim::Error(command + ": missing " + what + " (see `nefsim " + command + " --help`)");
  return true;
}

// A whole-number option, read from its text: Boost.program_options reads "-1" into an unsigned
// type as 2^64 - 1 without a word.
std::uint64_t whole_number(const po::variables_map& vm, const std::string& name,
                           std::uint64_t min) {
  const std::string text = vm[name].as<std::string>();
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || v < min)
    throw nefsim::Error("--" + name + " must be a whole number >= " + std::to_string(min) +
                        " (got " + text + ")");
  return v;
}

// The --set options, in the order given.
std::vector<nefsim::frontend::Override> overrides(const po::variables_map& vm) {
  std::vector<nefsim::frontend::Override> out;
  if (vm.count("set"))
    for (const auto& text : vm["set"].as<std::vector<std::string>>())
      out.push_back(nefsim::frontend::parse_override(text));
  return out;
}

int run_main(const std::vector<std::string>& args) {
  const std::string backends = "backend to run on: " + nefsim::join(nefsim::backend_names());
  po::options_description opts("nefsim run MODEL.yaml [options]");
  opts.add_options()("help,h", "show this help")("duration", po::value<double>(),
                                                 "simulated seconds (overrides the model file)")(
      "dt", po::value<double>(), "step in seconds (overrides the model file; default 0.001)")(
      "seed", po::value<std::string>(),
      "network seed, a whole number >= 0 (overrides the model file)")(
      "out", po::value<std::string>(), "write DIR/probes/<probe>.csv and DIR/summary.json")(
      "backend", po::value<std::string>()->default_value("reference"), backends.c_str())(
      "chip", po::value<std::string>(),
      "loihi backend: chip profile, loihi1 or a profile YAML file (default loihi1)")(
      "set", po::value<std::vector<std::string>>()->composing(),
      "KEY.PATH=VALUE: override a model value, e.g. ensembles.ctrl.n_neurons=16 (repeatable)")(
      "tdp", po::value<double>()->default_value(65.0),
      "CPU thermal design power in watts, for the CPU energy estimate")(
      "decoder-cache", po::value<std::string>(),
      "DIR: reuse decoders that earlier runs solved into DIR (a sweep passes one)")(
      "summary-only",
      "with --out: write summary.json (and the tuning curves) but no probe files (a sweep's rows)");
  // nefsim sweep's, not a user's: the row a run is, written into its summary.json.
  po::options_description unlisted;
  unlisted.add_options()("sweep-row", po::value<std::string>());
  po::variables_map vm;
  if (!parse_command("run", "MODEL.yaml", args, opts, vm, unlisted)) return 0;
  nefsim::cli::RunArguments o;
  o.model_path = vm["input"].as<std::string>();
  if (vm.count("duration")) o.duration = vm["duration"].as<double>();
  if (vm.count("dt")) o.dt = vm["dt"].as<double>();
  if (vm.count("seed")) o.seed = whole_number(vm, "seed", 0);
  if (vm.count("out")) o.out_dir = vm["out"].as<std::string>();
  o.backend = vm["backend"].as<std::string>();
  if (vm.count("chip")) o.chip = vm["chip"].as<std::string>();
  o.overrides = overrides(vm);
  o.tdp_watts = vm["tdp"].as<double>();
  if (vm.count("decoder-cache")) o.decoder_cache = vm["decoder-cache"].as<std::string>();
  o.probe_files = vm.count("summary-only") == 0;
  if (vm.count("sweep-row")) o.sweep_row = vm["sweep-row"].as<std::string>();
  return nefsim::cli::run_command(o);
}

int map_main(const std::vector<std::string>& args) {
  po::options_description opts("nefsim map MODEL.yaml [options]");
  opts.add_options()("help,h", "show this help")("json",
                                                 "print one JSON object instead of the table")(
      "chip", po::value<std::string>()->default_value("loihi1"),
      "chip profile: loihi1 or a profile YAML file")("dt", po::value<double>(),
                                                     "step in seconds (overrides the model file)")(
      "seed", po::value<std::string>(),
      "network seed, a whole number >= 0 (overrides the model file)")(
      "set", po::value<std::vector<std::string>>()->composing(),
      "KEY.PATH=VALUE: override a model value, e.g. ensembles.ctrl.n_neurons=16 (repeatable)");
  po::variables_map vm;
  if (!parse_command("map", "MODEL.yaml", args, opts, vm)) return 0;
  nefsim::cli::MapArguments o;
  o.model_path = vm["input"].as<std::string>();
  o.chip = vm["chip"].as<std::string>();
  o.json = vm.count("json") > 0;
  if (vm.count("dt")) o.dt = vm["dt"].as<double>();
  if (vm.count("seed")) o.seed = whole_number(vm, "seed", 0);
  o.overrides = overrides(vm);
  return nefsim::cli::map_command(o);
}

int sweep_main(const std::vector<std::string>& args) {
  po::options_description opts("nefsim sweep SPEC.yaml [options]");
  opts.add_options()("help,h", "show this help")(
      "jobs,j",
      po::value<std::string>()->default_value(
          std::to_string(std::max(1u, std::thread::hardware_concurrency()))),
      "rows run at once (each its own process; the numbers do not depend on it)")(
      "out", po::value<std::string>(),
      "write DIR/results.csv, results.md, results.json (default out/<spec name>)")(
      "list", "print the rows the spec expands to and run nothing")(
      "keep-runs", "keep each row's run folder, DIR/runs/<row>/ (summary.json, probes, log.txt)")(
      "timeout", po::value<double>(),
      "S: a row running longer than S seconds is killed and fails (overrides the spec's timeout)")(
      "restart",
      "run every row, even those an earlier sweep into DIR finished (by default they are kept)")(
      "allow-failures",
      "exit 0 even when rows failed (also the spec's allow_failures: true); otherwise 3");
  po::variables_map vm;
  if (!parse_command("sweep", "SPEC.yaml", args, opts, vm)) return 0;
  nefsim::cli::SweepArguments o;
  o.spec_path = vm["input"].as<std::string>();
  o.jobs = whole_number(vm, "jobs", 1);
  if (vm.count("out")) o.out_dir = vm["out"].as<std::string>();
  o.list = vm.count("list") > 0;
  o.keep_runs = vm.count("keep-runs") > 0;
  if (vm.count("timeout")) o.timeout_seconds = vm["timeout"].as<double>();
  o.restart = vm.count("restart") > 0;
  o.allow_failures = vm.count("allow-failures") > 0;
  return nefsim::cli::sweep_command(o);
}

int plot_main(const std::vector<std::string>& args) {
  po::options_description opts("nefsim plot RUN_OR_SWEEP_DIR [options]");
  opts.add_options()("help,h", "show this help")(
      "out", po::value<std::string>(),
      "write the figures to DIR (default RUN_OR_SWEEP_DIR/figures)")(
      "format", po::value<std::string>()->default_value("png"), "png, svg or pdf");
  po::variables_map vm;
  if (!parse_command("plot", "RUN_OR_SWEEP_DIR", args, opts, vm)) return 0;
  nefsim::cli::PlotOptions o;
  o.dir = vm["input"].as<std::string>();
  if (vm.count("out")) o.out_dir = vm["out"].as<std::string>();
  o.format = vm["format"].as<std::string>();
  return nefsim::cli::plot_command(o);
}

int models_main(const std::vector<std::string>& args) {
  po::options_description opts("nefsim models [options]");
  opts.add_options()("help,h", "show this help")(
      "update", po::value<std::string>(),
      "DOC: rewrite the node-model block of DOC (docs/model-files.md) instead of printing it");
  po::variables_map vm;
  po::store(po::command_line_parser(args).options(opts).run(), vm);
  po::notify(vm);
  if (vm.count("help")) {
    std::cout << opts;
    return 0;
  }
  std::optional<std::string> update_doc;
  if (vm.count("update")) update_doc = vm["update"].as<std::string>();
  return nefsim::cli::models_command(update_doc);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (args.empty() || args[0] == "-h" || args[0] == "--help") {
      std::cout << kUsage;
      return args.empty() ? 2 : 0;
    }
    if (args[0] == "--version") {
      std::cout << "nefsim " << NEFSIM_VERSION << "\n";
      return 0;
    }
    const std::string command = args[0];
    args.erase(args.begin());
    if (command == "run") return run_main(args);
    if (command == "map") return map_main(args);
    if (command == "sweep") return sweep_main(args);
    if (command == "plot") return plot_main(args);
    if (command == "models") return models_main(args);
    throw nefsim::Error("unknown command '" + command +
                        "' (commands: run, map, sweep, plot, models; see `nefsim --help`)");
  } catch (const po::error& e) {
    std::fprintf(stderr, "nefsim: error: %s\n", e.what());
  } catch (const nefsim::Error& e) {
    std::fprintf(stderr, "nefsim: error: %s\n", e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nefsim: internal error: %s\n", e.what());
  }
  return 1;
}
