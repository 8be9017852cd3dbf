#include <algorithm>
#include <cmath>
#include <memory>

#include "emulator.hpp"
#include "energy.hpp"
#include "loihi_backend.hpp"
#include "mapping.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"
#include "nefsim/core/memory.hpp"

namespace nefsim::loihi {
namespace {

// The chip's state between host steps: the emulator, the host's on/off spike encoders,
// the spike counts and the probes read from compartments.
template <class Emu>
class ChipRuntime {
 public:
  ChipRuntime(std::shared_ptr<const Mapping> m, const BuiltModel& model)
      : m_(std::move(m)),
        emu_(*m_),
        encoder_v_(2 * m_->chip.host_in_size, 0.0),
        ensemble_of_(emu_.size(), npos),
        readout_of_(emu_.size(), npos),
        spikes_(model.ensembles.size(), 0),
        readout_overflows_(m_->chip.readouts.size(), 0) {
    const ChipModel& chip = m_->chip;
    for (std::size_t b = 0; b < chip.blocks.size(); ++b)
      if (chip.blocks[b].ensemble != npos)
        for (std::size_t i = 0; i < chip.blocks[b].size(); ++i)
          ensemble_of_[emu_.compartment(b, i)] = chip.blocks[b].ensemble;
    for (std::size_t r = 0; r < chip.readouts.size(); ++r)
      if (chip.readouts[r].kind == Readout::Kind::decoded)
        for (std::size_t i = 0; i < 2 * chip.readouts[r].dims; ++i)
          readout_of_[emu_.compartment(chip.readouts[r].block, i)] = r;
    for (const StateProbe& sp : chip.state_probes) {
      const BuiltProbe& bp = model.probes[sp.probe];
      ProbeData d;
      d.name = bp.name;
      d.size = bp.size;
      d.sparse = bp.kind == BuiltProbe::Kind::spikes;
      probes_.push_back(std::move(d));
      until_sample_.push_back(bp.period_steps);
      period_.push_back(bp.period_steps);
      column_.emplace_back(emu_.size(), -1);
      for (std::size_t k = 0; k < sp.compartments.size(); ++k)
        column_.back()[emu_.compartment(sp.block, sp.compartments[k])] =
            static_cast<std::int32_t>(k);
    }
    for (const WeightProbe& wp : chip.weight_probes) {
      const BuiltProbe& bp = model.probes[wp.probe];
      ProbeData d;
      d.name = bp.name;
      d.size = bp.size;
      weight_probes_.push_back(std::move(d));
      weight_until_.push_back(bp.period_steps);
      weight_period_.push_back(bp.period_steps);
    }
  }

  void reserve(std::size_t steps) {
    // A probe keeps one sample per whole period.
    const auto samples = [&](std::size_t period) -> double {
      const std::size_t whole = (emu_.counters().steps + steps) / period;
      return static_cast<double>(whole);
    };
    double bytes = 0;
    for (std::size_t p = 0; p < probes_.size(); ++p)
      bytes += samples(period_[p]) * 8.0 * (1.0 + probes_[p].size);
    for (std::size_t p = 0; p < weight_probes_.size(); ++p)
      bytes += samples(weight_period_[p]) * 8.0 * (1.0 + weight_probes_[p].size);
    require_memory(bytes,
                   "recording the chip's probes for " + std::to_string(steps) + " more steps");
    for (std::size_t p = 0; p < probes_.size(); ++p)
      probes_[p].reserve((emu_.counters().steps + steps) / period_[p]);
    for (std::size_t p = 0; p < weight_probes_.size(); ++p)
      weight_probes_[p].reserve((emu_.counters().steps + steps) / weight_period_[p]);
  }

  // The chip node's output: each readout from the state of the last chip step.
  void read(std::span<double> out) const {
    const ChipModel& chip = m_->chip;
    for (const Readout& r : chip.readouts) {
      if (r.kind == Readout::Kind::decoded) {
        for (std::size_t k = 0; k < r.dims; ++k) {
          const std::size_t on = emu_.compartment(r.block, 2 * k), off = on + 1;
          out[r.slot + k] = r.scale * (emu_.voltage_value(on) - emu_.voltage_value(off));
        }
      } else {
        std::fill_n(out.begin() + static_cast<std::ptrdiff_t>(r.slot), r.dims, 0.0);
        const std::size_t first = emu_.compartment(r.block, 0);
        for (const std::uint32_t c : emu_.spiked())
          if (c >= first && c < first + r.dims) out[r.slot + (c - first)] = r.scale;
      }
    }
  }

  // The chip node's advance: the errors of this host step (after the host inputs) go to the
  // learning synapses, one chip step runs, then the host encodes this step's values into
  // spikes that the next chip step delivers.
  void advance(std::span<const double> in) {
    const std::size_t n_in = m_->chip.host_in_size;
    if (m_->chip.error_in_size > 0) emu_.set_errors(in.data() + n_in);
    emu_.step();
    // A readout compartment that reaches its threshold resets and reads 0 for that step.
    for (const std::uint32_t c : emu_.spiked()) {
      if (ensemble_of_[c] != npos) ++spikes_[ensemble_of_[c]];
      if (readout_of_[c] != npos) ++readout_overflows_[readout_of_[c]];
    }
    record();
    // On/off SpikingRectifiedLinear encoders at 1/dt (nengo-loihi's input neurons): each
    // step the on neuron integrates (1 + x) / 2 and the off neuron (1 - x) / 2, so one value
    // at the radius (x = 1) gives one spike a step. An axon carries one spike a step, so
    // beyond the radius the input saturates; those steps are counted.
    for (std::size_t j = 0; j < n_in; ++j) {
      const double x = in[j];
      if (std::abs(x) > 1.0) ++saturations_;
      for (int pol = 0; pol < 2; ++pol) {
        double& v = encoder_v_[2 * j + static_cast<std::size_t>(pol)];
        v += std::max(0.0, 0.5 * (1.0 + (pol == 0 ? x : -x)));
        if (v >= 1.0) {
          v -= std::floor(v);
          emu_.host_spike(2 * j + static_cast<std::size_t>(pol));
        }
      }
    }
  }

  const Emu& emulator() const { return emu_; }
  const std::vector<ProbeData>& probes() const { return probes_; }
  const std::vector<ProbeData>& weight_probes() const { return weight_probes_; }
  const std::vector<std::uint64_t>& spikes() const { return spikes_; }
  /// Per readout: steps on which one of its compartments crossed its threshold.
  const std::vector<std::uint64_t>& readout_overflows() const { return readout_overflows_; }
  std::uint64_t saturations() const { return saturations_; }

 private:
  void record() {
    const ChipModel& chip = m_->chip;
    const double t = static_cast<double>(emu_.counters().steps) * chip.dt;
    for (std::size_t p = 0; p < weight_probes_.size(); ++p) {
      if (--weight_until_[p] != 0) continue;
      weight_until_[p] = weight_period_[p];
      ProbeData& d = weight_probes_[p];
      d.t.push_back(t);
      const std::size_t at = d.values.size();
      d.values.resize(at + d.size);  // reserved: no allocation
      emu_.learned(chip.weight_probes[p].learning, d.values.data() + at);
    }
    for (std::size_t p = 0; p < probes_.size(); ++p) {
      if (--until_sample_[p] != 0) continue;
      until_sample_[p] = period_[p];
      ProbeData& d = probes_[p];
      const StateProbe& sp = chip.state_probes[p];
      d.t.push_back(t);
      if (!d.sparse) {
        for (const std::size_t i : sp.compartments) {
          const std::size_t c = emu_.compartment(sp.block, i);
          d.values.push_back(emu_.voltage_value(c));
        }
        continue;
      }
      const std::size_t first = d.index.size();
      for (const std::uint32_t c : emu_.spiked()) {
        const std::int32_t col = column_[p][c];
        if (col < 0) continue;
        d.index.push_back(static_cast<std::uint32_t>(col));
        d.nonzero.push_back(sp.spike_value);
      }
      std::sort(d.index.begin() + static_cast<std::ptrdiff_t>(first), d.index.end());
      d.row_start.push_back(d.index.size());
    }
  }

  std::shared_ptr<const Mapping> m_;
  Emu emu_;
  std::vector<double> encoder_v_;
  std::vector<std::size_t> ensemble_of_, readout_of_;
  std::vector<std::uint64_t> spikes_, readout_overflows_;
  std::vector<ProbeData> probes_;
  std::vector<std::size_t> until_sample_, period_;
  std::vector<std::vector<std::int32_t>> column_;
  std::vector<ProbeData> weight_probes_;
  std::vector<std::size_t> weight_until_, weight_period_;
  std::uint64_t saturations_ = 0;
};

// The chip as a host node. Its clones share the runtime: the host model holding it is
// private to one LoihiSimulator and compiled exactly once.
template <class Emu>
class ChipNode final : public NodeModel {
 public:
  ChipNode(std::shared_ptr<ChipRuntime<Emu>> rt, std::size_t in, std::size_t out)
      : rt_(std::move(rt)), in_(in), out_(out) {}
  std::size_t size_in() const override { return in_; }
  std::size_t size_out() const override { return out_; }
  bool direct_feedthrough() const override { return false; }
  void output(double, std::span<const double>, std::span<double> out) override { rt_->read(out); }
  void advance(double, std::span<const double> in) override { rt_->advance(in); }
  std::unique_ptr<NodeModel> clone() const override { return std::make_unique<ChipNode>(*this); }
  std::string describe() const override { return "loihi chip"; }

 private:
  std::shared_ptr<ChipRuntime<Emu>> rt_;
  std::size_t in_, out_;
};

template <class Emu>
class LoihiSimulator final : public Simulator {
 public:
  LoihiSimulator(const BuiltModel& model, const ChipProfile& profile)
      : mapping_(std::make_shared<const Mapping>(map_model(model, profile))),
        runtime_(std::make_shared<ChipRuntime<Emu>>(mapping_, model)),
        dt_(model.dt) {
    const ChipModel& chip = mapping_->chip;
    BuiltModel host = chip.host;
    host.nodes[chip.chip_node].model = std::make_shared<ChipNode<Emu>>(
        runtime_, chip.host_in_size + chip.error_in_size, chip.host_out_size);
    host_ = backend("reference").compile(host);
    merged_.resize(model.probes.size());
    for (std::size_t p = 0; p < model.probes.size(); ++p) merged_[p].name = model.probes[p].name;
    merge();
  }

  void run_steps(std::size_t n) override {
    runtime_->reserve(n);
    try {
      host_->run_steps(n);
    } catch (const Error&) {
      merge();
      throw;
    }
    merge();
  }
  std::size_t steps() const override { return host_->steps(); }
  double dt() const override { return dt_; }
  const std::vector<ProbeData>& probe_data() const override { return merged_; }
  std::vector<ProbeData> release_probe_data() override { return std::move(merged_); }
  std::vector<std::uint64_t> spike_counts() const override { return runtime_->spikes(); }

  std::vector<std::pair<std::string, double>> backend_metrics() const override {
    const Mapping& m = *mapping_;
    const ChipCounters& c = runtime_->emulator().counters();
    const EnergyEstimate e = estimate_energy(m.profile, c);
    const auto d = [](std::uint64_t v) { return static_cast<double>(v); };
    const double steps = std::max<double>(1.0, d(c.steps));
    std::vector<std::pair<std::string, double>> figures{
        {"cores", d(m.cores)},
        {"chips", d(m.chips)},
        {"compartments", d(m.compartments())},
        {"utilization", m.utilization()},
        {"synaptic_ops", d(c.synaptic_ops)},
        {"neuron_updates", d(c.active_updates + c.idle_updates)},
        {"active_updates", d(c.active_updates)},
        {"idle_updates", d(c.idle_updates)},
        {"spikes", d(c.spikes)},
        {"host_spikes", d(c.host_spikes)},
        {"routes_within_tile", d(c.routes_within_tile)},
        {"tile_hops", d(c.hops_east_west + c.hops_north_south)},
        {"routes_between_chips", d(c.routes_between_chips)},
        {"energy_total_uj", e.total_pj() * 1e-6},
        {"energy_per_inference_uj", e.total_pj() * 1e-6 / steps},
        {"area_theoretical_mm2", m.area_theoretical_mm2()},
        {"area_experimental_mm2", m.area_experimental_mm2()},
        {"host_input_saturations", d(runtime_->saturations())}};
    const PesLearning& learning = runtime_->emulator().learning();
    if (!learning.empty()) {
      figures.emplace_back("pes_error_clips", d(learning.error_clips()));
      figures.emplace_back("pes_trace_clips", d(learning.trace_clips()));
    }
    return figures;
  }

  const std::vector<std::optional<SolveReport>>* decoder_solves() const override {
    return &mapping_->chip.solves;
  }
  NeuronTuning tuning(std::size_t ensemble) const override {
    return mapping_->chip.tuning.at(ensemble);
  }

  std::vector<std::string> warnings() const override {
    std::vector<std::string> w = mapping_->warnings;
    const auto& emu = runtime_->emulator();
    if (emu.learning().error_clips() > 0)
      w.push_back(std::to_string(emu.learning().error_clips()) +
                  " PES error values beyond +-1.27 were clipped (the chip sends round(100 e) in 8 "
                  "bits); scale the "
                  "error connection down and the learning rate up by the same factor");
    if (emu.learning().trace_clips() > 0)
      w.push_back(std::to_string(emu.learning().trace_clips()) +
                  " PES traces hit the chip's 7-bit limit (127); lower the learning rate");
    if (emu.learning().weight_clips() > 0)
      w.push_back(std::to_string(emu.learning().weight_clips()) +
                  " learned weights hit the 8-bit mantissa's limit, so the learned value cannot "
                  "grow further; "
                  "`nefsim map` shows each learning synapse's range (keep the learned value within "
                  "about twice "
                  "its readout scale)");
    const ChipModel& chip = mapping_->chip;
    for (std::size_t r = 0; r < chip.readouts.size(); ++r)
      if (runtime_->readout_overflows()[r] > 0)
        w.push_back(
            chip.readouts[r].label + ": on " + std::to_string(runtime_->readout_overflows()[r]) +
            " steps a compartment crossed its threshold and read 0 (a step's value beyond " +
            format_number(kReadoutThreshold * chip.readouts[r].scale) +
            "); the decoded value exceeds its "
            "readout scale " +
            format_number(chip.readouts[r].scale) + " by far");
    if (runtime_->saturations() > 0)
      w.push_back(std::to_string(runtime_->saturations()) +
                  " host input values beyond the post ensemble's radius saturated the on/off spike "
                  "encoders "
                  "(one spike per step at most); raise that ensemble's radius");
    return w;
  }

 private:
  // The probes in the model's order: host-recorded ones from the host simulator, state
  // probes from the chip.
  void merge() {
    const ChipModel& chip = mapping_->chip;
    const auto& host = host_->probe_data();
    for (std::size_t p = 0; p < merged_.size(); ++p)
      if (chip.host_probe_of[p] != npos) merged_[p] = host[chip.host_probe_of[p]];
    for (std::size_t s = 0; s < chip.state_probes.size(); ++s)
      merged_[chip.state_probes[s].probe] = runtime_->probes()[s];
    for (std::size_t s = 0; s < chip.weight_probes.size(); ++s)
      merged_[chip.weight_probes[s].probe] = runtime_->weight_probes()[s];
  }

  std::shared_ptr<const Mapping> mapping_;
  std::shared_ptr<ChipRuntime<Emu>> runtime_;
  std::unique_ptr<Simulator> host_;
  std::vector<ProbeData> merged_;
  double dt_;
};

}  // namespace

std::unique_ptr<Simulator> LoihiBackend::compile(const BuiltModel& model,
                                                 const BackendOptions& options) const {
  const ChipProfile profile = load_chip_profile(options.chip.empty() ? "loihi1" : options.chip);
  if (float_model_) return std::make_unique<LoihiSimulator<FloatEmulator>>(model, profile);
  return std::make_unique<LoihiSimulator<Emulator>>(model, profile);
}

}  // namespace nefsim::loihi
