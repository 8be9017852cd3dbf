#include "map_command.hpp"

#include <cstdio>
#include <string>

#include "nefsim/backends/loihi_report.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"
#include "nefsim/run/map.hpp"
#include "nefsim/run/report_json.hpp"
#include "run_command.hpp"

namespace nefsim::cli {
namespace {

std::string fraction(std::size_t used, double limit) {
  return std::to_string(used) + "/" + std::to_string(static_cast<std::size_t>(limit));
}

std::string percent(double f) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g%%", 100.0 * f);
  return buf;
}

std::string block_name(const loihi::BlockReport& b) {
  return b.pieces > 1 ? b.name + " " + std::to_string(b.piece) + "/" + std::to_string(b.pieces)
                      : b.name;
}

void print_text(const std::string& model, const loihi::MapReport& r) {
  std::printf("nefsim map %s on %s (mapped in %.3f s)\n", model.c_str(), r.chip.c_str(),
              r.map_seconds);
  std::printf("  %-40s %-10s %5s %14s %12s %13s %20s\n", "block", "object", "core", "compartments",
              "input axons", "output slots", "synapse bits");
  for (const auto& b : r.blocks)
    std::printf("  %-40s %-10s %5zu %14s %12s %13s %20s\n", block_name(b).c_str(), b.object.c_str(),
                b.core, fraction(b.compartments, r.compartments_per_core).c_str(),
                fraction(b.input_axons, r.input_axons_per_core).c_str(),
                fraction(b.output_axons, r.output_axon_slots_per_core).c_str(),
                fraction(b.synapse_bits, r.synapse_bits_per_core).c_str());
  std::printf(
      "  totals: %zu cores on %zu chip%s (%g cores each), %zu compartments, utilization %s (mean "
      "over cores)\n",
      r.cores, r.chips, r.chips == 1 ? "" : "s", r.cores_per_chip, r.compartments,
      percent(r.utilization).c_str());
  std::printf(
      "  area: theoretical %.4g mm^2 (%zu compartments / %g per mm^2), experimental %.4g mm^2 "
      "(%g mm^2 per core x %s x %zu cores)\n",
      r.area_theoretical_mm2, r.compartments, r.neuron_density_per_mm2, r.area_experimental_mm2,
      r.area_per_core_mm2, percent(r.utilization).c_str(), r.cores);
  std::printf("  weights (8-bit mantissa, per-synapse exponent):\n");
  for (const auto& s : r.synapses)
    std::printf(
        "    %s on %s: exponent %d, quantization rmse %.3g (%s of the largest weight %.4g)%s\n",
        s.label.c_str(), s.block.c_str(), s.weight_exponent, s.rmse,
        percent(s.max_abs > 0 ? s.rmse / s.max_abs : 0).c_str(), s.max_abs,
        s.zeroed ? (", " + std::to_string(s.zeroed) + " round to 0").c_str() : "");
  for (const auto& l : r.learning)
    std::printf(
        "  learning %s: %s on the chip's learning engine; readout scale %.4g, weight step %.3g "
        "(covers +-%.3g), "
        "trace increment %.4g per spike\n",
        l.label.c_str(), l.rule.c_str(), l.readout_scale, l.weight_step, l.weight_limit,
        l.trace_increment);
  if (!r.decoder_rmse.empty()) std::printf("  decoders solved against the chip's tuning curves:\n");
  for (const auto& [label, rmse] : r.decoder_rmse)
    std::printf("    %s: rmse %.4g\n", label.c_str(), rmse);
  for (const auto& w : r.warnings) std::printf("  warning: %s\n", w.c_str());
}

}  // namespace

int map_command(const MapArguments& opt) {
  const frontend::ModelFile file = load_model(opt.model_path, opt.overrides, opt.seed, opt.dt);
  const loihi::MapReport report = map(file.network, {file.run.dt, opt.chip});
  if (opt.json) std::printf("%s\n", map_json(opt.model_path, report).c_str());
  else print_text(opt.model_path, report);
  return 0;
}

}  // namespace nefsim::cli
