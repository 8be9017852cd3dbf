#include "nefsim/models/devices/lui_board.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"
#include "nefsim/core/membrane_lif.hpp"
#include "nefsim/models/lqr_controller.hpp"
#include "nefsim/models/plant.hpp"

namespace nefsim::models {
namespace {

constexpr const char* kType = "lui_board";

void require(bool ok, const char* field, const std::string& what, double value) {
  if (!ok)
    throw ValidationError(kType, field, "must be " + what + " (got " + format_number(value) + ")");
}

}  // namespace

void LuiBoardParams::validate() const {
  for (double w : weights)
    require(std::isfinite(w) && w >= 0, "weights", ">= 0 (the switch sets the sign)", w);
  for (int s : signs) require(s == 1 || s == -1, "signs", "+1 or -1", s);
  require(std::isfinite(tau_syn) && tau_syn >= 0, "tau_syn", ">= 0 s", tau_syn);
  require(std::isfinite(tau_mem) && tau_mem > 0, "tau_mem", "> 0 s", tau_mem);
  require(std::isfinite(v_leak), "v_leak", "finite", v_leak);
  require(std::isfinite(dt) && dt > 0, "board_dt", "> 0 s", dt);
  require(std::isfinite(weight_mismatch) && weight_mismatch >= 0, "weight_mismatch", ">= 0",
          weight_mismatch);
  require(std::isfinite(charge_noise) && charge_noise >= 0, "charge_noise", ">= 0", charge_noise);
}

LuiBoard::LuiBoard(const LuiBoardParams& p) : p_(p), rng_(derive_seed(p.seed, "lui_board")) {
  p_.validate();
  Rng mismatch(derive_seed(p.seed, "weight_mismatch"));
  for (std::size_t i = 0; i < 3; ++i)
    weights_[i] = std::max(0.0, p.weights[i] * (1 + p.weight_mismatch * mismatch.normal()));
  // The synapse is Nengo's Lowpass by zero-order hold: I <- decay I + (1 - decay) u.
  decay_ = p.tau_syn > 0 ? std::exp(-p.dt / p.tau_syn) : 0.0;
  noise_scale_ = p.charge_noise / std::sqrt(p.dt);
  // C = 1 and V_th - V_reset = 1, so g_leak = 1 / tau_mem; the floor at V_reset is the board's
  // "no spike for a negative synaptic current".
  const MembraneLif neuron(1.0, 1.0 / p.tau_mem, p.v_leak, 1.0, 0.0, 0.0);
  Rng start(derive_seed(p.seed, "membrane"));
  neuron_ = neuron.make_group(1, p.dt, start);
}

std::uint64_t LuiBoard::run(const std::array<double, 3>& rates, double duration) {
  const auto steps = static_cast<std::uint64_t>(std::llround(duration / p_.dt));
  double spikes = 0;
  std::uint32_t active = 0;
  double value = 0;
  for (std::uint64_t k = 0; k < steps; ++k) {
    // Regular trains: input i spikes whenever its phase passes another integer.
    double u = 0;
    for (std::size_t i = 0; i < 3; ++i) {
      phase_[i] += std::max(rates[i], 0.0) * p_.dt;
      const double n = std::floor(phase_[i]);
      phase_[i] -= n;
      u += p_.signs[i] * weights_[i] * n;
    }
    u /= p_.dt;  // each spike a unit-area impulse
    current_ = decay_ * current_ + (1 - decay_) * u;
    double J = current_;
    if (noise_scale_ > 0) J += noise_scale_ * rng_.normal();
    if (neuron_->step(&J, &active, &value) > 0) spikes += value * p_.dt;
  }
  return static_cast<std::uint64_t>(std::llround(spikes));
}

namespace {

// The paper's loop: off-chip sign, positive-biased inputs, one inference per period, the
// force held in between.
class LuiController final : public NodeModel {
 public:
  struct Config {
    Eigen::Vector3d gains;   // u = -gains . z on the three dendrite inputs z
    Eigen::Vector3i states;  // indices of z in the node's input
    std::size_t size_in = 3;
    double input_rate = 1e4, window = 0.5, period = 0.005, weight_scale = 1.0, force_scale = 1.0;
    Eigen::Vector3d bias;  // added to each input after the sign, in state units
    LuiBoardParams board;
  };

  // Switches and polarity: with s_i = p sign(K_i) and every input multiplied by p sign(o), the
  // synaptic current is input_rate weight_scale (|o| + |sum K_i b_i|) > 0, so the board
  // always fires and the count decodes |o| after the known bias term is taken off. The
  // config keeps the switches of p = 1; the board gets them flipped when p = -1.
  explicit LuiController(Config c)
      : c_(std::move(c)),
        polarity_(c_.gains.dot(c_.bias) < 0 ? -1.0 : 1.0),
        offset_(std::abs(c_.gains.dot(c_.bias))),
        board_(switched(c_.board, polarity_)) {}
  std::size_t size_in() const override { return c_.size_in; }
  std::size_t size_out() const override { return 2; }
  bool direct_feedthrough() const override { return false; }
  void output(double, std::span<const double>, std::span<double> out) override {
    out[0] = force_;
    out[1] = rate_;
  }
  // An inference at the first step and then at the first step at or after each further
  // multiple of the period (counted, so that rounding never drifts the schedule).
  void advance(double t, std::span<const double> in) override {
    if (inferences_ == 0) t_first_ = t;
    else if (t + 1e-9 * c_.period < t_first_ + static_cast<double>(inferences_) * c_.period) return;
    ++inferences_;
    infer(t, in);
  }
  std::unique_ptr<NodeModel> clone() const override { return std::make_unique<LuiController>(c_); }
  /// The gains on the plant's state: those of the three states the dendrites read, 0 elsewhere.
  std::optional<Eigen::MatrixXd> feedback_gains() const override {
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(1, static_cast<Eigen::Index>(c_.size_in));
    for (int i = 0; i < 3; ++i) K(0, c_.states[i]) = c_.gains[i];
    return K;
  }
  std::string describe() const override {
    return std::string(kType) + "(gains=[" + format_number(c_.gains[0]) + ", " +
           format_number(c_.gains[1]) + ", " + format_number(c_.gains[2]) +
           "], input_rate=" + format_number(c_.input_rate) +
           ", window=" + format_number(c_.window) + ", period=" + format_number(c_.period) + ")";
  }

 private:
  static LuiBoardParams switched(LuiBoardParams p, double polarity) {
    if (polarity < 0)
      for (int& s : p.signs) s = -s;
    return p;
  }

  void infer(double t, std::span<const double> in) {
    Eigen::Vector3d z;
    for (int i = 0; i < 3; ++i) z[i] = in[static_cast<std::size_t>(c_.states[i])];
    const double o = c_.gains.dot(z);
    const double sign = polarity_ * (o < 0 ? -1.0 : 1.0);  // step 5: computed off-chip
    std::array<double, 3> rates{};
    for (int i = 0; i < 3; ++i) {
      const double biased = sign * z[i] + c_.bias[i];
      // A spike train cannot have a negative rate; clipping it would silently break the decode.
      if (biased < 0)
        throw SimulationError(std::string(kType) + ": at t = " + format_number(t) + " s input " +
                              std::to_string(i) + " is " + format_number(sign * z[i]) +
                              " after the sign, below -input_bias = " + format_number(-c_.bias[i]) +
                              ", so its spike rate would be negative; raise input_bias");
      rates[static_cast<std::size_t>(i)] = c_.input_rate * biased;
    }
    const std::uint64_t count = board_.run(rates, c_.window);  // steps 3, 6
    rate_ = static_cast<double>(count) / c_.window;
    // Step 7: the count, less the bias term, is |o|; signed and negated it is the force.
    const double magnitude = rate_ / (c_.input_rate * c_.weight_scale) - offset_;
    force_ = -c_.force_scale * polarity_ * sign * magnitude;
  }

  Config c_;
  double polarity_, offset_;
  LuiBoard board_;
  double force_ = 0, rate_ = 0, t_first_ = 0;
  std::size_t inferences_ = 0;
};

Eigen::Vector3d three(const ParamValues& p, const std::string& name, const Eigen::VectorXd& v) {
  if (v.size() != 3)
    p.fail(name, "needs 3 values (one per synaptic input), got " + std::to_string(v.size()));
  return v;
}

NodeModelPtr make_lui(const ParamValues& p, const NodeResolver& resolve) {
  LuiController::Config c;
  if (p.has("K")) {
    for (const char* design : {"plant", "Q", "R"})
      if (p.has(design)) p.fail(design, "give either K or plant, Q and R, not both");
    c.gains = three(p, "K", p.vector("K"));
    c.states = {0, 1, 2};
    if (p.has("states"))
      p.fail("states", "selects from a plant's state; with K the node's 3 inputs are the states");
  } else {
    // Step 1: the gains of the LQR design, on the three states the dendrites read (the paper
    // leaves out x).
    const Eigen::MatrixXd K = design_lqr(p, resolve).K;
    const Eigen::VectorXd states = p.vector("states");
    three(p, "states", states);
    c.size_in = static_cast<std::size_t>(K.cols());
    for (int i = 0; i < 3; ++i) {
      const double s = states[i];
      if (!(s >= 0 && s < static_cast<double>(K.cols()) && s == std::floor(s)))
        p.fail("states", "must be state indices in [0, " + std::to_string(K.cols()) + "), got " +
                             format_number(s));
      c.states[i] = static_cast<int>(s);
      c.gains[i] = K(0, c.states[i]);
    }
  }

  c.input_rate = p.positive("input_rate");
  c.window = p.positive("window");
  c.period = p.positive("period");
  c.force_scale = p.positive("force_scale");
  const Eigen::VectorXd bias = p.vector("input_bias");
  c.bias = bias.size() == 1 ? Eigen::Vector3d::Constant(bias[0]) : three(p, "input_bias", bias);
  if ((c.bias.array() < 0).any())
    p.fail("input_bias", "must be >= 0 (it makes the input rates positive)");
  if (c.gains.dot(c.bias) == 0 && (c.bias.array() != 0).any())
    p.fail("input_bias",
           "gives no net bias current (sum K_i b_i = 0); the board would fall silent near o = 0");
  // Step 1: potentiometers in proportion to |K|, the largest at 1 unless weight_scale says.
  const double largest = c.gains.cwiseAbs().maxCoeff();
  if (!(largest > 0)) p.fail(p.has("K") ? "K" : "plant", "all three gains are zero");
  c.weight_scale = p.has("weight_scale") ? p.positive("weight_scale") : 1.0 / largest;
  for (int i = 0; i < 3; ++i) {
    c.board.weights[static_cast<std::size_t>(i)] = std::abs(c.gains[i]) * c.weight_scale;
    c.board.signs[static_cast<std::size_t>(i)] = c.gains[i] < 0 ? -1 : 1;
  }
  c.board.tau_syn = p.non_negative("tau_syn");
  c.board.tau_mem = p.positive("tau_mem");
  c.board.v_leak = p.number("v_leak");
  c.board.dt = p.positive("board_dt");
  c.board.weight_mismatch = p.non_negative("weight_mismatch");
  c.board.charge_noise = p.non_negative("charge_noise");
  const long long seed = p.integer("seed");
  if (seed < 0) p.fail("seed", "must be >= 0");
  c.board.seed = static_cast<std::uint64_t>(seed);
  // The count is decoded as a rate over the window, so the window must be whole board steps.
  const double steps = std::round(c.window / c.board.dt);
  if (!(steps >= 1) || std::abs(steps * c.board.dt - c.window) > 1e-9 * c.window)
    p.fail("window", "must be a whole number of board steps of " + format_number(c.board.dt) +
                         " s (got " + format_number(c.window) + " s)");
  if (steps > 1e7)
    p.fail("window",
           format_number(c.window) + " s is " + format_number(steps) +
               " board steps per inference (at most 1e7); lengthen board_dt or shorten the window");
  try {
    c.board.validate();
  } catch (const ValidationError& e) {
    p.fail(e.attr(), e.message());
  }
  return std::make_shared<LuiController>(std::move(c));
}

}  // namespace

NodeModelType lui_board_node_type() {
  using K = ParamKind;
  const LuiController::Config d;  // its defaults, and its board's, are the schema's
  ParamSchema schema = lqr_design_given_k_instead();
  schema.push_back({"K", K::vector, WhenAbsent{"designed from plant, Q and R"},
                    "the 3 gains on the node's 3 inputs, instead of plant, Q and R"});
  schema.push_back({"states", K::vector, Default{Eigen::VectorXd(Eigen::Vector3d(1, 2, 3))},
                    "with plant: the 3 state indices the dendrites read (the default: a cartpole's "
                    "x_dot, theta, theta_dot)"});
  schema.push_back({"input_rate", K::number, Default{d.input_rate},
                    "input spike rate per unit of (biased) state, Hz"});
  schema.push_back({"input_bias", K::vector,
                    Default{Eigen::VectorXd(Eigen::VectorXd::Constant(1, 2.0))},
                    "added to each input after the sign so its rate is positive, state units (one "
                    "number: to each)"});
  schema.push_back({"window", K::number, Default{d.window}, "board time counted per inference, s"});
  schema.push_back({"period", K::number, Default{d.period},
                    "simulated time between inferences, the force held, s"});
  schema.push_back({"weight_scale", K::number, WhenAbsent{"1 / max |K|"},
                    "potentiometer weight per unit of |K|"});
  schema.push_back({"force_scale", K::number, Default{d.force_scale},
                    "the off-chip output scaling (1: F = -K z)"});
  schema.push_back({"tau_syn", K::number, Default{d.board.tau_syn},
                    "synaptic time constant, s (0 is a summing junction)"});
  schema.push_back({"tau_mem", K::number, Default{d.board.tau_mem}, "membrane time constant, s"});
  schema.push_back(
      {"v_leak", K::number, Default{d.board.v_leak}, "leak reversal in thresholds above reset"});
  schema.push_back({"board_dt", K::number, Default{d.board.dt}, "the board's integration step, s"});
  schema.push_back({"weight_mismatch", K::number, Default{d.board.weight_mismatch},
                    "relative std of each potentiometer, drawn once"});
  schema.push_back({"charge_noise", K::number, Default{d.board.charge_noise},
                    "membrane noise, thresholds per sqrt(s)"});
  schema.push_back({"seed", K::integer, Default{static_cast<long long>(d.board.seed)},
                    "seed of the mismatch and noise"});
  return node_model_type(
      kType,
      "the Lu.i single-neuron board in the paper's loop: outputs [force, board output rate in Hz]",
      std::move(schema), &make_lui);
}

}  // namespace nefsim::models
