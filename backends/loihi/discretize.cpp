#include "discretize.hpp"

#include <algorithm>
#include <cmath>

#include "mapping.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"

namespace nefsim::loihi {
namespace {

// 1 - exp(-dt/tau), exactly 1 for tau 0.
double ideal_decay(double tau, double dt) { return tau > 0 ? -std::expm1(-dt / tau) : 1.0; }

void check_resolution(double decay, double dt, const std::string& what, const char* quantity) {
  // Below half a step of the 12-bit decay the chip would need the U/V scaling it lacks.
  if (decay * 4096.0 < 0.5)
    throw BuildError("loihi: " + what + ": " + quantity +
                     " is too long for the chip's 12-bit decay at dt " + format_number(dt) +
                     " s (its decay " + format_number(decay * 4096) +
                     "/4096 per step is below half a step; keep it under about " +
                     format_number(dt * 8192) + " s)");
}

std::int32_t round_to_int(double x) { return static_cast<std::int32_t>(std::llround(x)); }

}  // namespace

int current_decay(double tau_s, double dt, const std::string& what) {
  const double d = ideal_decay(tau_s, dt);
  check_resolution(d, dt, what, "the synapse time constant");
  return std::clamp(static_cast<int>(std::lround(kDecayMax * d - 1.0)), 0, kDecayMax - 1);
}

int voltage_decay(double tau_rc, double dt, const std::string& what) {
  const double d = ideal_decay(tau_rc, dt);
  check_resolution(d, dt, what, "tau_rc");
  return std::clamp(static_cast<int>(std::lround(kDecayMax * d)), 0, kDecayMax);
}

int refract_delay(double tau_ref, double dt, const std::string& what) {
  const long steps = std::lround(tau_ref / dt);
  if (steps + 1 > kRefractDelayMax)
    throw BuildError("loihi: " + what + ": tau_ref " + format_number(tau_ref) + " s is " +
                     std::to_string(steps) + " steps; the chip's refractory delay holds at most " +
                     std::to_string(kRefractDelayMax - 1) + " (tau_ref <= " +
                     format_number((kRefractDelayMax - 1) * dt) + " s at this dt)");
  return static_cast<int>(steps) + 1;
}

double decay_sum(int decay, int offset) {
  const double r = (4096.0 - offset - decay) / 4096.0;
  if (r <= 0) return 1.0;
  if (r >= 1) return std::numeric_limits<double>::infinity();
  // x_{k+1} = r x_k - q, so x_k = r^k (x0 + A) - A with A = q / (1 - r); x reaches 0 after
  // n = ln(A / (x0 + A)) / ln r steps, and sum_{k<n} x_k / x0 = 1/(1 - r) - n q / ((1 - r) x0).
  constexpr double x0 = 2097152.0, q = 0.494;
  const double A = q / (1.0 - r);
  const double n = std::log(A / (x0 + A)) / std::log(r);
  return 1.0 / (1.0 - r) - n * q / ((1.0 - r) * x0);
}

namespace {

// How a constant input accumulates: per unit of weight, the current u sums to u_gain and the
// voltage to v_gain times it (decay sums over the steps the input lasts).
struct Gains {
  double u_gain = 1.0, v_gain = 1.0;
};

// The compartment: its current and voltage decays and refractory delay, by its kind.
Gains discretize_compartment(const Block& block, double dt, const std::string& what,
                             DiscretePiece& d) {
  d.decay_u = current_decay(block.tau_s, dt, what);
  Gains g;
  switch (block.kind) {
    case CompartmentKind::lif:
      d.decay_v = voltage_decay(block.tau_rc, dt, what);
      d.refract_delay = refract_delay(block.tau_ref, dt, what);
      g.v_gain = 1.0 / decay_sum(d.decay_v, 0);
      break;
    case CompartmentKind::integrate_and_fire:
      d.decay_v = 0;
      d.refract_delay = 1;
      g.v_gain = dt;
      break;
    case CompartmentKind::nonspiking:
      d.decay_v = kDecayMax;
      d.refract_delay = 1;
      g.v_gain = 1.0 / decay_sum(d.decay_v, 0);
      break;
  }
  g.u_gain = 1.0 / decay_sum(d.decay_u, 1);
  return g;
}

// The voltage scale (integer V per unit of float v) and the block's weight exponent: the
// largest weight maps to the top of the 8-bit mantissa at weight exponent w_exp, lowered until
// threshold and biases fit; without weights, the threshold sits near 2^20 (or the biases set it).
void choose_scale(const Block& block, double w_max, double b_max, const Gains& g,
                  const std::string& what, DiscretePiece& d) {
  const double vth_limit = static_cast<double>(kVthMantissaMax) * 64.0;
  const double bias_limit = static_cast<double>(kBiasMantissaMax) * (1 << kBiasExponentMax);
  const auto fits = [&](double v_scale) {
    return std::round(block.vth * v_scale) <= vth_limit &&
           std::round(b_max * g.v_gain * v_scale) <= bias_limit;
  };
  bool found = false;
  if (w_max > 0) {
    for (int w_exp = 0; w_exp >= -7 && !found; --w_exp) {
      d.v_scale = 255.0 / w_max * std::ldexp(1.0, 6 + w_exp) / (g.u_gain * g.v_gain);
      d.weight_exp = w_exp;
      found = fits(d.v_scale);
    }
  } else {
    d.v_scale = (std::ldexp(1.0, 21) - 1.0) / (block.vth + 1.0);
    if (b_max > 0) d.v_scale = std::min(d.v_scale, bias_limit / (b_max * g.v_gain));
    found = fits(d.v_scale);
  }
  if (!found)
    throw BuildError(
        "loihi: " + what +
        ": the threshold and biases do not fit the chip's 17-bit threshold and 12-bit bias "
        "mantissas at any weight exponent (largest |bias| " +
        format_number(b_max) + " against weights up to " + format_number(w_max) +
        "); lower max_rates or use fewer, larger weights");
}

// The threshold and the biases at the scale: 12-bit mantissas with the exponents they need.
void discretize_biases(const Block& block, const Eigen::VectorXd& bias, double v_gain,
                       DiscretePiece& d) {
  const std::int64_t vth_mant =
      std::max<std::int64_t>(1, std::llround(std::round(block.vth * d.v_scale) / 64.0));
  d.vth = static_cast<std::int32_t>(vth_mant * 64);
  d.vmin = 0;
  d.vmax = kVmax;
  d.bias.resize(static_cast<std::size_t>(bias.size()));
  for (std::size_t i = 0; i < d.bias.size(); ++i) {
    const double b =
        static_cast<double>(std::llround(bias[static_cast<Eigen::Index>(i)] * v_gain * d.v_scale));
    const int e =
        static_cast<int>(std::ceil(std::log2(std::max(std::abs(b) / kBiasMantissaMax, 1.0))));
    const double mant = std::round(std::ldexp(b, -e));
    d.bias[i] = static_cast<std::int32_t>(std::ldexp(mant, e));
    d.bias_exp = std::max(d.bias_exp, e);
  }
}

// A synapse's weights W (this piece's columns), with its own exponent so that its largest
// weight (`covered`: a learning synapse's limit) uses the mantissa fully, dw doublings below
// the block's largest (w_max), down to the chip's lowest exponent.
DiscreteSynapse discretize_weights(const Eigen::Ref<const Eigen::MatrixXd>& W, double covered,
                                   double w_max, int block_weight_exp, double q_per_w) {
  DiscreteSynapse ds;
  ds.max_abs = W.size() ? W.cwiseAbs().maxCoeff() : 0.0;
  int dw = 0;
  if (covered > 0) dw = static_cast<int>(std::floor(std::log2(w_max / covered)));
  ds.weight_exp = std::max(block_weight_exp - dw, kWeightExponentMin);
  const double unit = std::ldexp(1.0, kWeightShift + ds.weight_exp + 6);
  ds.q_per_weight = q_per_w;
  ds.unit = static_cast<std::int32_t>(unit);
  ds.weights.resize(static_cast<std::size_t>(W.size()));
  double err2 = 0.0;
  for (Eigen::Index r = 0; r < W.rows(); ++r)
    for (Eigen::Index c = 0; c < W.cols(); ++c) {
      const double w = W(r, c);
      const double mant =
          std::clamp(std::round(w * q_per_w / unit), -static_cast<double>(kWeightMantissaMax),
                     static_cast<double>(kWeightMantissaMax));
      const std::int32_t q = round_to_int(mant * unit);
      ds.weights[static_cast<std::size_t>(r * W.cols() + c)] = q;
      if (w != 0.0 && q == 0) ++ds.zeroed;
      const double e = q / q_per_w - w;
      err2 += e * e;
    }
  ds.rmse = W.size() ? std::sqrt(err2 / static_cast<double>(W.size())) : 0.0;
  return ds;
}

}  // namespace

DiscretePiece discretize_piece(const Block& block, const Piece& piece, double dt) {
  const std::string what =
      "block '" + block.name + "'" +
      (piece.of > 1 ? " piece " + std::to_string(piece.index + 1) + "/" + std::to_string(piece.of)
                    : "");
  DiscretePiece d;
  const Gains g = discretize_compartment(block, dt, what, d);
  const auto cols = [&](const BlockSynapse& s) {
    return s.weights.middleCols(static_cast<Eigen::Index>(piece.first),
                                static_cast<Eigen::Index>(piece.count));
  };
  // A learning synapse's limit stands in for its weights, which will grow.
  const auto largest = [&](const BlockSynapse& s) {
    return std::max(s.weight_limit, s.weights.size() ? cols(s).cwiseAbs().maxCoeff() : 0.0);
  };
  double w_max = 0.0;
  for (const BlockSynapse& s : block.synapses) w_max = std::max(w_max, largest(s));
  const Eigen::VectorXd bias = block.bias.segment(static_cast<Eigen::Index>(piece.first),
                                                  static_cast<Eigen::Index>(piece.count));
  const double b_max = bias.size() ? bias.cwiseAbs().maxCoeff() : 0.0;
  choose_scale(block, w_max, b_max, g, what, d);
  discretize_biases(block, bias, g.v_gain, d);
  const double q_per_w = g.u_gain * g.v_gain * d.v_scale;
  for (const BlockSynapse& s : block.synapses)
    d.synapses.push_back(discretize_weights(cols(s), largest(s), w_max, d.weight_exp, q_per_w));
  return d;
}

// Every piece, with a warning where quantization drops information.
void discretize_pieces(Mapping& m) {
  for (std::size_t p = 0; p < m.pieces.size(); ++p) {
    const Block& b = m.chip.blocks[m.pieces[p].block];
    m.pieces[p].discrete = discretize_piece(b, m.pieces[p], m.chip.dt);
    const DiscretePiece& d = m.pieces[p].discrete;
    if (d.weight_exp < 0)
      m.warnings.push_back(m.describe_piece(p) + ": the weight exponent is lowered to " +
                           std::to_string(d.weight_exp) +
                           " so that threshold and biases fit, so the voltage scale (and the "
                           "threshold's resolution) loses " +
                           std::to_string(-d.weight_exp) + " bits");
    if (d.bias_exp > 0)
      m.warnings.push_back(m.describe_piece(p) + ": biases need a 12-bit mantissa with exponent " +
                           std::to_string(d.bias_exp) + ", losing up to " +
                           std::to_string(d.bias_exp) + " low bits");
    for (std::size_t s = 0; s < d.synapses.size(); ++s)
      if (d.synapses[s].zeroed > 0)
        m.warnings.push_back(m.describe_piece(p) + ": " + b.synapses[s].label + ": " +
                             std::to_string(d.synapses[s].zeroed) +
                             " non-zero weights round to 0 (below half the 8-bit step of the "
                             "synapse's largest weight)");
  }
}

}  // namespace nefsim::loihi
