#include "nefsim/models/spike_encoder.hpp"

#include <cmath>
#include <vector>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"

namespace nefsim::models {
namespace {

class SpikeEncoder final : public NodeModel {
 public:
  SpikeEncoder(std::size_t size, double rate) : rate_(rate), phase_(size, 0.0) {}
  std::size_t size_in() const override { return phase_.size(); }
  std::size_t size_out() const override { return phase_.size(); }
  bool direct_feedthrough() const override { return true; }

  // The step's length is the time since the previous step (the simulator's dt), so the model
  // needs no dt of its own. output() only reads the phase; advance() commits it.
  void output(double t, std::span<const double> in, std::span<double> out) override {
    const double dt = t - t_last_;
    for (std::size_t i = 0; i < phase_.size(); ++i)
      out[i] = dt > 0 ? spikes(i, in[i], dt) / dt : 0.0;
  }
  void advance(double t, std::span<const double> in) override {
    const double dt = t - t_last_;
    if (!(dt > 0)) return;  // no time has passed: nothing to integrate
    for (std::size_t i = 0; i < phase_.size(); ++i)
      phase_[i] += rate_ * in[i] * dt - spikes(i, in[i], dt);
    t_last_ = t;
  }
  std::unique_ptr<NodeModel> clone() const override {
    return std::make_unique<SpikeEncoder>(phase_.size(), rate_);
  }
  std::string describe() const override {
    return "spike_encoder(size=" + std::to_string(phase_.size()) +
           ", rate=" + format_number(rate_) + ")";
  }

 private:
  // Signed spikes this step: the whole part of the phase after integrating the input.
  double spikes(std::size_t i, double x, double dt) const {
    return std::trunc(phase_[i] + rate_ * x * dt);
  }

  double rate_;
  std::vector<double> phase_;
  double t_last_ = 0.0;
};

NodeModelPtr make_spike_encoder(const ParamValues& p, const NodeResolver&) {
  const long long size = p.integer("size");
  if (size < 1) p.fail("size", "must be >= 1 (got " + std::to_string(size) + ")");
  return spike_encoder_node(static_cast<std::size_t>(size), p.positive("rate"));
}

}  // namespace

NodeModelPtr spike_encoder_node(std::size_t size, double rate) {
  if (size < 1) throw ValidationError("spike_encoder", "size", "must be >= 1");
  if (!(std::isfinite(rate) && rate > 0))
    throw ValidationError("spike_encoder", "rate", "must be > 0 (got " + format_number(rate) + ")");
  return std::make_shared<SpikeEncoder>(size, rate);
}

NodeModelType spike_encoder_node_type() {
  using K = ParamKind;
  return node_model_type(
      "spike_encoder",
      "rate-codes each input x as a regular train of rate * |x| spikes per second of sign(x) / dt",
      {{"size", K::integer, Default{1LL}, "values encoded"},
       {"rate", K::number, true, "spikes per second per unit of input, Hz"}},
      &make_spike_encoder);
}

}  // namespace nefsim::models
