// Loihi discretization (backends/loihi/discretize.hpp) against values worked by hand from the
// rules of ../shared/reference/loihi.md §1c and §1d.

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "error_of.hpp"
#include "loihi/discretize.hpp"
#include "loihi/mapping.hpp"
#include "nefsim/core/errors.hpp"

namespace nefsim::loihi {
namespace {

using test::error_of;

TEST(LoihiDiscretize, DecaysAndRefractoryDelayWorkedValues) {
  // Current decay: round(4095 (1 - exp(-dt/tau_s)) - 1). tau_s 5 ms, dt 1 ms:
  // 1 - exp(-0.2) = 0.181269, x 4095 = 742.298, - 1 = 741.298 -> 741.
  EXPECT_EQ(current_decay(0.005, 0.001, "x"), 741);
  // tau_s 0: the ideal decay is exactly 1, 4095 - 1 = 4094 (the chip adds the 1 back).
  EXPECT_EQ(current_decay(0.0, 0.001, "x"), 4094);
  // Voltage decay: round(4095 (1 - exp(-0.05))) = round(4095 x 0.0487706) = round(199.716) = 200.
  EXPECT_EQ(voltage_decay(0.02, 0.001, "x"), 200);
  // Refractory delay: round(0.002 / 0.001) + 1 = 3.
  EXPECT_EQ(refract_delay(0.002, 0.001, "x"), 3);
  // The limit: 62 held steps (delay 63) is the most the 6-bit field takes.
  EXPECT_EQ(refract_delay(0.062, 0.001, "x"), 63);
}

TEST(LoihiDiscretize, TooLongTauRcIsABuildErrorNamingTauRc) {
  // tau_rc 10 s at dt 1 ms: 1 - exp(-1e-4) = 9.9995e-5, x 4096 = 0.41 < 0.5 of a decay step.
  EXPECT_THROW(voltage_decay(10.0, 0.001, "ensemble 'slow'"), BuildError);
  const std::string msg = error_of([] { voltage_decay(10.0, 0.001, "ensemble 'slow'"); });
  EXPECT_NE(msg.find("tau_rc"), std::string::npos) << msg;
  EXPECT_NE(msg.find("ensemble 'slow'"), std::string::npos) << msg;
  // 8 s is still above half a step: (1 - exp(-1/8000)) x 4096 = 0.512.
  EXPECT_NO_THROW(voltage_decay(8.0, 0.001, "x"));
  // The same resolution check guards the synapse time constant.
  EXPECT_THROW(current_decay(10.0, 0.001, "x"), BuildError);
}

TEST(LoihiDiscretize, TooLongTauRefIsABuildError) {
  // tau_ref 0.1 s = 100 steps, delay 101 > 63.
  EXPECT_THROW(refract_delay(0.1, 0.001, "x"), BuildError);
  const std::string msg = error_of([] { refract_delay(0.1, 0.001, "ensemble 'a'"); });
  EXPECT_NE(msg.find("tau_ref"), std::string::npos) << msg;
  EXPECT_NE(msg.find("ensemble 'a'"), std::string::npos) << msg;
  // 63 steps (delay 64) is the first that does not fit.
  EXPECT_THROW(refract_delay(0.063, 0.001, "x"), BuildError);
}

// The sum of x_k / x0 over the integer chain x <- floor(x (4096 - off - d) / 4096) from
// x0 = 2^21 down to 0: what decay_sum estimates.
double integer_chain_sum(int d, int off) {
  std::int64_t x = std::int64_t{1} << 21, total = 0;
  while (x > 0) {
    total += x;
    x = x * (4096 - off - d) / 4096;
  }
  return static_cast<double>(total) / static_cast<double>(std::int64_t{1} << 21);
}

TEST(LoihiDiscretize, DecaySumIsAboutTheGeometricSum) {
  // The geometric sum 1 / (1 - r) with r = (4096 - off - d) / 4096 is 4096 / (d + off); the
  // rounding loss makes the true sum slightly smaller (by 0.7% at the slowest decay, 1/4096).
  const int cases[][2] = {{200, 0}, {741, 1}, {4094, 1}, {2048, 0}, {0, 1}, {1, 0}};
  for (const auto& c : cases) {
    const double s = decay_sum(c[0], c[1]);
    const double geometric = 4096.0 / (c[0] + c[1]);
    EXPECT_NEAR(s, geometric, 0.01 * geometric) << c[0] << " " << c[1];
    EXPECT_LE(s, geometric) << c[0] << " " << c[1];
    // And the floor-rounded chain itself, to 0.1%.
    const double chain = integer_chain_sum(c[0], c[1]);
    EXPECT_NEAR(s, chain, 1e-3 * chain) << c[0] << " " << c[1];
  }
  // Worked: d = 200 gives 4096/200 = 20.48; d = 741, off 1 gives 4096/742 = 5.5202.
  EXPECT_NEAR(decay_sum(200, 0), 20.48, 0.01);
  EXPECT_NEAR(decay_sum(741, 1), 5.5202, 0.001);
}

TEST(LoihiDiscretize, SynapseBitsPerAxon) {
  // A group of n <= 64 weights costs n x 8 + 10 bits rounded up to 64.
  // 2 weights: 26 -> 64.
  EXPECT_EQ(synapse_bits_per_axon(2), 64u);
  // 100 weights: a group of 64 (522 -> 576) and one of 36 (298 -> 320): 896.
  EXPECT_EQ(synapse_bits_per_axon(100), 896u);
  EXPECT_EQ(synapse_bits_per_axon(64), 576u);
  EXPECT_EQ(synapse_bits_per_axon(0), 0u);
  // loihi.md §1c worked examples.
  EXPECT_EQ(2 * synapse_bits_per_axon(100), 1792u);  // 2 axons x 100 dense weights
  EXPECT_EQ(100 * synapse_bits_per_axon(2), 6400u);  // 100 axons x 2 weights
}

// A 2-compartment LIF block (tau_rc 20 ms, tau_ref 2 ms, tau_s 5 ms, vth 1), biases 1.5 and
// 3.0, and two synapses: the block's largest weight 0.2 is in the first; the second's largest
// is 0.04.
Block hand_block() {
  Block b;
  b.name = "hand";
  b.object = "hand";
  b.kind = CompartmentKind::lif;
  b.bias.resize(2);
  b.bias << 1.5, 3.0;
  b.vth = 1.0;
  b.tau_rc = 0.02;
  b.tau_ref = 0.002;
  b.tau_s = 0.005;
  Eigen::MatrixXd w1(3, 2), w2(2, 2);
  w1 << 0.1, -0.05, 0.02, 0.2, -0.2, 0.0;
  w2 << 0.04, -0.013, 0.001, 0.0;
  b.synapses.push_back({"big", npos, w1});
  b.synapses.push_back({"small", npos, w2});
  return b;
}

TEST(LoihiDiscretize, DiscretizePieceOnAHandBuiltBlock) {
  const Block b = hand_block();
  const Piece piece{0, 0, 2, 0, 1};
  const DiscretePiece d = discretize_piece(b, piece, 0.001);
  EXPECT_EQ(d.decay_u, 741);
  EXPECT_EQ(d.decay_v, 200);
  EXPECT_EQ(d.refract_delay, 3);
  EXPECT_EQ(d.vmin, 0);
  EXPECT_EQ(d.vmax, (1 << 23) - 1);

  // The weight exponent, by hand: with S_u = decay_sum(741, 1) = 5.520 and S_v =
  // decay_sum(200, 0) = 20.479, v_scale(w_exp) = 255 / 0.2 x 2^(6 + w_exp) x S_u x S_v:
  //   w_exp  0: 9.22e6, above the threshold limit 131071 x 64 = 8.39e6;
  //   w_exp -1: 4.61e6, but the bias 3.0 x v_scale / S_v = 6.76e5 is above 4095 x 128 = 5.24e5;
  //   w_exp -2: 2.31e6; bias 3.38e5 fits.
  EXPECT_EQ(d.weight_exp, -2);
  const double su = decay_sum(741, 1), sv = decay_sum(200, 0);
  EXPECT_NEAR(d.v_scale, 255.0 / 0.2 * 16.0 * su * sv, 1e-6 * d.v_scale);

  // Threshold: a multiple of 64, within half a mantissa step (32) plus rounding of vth x v_scale.
  EXPECT_EQ(d.vth % 64, 0);
  EXPECT_LE(d.vth, 131071 * 64);
  EXPECT_LE(std::abs(d.vth - d.v_scale * 1.0), 32.5);

  // Biases: B = round(b v_gain v_scale) with v_gain = 1 / S_v, then a 12-bit mantissa at exponent
  // e = ceil(log2(|B| / 4095)). b = 1.5: B = 1.69e5, e = 6; b = 3.0: B = 3.38e5, e = 7.
  ASSERT_EQ(d.bias.size(), 2u);
  EXPECT_EQ(d.bias_exp, 7);
  const double b_per_unit = d.v_scale / sv;
  for (int i = 0; i < 2; ++i) {
    const int e = i == 0 ? 6 : 7;
    EXPECT_EQ(d.bias[i] % (1 << e), 0) << i;
    EXPECT_LE(std::abs(d.bias[i] / (1 << e)), 4095) << i;
    // Half a mantissa step of rounding plus half a unit from the first rounding.
    EXPECT_LE(std::abs(d.bias[i] - b.bias[i] * b_per_unit), (1 << (e - 1)) + 0.5) << i;
  }

  // Weights: mantissa x 2^(7 + exp), |mantissa| <= 127, and back in float units (divided by
  // u_gain v_gain v_scale = v_scale / (S_u S_v)) within half a step 2^(7 + exp) of the float
  // weight. The first synapse keeps the block's exponent -2; the second's largest weight 0.04
  // is floor(log2(0.2 / 0.04)) = 2 doublings below, so it gets exponent -4.
  ASSERT_EQ(d.synapses.size(), 2u);
  EXPECT_EQ(d.synapses[0].weight_exp, -2);
  EXPECT_EQ(d.synapses[1].weight_exp, -4);
  const double q_per_w = d.v_scale / (su * sv);
  for (std::size_t s = 0; s < 2; ++s) {
    const DiscreteSynapse& ds = d.synapses[s];
    const Eigen::MatrixXd& W = b.synapses[s].weights;
    ASSERT_EQ(ds.weights.size(), static_cast<std::size_t>(W.size()));
    const std::int32_t unit = 1 << (7 + ds.weight_exp);
    const double half_step = 0.5 * unit / q_per_w;
    for (Eigen::Index r = 0; r < W.rows(); ++r)
      for (Eigen::Index c = 0; c < W.cols(); ++c) {
        const std::int32_t q = ds.weights[static_cast<std::size_t>(r * W.cols() + c)];
        EXPECT_EQ(q % unit, 0) << s << " " << r << " " << c;
        EXPECT_LE(std::abs(q / unit), 127) << s << " " << r << " " << c;
        EXPECT_LE(std::abs(q / q_per_w - W(r, c)), half_step * (1 + 1e-9))
            << s << " " << r << " " << c;
      }
  }
  // The largest weight 0.2 maps to 255 x 2^(6 - 2) = 127.5 steps of 2^5: it rounds to 128 and is
  // clipped to the top mantissa 127, i.e. 127 x 32 = 4064.
  EXPECT_EQ(d.synapses[0].weights[3], 4064);
  EXPECT_EQ(d.synapses[0].weights[4], -4064);
  EXPECT_EQ(d.synapses[0].weights[5], 0);
  // q_per_w = 255 / 0.2 x 2^4 = 20400. In the second synapse (unit 2^(7 - 4) = 8), 0.001 is
  // 20.4 -> round(2.55) = 3 steps = 24, and 0.04 is 816 = 102 steps; nothing rounds to zero.
  EXPECT_EQ(d.synapses[1].weights[2], 24);
  EXPECT_EQ(d.synapses[1].weights[0], 816);
  EXPECT_EQ(d.synapses[1].zeroed, 0u);
}

TEST(LoihiDiscretize, EachPieceGetsItsOwnScale) {
  // The first compartment alone (piece 1 of 2): its weights are column 0 of the synapses,
  // largest 0.2 (and 0.04 in the second synapse), its bias 1.5. Now w_exp -1 fits: v_scale
  // 4.61e6 <= 8.39e6 and the bias 1.5 x 4.61e6 / S_v = 3.38e5 <= 5.24e5. The second synapse
  // is again 2 doublings below: exponent -3.
  const Block b = hand_block();
  const DiscretePiece d = discretize_piece(b, Piece{0, 0, 1, 0, 2}, 0.001);
  EXPECT_EQ(d.weight_exp, -1);
  const double su = decay_sum(741, 1), sv = decay_sum(200, 0);
  EXPECT_NEAR(d.v_scale, 255.0 / 0.2 * 32.0 * su * sv, 1e-6 * d.v_scale);
  ASSERT_EQ(d.bias.size(), 1u);
  ASSERT_EQ(d.synapses.size(), 2u);
  ASSERT_EQ(d.synapses[0].weights.size(), 3u);  // 3 rows x this piece's 1 column
  EXPECT_EQ(d.synapses[1].weight_exp, -3);
  // Row 2, -0.2: 255 x 2^5 = 8160 in q units, 127.5 steps of 2^6 -> clipped to -127 x 64.
  EXPECT_EQ(d.synapses[0].weights[2], -127 * 64);
}

}  // namespace
}  // namespace nefsim::loihi
