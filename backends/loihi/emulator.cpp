#include "emulator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace nefsim::loihi {
namespace {

// Two's-complement wrap of x into [-2^bits, 2^bits).
inline std::int64_t wrap(std::int64_t x, int bits) {
  const std::int64_t span = std::int64_t{1} << (bits + 1), half = std::int64_t{1} << bits;
  std::int64_t r = (x + half) % span;
  if (r < 0) r += span;
  return r - half;
}

// sign(x) floor(|x| retain / 4096): the decay rounds toward zero.
inline std::int64_t decay(std::int64_t x, std::int64_t retain) {
  const std::int64_t m = (std::abs(x) * retain) >> 12;
  return x < 0 ? -m : m;
}

}  // namespace

EmulatorBase::EmulatorBase(const Mapping& m, bool integer)
    : routes_(build_routes(m)), learning_(m, routes_, integer) {
  spiked_.reserve(size());
  spiked_next_.reserve(size());
  host_pending_.reserve(2 * m.chip.host_in_size);
  host_now_.reserve(2 * m.chip.host_in_size);
}

void EmulatorBase::begin_step() {
  host_now_.swap(host_pending_);
  host_pending_.clear();
  spiked_next_.clear();
}

void EmulatorBase::end_step(std::uint64_t active) {
  spiked_.swap(spiked_next_);
  host_now_.clear();
  counters_.spikes += spiked_.size();
  counters_.active_updates += active;
  counters_.idle_updates += size() - active;
  ++counters_.steps;
}

Emulator::Emulator(const Mapping& m) : EmulatorBase(m, true) {
  const std::size_t n = size();
  u_.assign(n, 0);
  v_.assign(n, 0);
  refract_.assign(n, 0);
  q_.assign(n, 0);
  bias_.assign(n, 0);
  v_scale_.assign(n, 1.0);
  weights_.resize(routes_.pool_size);
  for (std::size_t p = 0; p < m.pieces.size(); ++p) {
    const Piece& pc = m.pieces[p];
    const DiscretePiece& d = m.pieces[p].discrete;
    PieceParams pp{};
    pp.begin = static_cast<std::uint32_t>(compartment(pc.block, pc.first));
    pp.end = static_cast<std::uint32_t>(pp.begin + pc.count);
    pp.retain_u = 4096 - 1 - d.decay_u;
    pp.retain_v = 4096 - d.decay_v;
    pp.vth = d.vth;
    pp.vmin = d.vmin;
    pp.vmax = d.vmax;
    pp.refract_delay = d.refract_delay;
    pieces_.push_back(pp);
    for (std::size_t i = 0; i < pc.count; ++i) {
      bias_[pp.begin + i] = d.bias[i];
      v_scale_[pp.begin + i] = d.v_scale;
    }
    for (std::size_t s = 0; s < d.synapses.size(); ++s)
      std::copy(d.synapses[s].weights.begin(), d.synapses[s].weights.end(),
                weights_.begin() + static_cast<std::ptrdiff_t>(routes_.synapse_offset[p][s]));
  }
}

void Emulator::step() {
  begin_step();
  std::fill(q_.begin(), q_.end(), 0);
  deliver_spikes(routes_, spiked_, host_now_, weights_.data(), q_.data(), counters_);
  if (!learning_.empty()) learning_.step(counters_.steps + 1, spiked_, weights_.data());
  std::uint64_t active = 0;
  for (const PieceParams& p : pieces_) {
    for (std::uint32_t i = p.begin; i < p.end; ++i) {
      const std::int64_t q = wrap(q_[i], 21);
      active += (q != 0) | (u_[i] != 0) | (v_[i] != 0);
      const std::int64_t u = wrap(decay(u_[i], p.retain_u) + q, 23);
      const std::int64_t u2 = wrap(u + bias_[i], 23);
      std::int64_t v = decay(v_[i], p.retain_v) + u2;
      v = std::clamp<std::int64_t>(v, p.vmin, p.vmax);
      if (refract_[i] > 0) v = 0;
      if (v > p.vth) {
        v = 0;
        refract_[i] = p.refract_delay;
        spiked_next_.push_back(i);
      }
      if (refract_[i] > 0) --refract_[i];
      u_[i] = static_cast<std::int32_t>(u);
      v_[i] = static_cast<std::int32_t>(v);
    }
  }
  end_step(active);
}

FloatEmulator::FloatEmulator(const Mapping& m) : EmulatorBase(m, false) {
  const std::size_t n = size();
  u_.assign(n, 0.0);
  v_.assign(n, 0.0);
  q_.assign(n, 0.0);
  bias_.assign(n, 0.0);
  refract_.assign(n, 0);
  weights_.resize(routes_.pool_size);
  const double dt = m.chip.dt;
  const auto ideal = [&](double tau) { return tau > 0 ? -std::expm1(-dt / tau) : 1.0; };
  for (std::size_t p = 0; p < m.pieces.size(); ++p) {
    const Piece& pc = m.pieces[p];
    const Block& b = m.chip.blocks[pc.block];
    PieceParams pp{};
    pp.begin = static_cast<std::uint32_t>(compartment(pc.block, pc.first));
    pp.end = static_cast<std::uint32_t>(pp.begin + pc.count);
    pp.gain_u = ideal(b.tau_s);
    pp.retain_u = 1.0 - pp.gain_u;
    pp.vth = b.vth;
    pp.refract_delay = m.pieces[p].discrete.refract_delay;
    switch (b.kind) {
      case CompartmentKind::lif:
        pp.gain_v = ideal(b.tau_rc);
        pp.retain_v = 1.0 - pp.gain_v;
        break;
      case CompartmentKind::integrate_and_fire:
        pp.gain_v = dt;
        pp.retain_v = 1.0;
        break;
      case CompartmentKind::nonspiking:
        pp.gain_v = 1.0;
        pp.retain_v = 0.0;
        break;
    }
    pieces_.push_back(pp);
    for (std::size_t i = 0; i < pc.count; ++i)
      bias_[pp.begin + i] = b.bias[static_cast<Eigen::Index>(pc.first + i)];
    for (std::size_t s = 0; s < b.synapses.size(); ++s) {
      const Eigen::MatrixXd& W = b.synapses[s].weights;
      double* out = weights_.data() + routes_.synapse_offset[p][s];
      for (Eigen::Index r = 0; r < W.rows(); ++r)
        for (std::size_t c = 0; c < pc.count; ++c)
          *out++ = W(r, static_cast<Eigen::Index>(pc.first + c));
    }
  }
}

void FloatEmulator::step() {
  begin_step();
  std::fill(q_.begin(), q_.end(), 0.0);
  deliver_spikes(routes_, spiked_, host_now_, weights_.data(), q_.data(), counters_);
  if (!learning_.empty()) learning_.step(counters_.steps + 1, spiked_, weights_.data());
  std::uint64_t active = 0;
  for (const PieceParams& p : pieces_) {
    for (std::uint32_t i = p.begin; i < p.end; ++i) {
      active += (q_[i] != 0) | (u_[i] != 0) | (v_[i] != 0);
      u_[i] = p.retain_u * u_[i] + p.gain_u * q_[i];
      double v = std::max(0.0, p.retain_v * v_[i] + p.gain_v * (u_[i] + bias_[i]));
      if (refract_[i] > 0) v = 0.0;
      if (v > p.vth) {
        v = 0.0;
        refract_[i] = p.refract_delay;
        spiked_next_.push_back(i);
      }
      if (refract_[i] > 0) --refract_[i];
      v_[i] = v;
    }
  }
  end_step(active);
}

}  // namespace nefsim::loihi
