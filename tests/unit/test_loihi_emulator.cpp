// The Loihi integer emulator (backends/loihi/emulator.hpp) on a hand-built Mapping, against
// a plain int64 re-implementation of loihi.md §2 written here, and against values traced by
// hand; and the chip's LIF rate model (loihi_rates.hpp).

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "loihi/discretize.hpp"
#include "loihi/emulator.hpp"
#include "loihi/loihi_rates.hpp"
#include "loihi/mapping.hpp"

namespace nefsim::loihi {
namespace {

using i64 = std::int64_t;
constexpr std::int32_t kV = (1 << 23) - 1;  // vmax, and the "never fires" threshold

// ---- The reference: loihi.md §2, literally ------------------------------------------------

// Two's-complement wrap into [-2^b, 2^b): keep the low b+1 bits, then sign-extend.
i64 wrap_b(i64 x, int b) {
  const i64 low = x & ((i64{1} << (b + 1)) - 1);
  return low >= (i64{1} << b) ? low - (i64{1} << (b + 1)) : low;
}
// sign(x) floor(|x| (4096 - off - d) / 4096).
i64 floor_decay(i64 x, int d, int off) {
  const i64 m = (x < 0 ? -x : x) * (4096 - off - d) / 4096;
  return x < 0 ? -m : m;
}

struct Params {
  int decay_u, decay_v, refract_delay;
  std::int32_t vth, vmin, vmax;
  std::vector<std::int32_t> bias;  // one per compartment
};
struct Edge {
  std::size_t from, to;  // global compartment (or host axon) -> global compartment
  std::int32_t w;
};

struct Reference {
  std::vector<const Params*> p;  // per compartment
  std::vector<std::int32_t> bias;
  std::vector<Edge> edges, host_edges;
  std::vector<i64> u, v;
  std::vector<int> refr;
  std::vector<bool> spiked;
  std::uint64_t synaptic_ops = 0, spikes = 0;

  void add_block(const Params& prm) {
    for (std::int32_t b : prm.bias) {
      p.push_back(&prm);
      bias.push_back(b);
    }
    u.resize(p.size(), 0);
    v.resize(p.size(), 0);
    refr.resize(p.size(), 0);
    spiked.resize(p.size(), false);
  }

  void step(const std::vector<std::size_t>& host_axons) {
    const std::size_t n = p.size();
    std::vector<i64> q(n, 0);
    for (const Edge& e : edges)
      if (spiked[e.from]) {
        q[e.to] += e.w;
        ++synaptic_ops;
      }
    for (std::size_t a : host_axons)
      for (const Edge& e : host_edges)
        if (e.from == a) {
          q[e.to] += e.w;
          ++synaptic_ops;
        }
    for (std::size_t i = 0; i < n; ++i) {
      const Params& c = *p[i];
      q[i] = wrap_b(q[i], 21);
      u[i] = wrap_b(floor_decay(u[i], c.decay_u, 1) + q[i], 23);
      const i64 u2 = wrap_b(u[i] + bias[i], 23);
      v[i] = floor_decay(v[i], c.decay_v, 0) + u2;
      v[i] = std::min<i64>(std::max<i64>(v[i], c.vmin), c.vmax);
      if (refr[i] > 0) v[i] = 0;
      spiked[i] = v[i] > c.vth;
      if (spiked[i]) {
        v[i] = 0;
        refr[i] = c.refract_delay;
        ++spikes;
      }
      if (refr[i] > 0) --refr[i];
    }
  }
};

// ---- The hand-built network ---------------------------------------------------------------
//
// Block 0 "drive" (compartment 0): decay_v 0 (v keeps all of itself), bias 64, vth 256,
//   refract_delay 1 (no hold). v = 64, 128, 192, 256 (== vth: no spike), 320 > 256: spikes at
//   steps 5, 10, 15, ...
// Block 1 "refr" (compartment 1): the same with refract_delay 3: spike at 5, v held at 0 on
//   steps 6 and 7 (counter 3 -> 2 -> 1 -> 0), then 64 (8), ..., 256 (11), spike at 12; period 7.
// Block 2 "target" (compartments 2, 3): decay_u 1023 (u keeps 4096 - 1 - 1023 = 3072 / 4096 =
//   3/4), decay_v 1024 (also 3/4), bias 0, vmin -vmax, never fires. Row 0 of its synapse,
//   [1001, -1001], is driven by "drive".
// Block 3 "wrap" (compartment 4): decay_u 0 (u keeps 4095/4096), decay_v 4095, never fires,
//   vmin -vmax. Host input 0: on row [2^21 - 1], off row [2^21 + 5] (wraps in q).
// Block 4 "edges" (compartments 5, 6): decay_u 4094 (u keeps 1/4096), decay_v 0, biases
//   [2^23 - 1, 2^22], never fires (vth = vmax). Row 0 of its synapse, [1, 0], is driven by
//   "drive".
struct HandNet {
  std::vector<Params> params;
  Mapping m;
  Reference ref;

  HandNet() {
    params.reserve(5);
    params.push_back({4094, 0, 1, 256, 0, kV, {64}});
    params.push_back({4094, 0, 3, 256, 0, kV, {64}});
    params.push_back({1023, 1024, 1, kV, -kV, kV, {0, 0}});
    params.push_back({0, 4095, 1, kV, -kV, kV, {0}});
    params.push_back({4094, 0, 1, kV, -kV, kV, {(1 << 23) - 1, 1 << 22}});
    // Per block, the rows of its one synapse (none for the first two).
    const std::vector<std::vector<std::vector<std::int32_t>>> rows_of = {
        {}, {}, {{1001, -1001}}, {{(1 << 21) - 1}, {(1 << 21) + 5}}, {{1, 0}}};

    m.chip.dt = 0.001;
    m.block_first_piece.push_back(0);
    for (std::size_t b = 0; b < params.size(); ++b) {
      const Params& prm = params[b];
      const std::size_t n = prm.bias.size();
      Block blk;
      blk.name = blk.object = "b" + std::to_string(b);
      blk.kind = CompartmentKind::integrate_and_fire;
      blk.bias = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
      DiscretePiece d;
      d.decay_u = prm.decay_u;
      d.decay_v = prm.decay_v;
      d.refract_delay = prm.refract_delay;
      d.vth = prm.vth;
      d.vmin = prm.vmin;
      d.vmax = prm.vmax;
      d.bias = prm.bias;
      const auto& rows = rows_of[b];
      if (!rows.empty()) {
        DiscreteSynapse ds;
        Eigen::MatrixXd w(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(n));
        for (std::size_t r = 0; r < rows.size(); ++r)
          for (std::size_t c = 0; c < n; ++c) {
            ds.weights.push_back(rows[r][c]);
            w(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = rows[r][c];
          }
        blk.synapses.push_back({"s", npos, w});
        d.synapses.push_back(std::move(ds));
      }
      m.chip.blocks.push_back(std::move(blk));
      MappedPiece piece{{b, 0, n, 0, 1}, {n, 0, 0, 0}, std::move(d), b};
      m.pieces.push_back(std::move(piece));
      m.block_first_piece.push_back(m.pieces.size());
      ref.add_block(prm);
    }
    m.cores = params.size();
    m.chips = 1;
    m.chip.axons.push_back({0, 2, 0, {0}});  // drive -> target, row 0
    m.chip.axons.push_back({0, 4, 0, {0}});  // drive -> edges, row 0
    m.chip.inputs.push_back({"host", 0, 1, 3, 0});
    m.chip.host_in_size = 1;
    ref.edges = {{0, 2, 1001}, {0, 3, -1001}, {0, 5, 1}, {0, 6, 0}};
    ref.host_edges = {{0, 4, (1 << 21) - 1}, {1, 4, (1 << 21) + 5}};
  }
};

// Host spikes before step t (delivered in it): the on axon on steps 1..7, the off axon on
// step 9, then a mixed pattern.
std::vector<std::size_t> host_schedule(int t) {
  std::vector<std::size_t> a;
  if (t <= 7 || (t >= 20 && t % 3 == 0)) a.push_back(0);
  if (t == 9 || (t >= 20 && t % 5 == 0)) a.push_back(1);
  return a;
}

TEST(LoihiEmulator, MatchesThePlainIntegerReferenceEveryStep) {
  HandNet net;
  Emulator emu(net.m);
  ASSERT_EQ(emu.size(), 7u);
  for (int t = 1; t <= 300; ++t) {
    const auto host = host_schedule(t);
    for (std::size_t a : host) emu.host_spike(a);
    emu.step();
    net.ref.step(host);
    std::vector<std::uint32_t> expect_spiked;
    for (std::size_t i = 0; i < 7; ++i) {
      ASSERT_EQ(emu.current(i), net.ref.u[i]) << "u of compartment " << i << " at step " << t;
      ASSERT_EQ(emu.voltage(i), net.ref.v[i]) << "v of compartment " << i << " at step " << t;
      if (net.ref.spiked[i]) expect_spiked.push_back(static_cast<std::uint32_t>(i));
    }
    ASSERT_EQ(emu.spiked(), expect_spiked) << "step " << t;
  }
  EXPECT_EQ(emu.counters().steps, 300u);
  EXPECT_EQ(emu.counters().spikes, net.ref.spikes);
  EXPECT_EQ(emu.counters().synaptic_ops, net.ref.synaptic_ops);
  // drive fires every 5 steps (60) and refr every 7 from step 5 (5, 12, ..., 299: 43).
  EXPECT_EQ(net.ref.spikes, 60u + 43u);
}

TEST(LoihiEmulator, HandTrace) {
  HandNet net;
  Emulator emu(net.m);
  std::vector<std::vector<i64>> u(31), v(31);
  std::vector<std::vector<std::uint32_t>> spikes(31);
  for (int t = 1; t <= 30; ++t) {
    for (std::size_t a : host_schedule(t)) emu.host_spike(a);
    emu.step();
    for (std::size_t i = 0; i < 7; ++i) {
      u[t].push_back(emu.current(i));
      v[t].push_back(emu.voltage(i));
    }
    spikes[t] = emu.spiked();
  }
  const auto fired = [&](int t, std::uint32_t c) {
    for (std::uint32_t s : spikes[t])
      if (s == c) return true;
    return false;
  };

  // Strict threshold: drive's v reaches exactly vth = 256 at step 4 and does not fire; it
  // fires at 5 (320) with v reset to 0, and again at 10, 15.
  EXPECT_EQ(v[4][0], 256);
  EXPECT_FALSE(fired(4, 0));
  for (int t : {5, 10, 15, 20, 25, 30}) {
    EXPECT_TRUE(fired(t, 0)) << t;
    EXPECT_EQ(v[t][0], 0) << t;
  }
  EXPECT_EQ(v[6][0], 64);  // refract_delay 1: no held step
  for (int t = 1; t <= 30; ++t) EXPECT_EQ(fired(t, 0), t % 5 == 0) << t;

  // Refractory: refr fires at 5, holds v at 0 on 6 and 7 although its bias is 64, counts
  // 64 at 8 .. 256 at 11 (no spike), fires at 12, 19, 26.
  EXPECT_EQ(v[6][1], 0);
  EXPECT_EQ(v[7][1], 0);
  EXPECT_EQ(v[8][1], 64);
  EXPECT_EQ(v[11][1], 256);
  for (int t = 1; t <= 30; ++t)
    EXPECT_EQ(fired(t, 1), t == 5 || t == 12 || t == 19 || t == 26) << t;

  // Delivery one step late, and the decay toward zero: drive's spike at 5 reaches target at 6.
  // u keeps 3072/4096: 1001 -> floor(750.75) = 750 -> floor(562.5) = 562 -> floor(421.5) = 421
  // -> floor(315.75) = 315; at 11 the spike of 10 adds again: floor(236.25) + 1001 = 1237. The
  // negative compartment mirrors it exactly (a floor toward -inf would give -751, -564, ...).
  EXPECT_EQ(u[5][2], 0);
  const i64 pos[] = {1001, 750, 562, 421, 315, 1237};
  for (int k = 0; k < 6; ++k) {
    EXPECT_EQ(u[6 + k][2], pos[k]) << 6 + k;
    EXPECT_EQ(u[6 + k][3], -pos[k]) << 6 + k;
  }
  // v keeps 3/4 too and adds u: 1001, floor(750.75) + 750 = 1500, 1125 + 562 = 1687; and negative,
  // below 0 since this block's vmin is -vmax.
  EXPECT_EQ(v[6][2], 1001);
  EXPECT_EQ(v[7][2], 1500);
  EXPECT_EQ(v[8][2], 1687);
  EXPECT_EQ(v[8][3], -1687);

  // Wrap-around of u: q = 2^21 - 1 = 2097151 each of steps 1..7, u keeps 4095/4096 (floor):
  //   u1 = 2097151
  //   u2 = floor(2097151 x 4095/4096 = 2096639.0002) + 2097151 = 4193790
  //   u3 = floor(4192766.13) + 2097151 = 6289917
  //   u4 = floor(6288381.38) + 2097151 = 8385532  (< 2^23 = 8388608)
  //   u5 = floor(8383484.75) + 2097151 = 10480635 -> wrap23: 10480635 - 2^24 = -6296581
  //   u6 = -floor(6295043.75) + 2097151 = -4197892
  //   u7 = -floor(4196867.11) + 2097151 = -2099716
  //   u8 = -floor(2099203.37) = -2099203  (no input)
  // Step 9, the off row 2^21 + 5 wraps in q to 2097157 - 2^22 = -2097147:
  //   u9 = -floor(2098690.50) - 2097147 = -4195837
  const i64 wrapped[] = {2097151,  4193790,  6289917,  8385532, -6296581,
                         -4197892, -2099716, -2099203, -4195837};
  for (int k = 0; k < 9; ++k) EXPECT_EQ(u[1 + k][4], wrapped[k]) << 1 + k;
  // v (decay 4095: keeps floor(|v| / 4096)) follows u: v1 = 2097151, v2 = 511 + 4193790 =
  // 4194301, v3 = 1023 + 6289917 = 6290940, v4 = 1535 + 8385532 = 8387067, v5 = floor(8387067 /
  // 4096 = 2047.6) - 6296581 = -6294534.
  EXPECT_EQ(v[4][4], 8387067);
  EXPECT_EQ(v[5][4], 2047 - 6296581);

  // u + bias wraps too, and v is clipped: compartment 5 has bias 2^23 - 1; from step 1 v =
  // 8388607 = vmax (then 2 x that, clipped); it never fires since v > vth = vmax is never true.
  EXPECT_EQ(v[1][5], kV);
  EXPECT_EQ(v[5][5], kV);
  // At step 6 u = 1 (drive's spike of 5, weight 1): u2 = wrap23(2^23) = -2^23, v = 8388607 -
  // 8388608 = -1.
  EXPECT_EQ(u[6][5], 1);
  EXPECT_EQ(v[6][5], -1);
  // At 7: u = floor(1/4096) = 0, u2 = 8388607, v = -floor(1) + 8388607 = 8388606.
  EXPECT_EQ(u[7][5], 0);
  EXPECT_EQ(v[7][5], kV - 1);
  // Compartment 6 (bias 2^22): v = 4194304, then 8388608 clipped to vmax; its weight is 0.
  EXPECT_EQ(v[1][6], 1 << 22);
  EXPECT_EQ(v[2][6], kV);
  EXPECT_EQ(v[6][6], kV);
  for (int t = 1; t <= 30; ++t)
    for (std::uint32_t c : {2u, 3u, 4u, 5u, 6u}) EXPECT_FALSE(fired(t, c)) << t << " " << c;
}

// ---- The chip's LIF rate ------------------------------------------------------------------

TEST(LoihiRates, LifPeriodCountsWholeSteps) {
  // chip_lif(0.02, 0.002, 0.001): decay_v 200, r = 3896/4096 = 0.951171875, 2 held steps.
  const ChipNeuron n = chip_lif(0.02, 0.002, 0.001, "x");
  EXPECT_DOUBLE_EQ(n.retention, 3896.0 / 4096.0);
  EXPECT_EQ(n.held_steps, 2);
  // J = 2: v_k = 2 (1 - r^k) > 1 when r^k < 1/2, k > ln(1/2) / ln(r) = 0.693147 / 0.0500605 =
  // 13.846, so k = 14; the period is 14 + 2 = 16 steps: 62.5 Hz.
  EXPECT_DOUBLE_EQ(n.rate(2.0), 1.0 / (0.001 * 16));
  // J = 1.5: r^k < 1/3, k > 1.098612 / 0.0500605 = 21.946 -> 22; period 24.
  EXPECT_DOUBLE_EQ(n.rate(1.5), 1.0 / (0.001 * 24));
  // At or below threshold it never fires.
  EXPECT_EQ(n.rate(1.0), 0.0);
  EXPECT_EQ(n.rate(0.5), 0.0);
  // Integrate-and-fire: v grows by dt J, fires once v > 1: J = 300 -> floor(1/0.3) + 1 = 4 steps.
  EXPECT_DOUBLE_EQ(chip_integrate_and_fire(0.001).rate(300.0), 250.0);
}

TEST(LoihiRates, IntegerEmulatorFiresAtTheRateModelsPeriod) {
  // One LIF compartment with J = 2 as its bias and no input, discretized as the mapper does
  // (v_scale (2^21 - 1) / 2, B = 102400, vth 1048576), run by the integer emulator: it first
  // fires at step 14 and then every 16 steps, the rate model's period.
  Block b;
  b.name = b.object = "lif";
  b.kind = CompartmentKind::lif;
  b.bias = Eigen::VectorXd::Constant(1, 2.0);
  b.tau_rc = 0.02;
  b.tau_ref = 0.002;
  Mapping m;
  m.chip.blocks.push_back(b);
  m.pieces.push_back({{0, 0, 1, 0, 1}, {1, 0, 0, 0}, {}, 0});
  m.block_first_piece = {0, 1};
  m.pieces[0].discrete = discretize_piece(b, m.pieces[0], 0.001);
  m.cores = m.chips = 1;
  EXPECT_EQ(m.pieces[0].discrete.vth, 1048576);
  EXPECT_EQ(m.pieces[0].discrete.bias[0], 102400);
  Emulator emu(m);
  std::vector<int> at;
  for (int t = 1; t <= 100; ++t) {
    emu.step();
    if (!emu.spiked().empty()) at.push_back(t);
  }
  EXPECT_EQ(at, (std::vector<int>{14, 30, 46, 62, 78, 94}));
}

}  // namespace
}  // namespace nefsim::loihi
