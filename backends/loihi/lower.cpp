// Lowering (loihi.md §4, after nengo-loihi builder/connection.py): ensembles become blocks
// of LIF compartments; decoded ensemble -> ensemble connections pass through on/off decode
// neurons; host -> chip values are on/off spike-encoded on the host; chip -> host values are
// read from non-spiking readout compartments (or as spikes); nodes stay on the host; a
// learning (PES) connection reads a readout whose synapse learns from errors the host sends.

#include <algorithm>
#include <cmath>
#include <map>
#include <typeindex>

#include "chip_model.hpp"
#include "loihi_rates.hpp"
#include "nefsim/core/decoder_solve.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"
#include "nefsim/core/overloaded.hpp"

namespace nefsim::loihi {
namespace {

// nengo-loihi's defaults (loihi.md §4): the filter on decode-neuron and host-input synapses,
// the intercept limit, and the Preset10 decode neurons (10 on/off pairs per dimension).
constexpr double kDecodeTau = 0.005;
constexpr double kInterceptLimit = 0.95;
constexpr int kDecodePairs = 10;
constexpr double kDecodeInterceptLow = -1.171, kDecodeInterceptHigh = 0.484;
constexpr double kDecodeRateLow = 171.2, kDecodeRateHigh = 74.6;

// W with its rows moved down by `offset`, in a matrix of `rows` rows: a host connection's
// weights placed at its slots in the chip node's input.
Eigen::SparseMatrix<double> rows_moved(const Eigen::SparseMatrix<double>& W, std::size_t offset,
                                       std::size_t rows) {
  std::vector<Eigen::Triplet<double>> trip;
  for (int col = 0; col < W.outerSize(); ++col)
    for (Eigen::SparseMatrix<double>::InnerIterator it(W, col); it; ++it)
      trip.emplace_back(static_cast<int>(offset) + static_cast<int>(it.row()), col, it.value());
  Eigen::SparseMatrix<double> out(static_cast<Eigen::Index>(rows), W.cols());
  out.setFromTriplets(trip.begin(), trip.end());
  return out;
}

struct ChipEnsemble {
  std::size_t block = 0;
  ChipNeuron neuron;
  double amplitude = 1.0;
  Eigen::VectorXd intercepts, gain, bias;  // after the intercept limit
  Eigen::MatrixXd scaled_encoders;         // encoders * gain / radius, with these gains
  Eigen::VectorXd gain_ratio;              // chip gain / reference gain, for neuron-sink weights
  std::size_t decode_synapse = npos;       // the shared decode-neuron encoder synapse, once made
  std::size_t spike_readout = npos;        // the shared spike readout, once made
};

// The neuron types the chip runs, each lowered to its compartments by its own function: a
// table keyed by type, so that a type the chip cannot run is refused by name.
using NeuronLowering = ChipNeuron (*)(const NeuronType& type, Block& block, double dt,
                                      const std::string& where);

ChipNeuron lower_lif(const NeuronType& type, Block& block, double dt, const std::string& where) {
  const Lif& lif = static_cast<const Lif&>(type);
  if (lif.min_voltage() != 0.0)
    throw BuildError("loihi: " + where + ": min_voltage " + format_number(lif.min_voltage()) +
                     " cannot be mapped (the chip's LIF floor is 0); use min_voltage 0");
  block.kind = CompartmentKind::lif;
  block.tau_rc = lif.tau_rc();
  block.tau_ref = lif.tau_ref();
  return chip_lif(block.tau_rc, block.tau_ref, dt, where);
}

ChipNeuron lower_spiking_rectified_linear(const NeuronType&, Block& block, double dt,
                                          const std::string&) {
  block.kind = CompartmentKind::integrate_and_fire;
  return chip_integrate_and_fire(dt);
}

struct ChipNeuronType {
  std::type_index type;
  const char* name;  // for the refusal of the others
  NeuronLowering lower;
};
const ChipNeuronType kChipNeuronTypes[] = {
    {typeid(Lif), "lif", lower_lif},
    {typeid(SpikingRectifiedLinear), "spiking_rectified_linear", lower_spiking_rectified_linear},
};

ChipNeuron lower_neuron(const NeuronType& type, Block& block, double dt, const std::string& where) {
  std::string names;
  for (const ChipNeuronType& t : kChipNeuronTypes) {
    if (t.type == std::type_index(typeid(type))) return t.lower(type, block, dt, where);
    names += (names.empty() ? "" : " and ") + std::string(t.name);
  }
  throw BuildError("loihi: " + where + ": neuron type '" + type.name() +
                   "' cannot run on the chip (it runs " + names + ")");
}

class Lowering {
 public:
  explicit Lowering(const BuiltModel& m) : m_(m) {
    chip_.dt = m.dt;
    chip_.solves.resize(m.connections.size());
    decode_neurons();
  }

  ChipModel run() {
    plan_learning();
    for (std::size_t e = 0; e < m_.ensembles.size(); ++e) ensemble(e);
    host_probes();
    for (std::size_t c = 0; c < m_.connections.size(); ++c) connection(c);
    finish_host();
    return std::move(chip_);
  }

 private:
  std::string ens_name(std::size_t e) const { return "ensemble '" + m_.ensembles[e].name + "'"; }
  std::string conn_name(const BuiltConnection& c) const { return "connection '" + c.label + "'"; }

  void decode_neurons() {
    const double dt = m_.dt;
    const ChipNeuron ifn = chip_integrate_and_fire(dt);
    double net = 0.0;
    for (int p = 0; p < kDecodePairs; ++p) {
      const double f = p / static_cast<double>(kDecodePairs - 1);
      const double c = kDecodeInterceptLow + f * (kDecodeInterceptHigh - kDecodeInterceptLow);
      const double r = kDecodeRateLow + f * (kDecodeRateHigh - kDecodeRateLow);
      dn_gain_[p] = r / (1.0 - c);
      dn_bias_[p] = -dn_gain_[p] * c;
      net += ifn.rate(dn_gain_[p] + dn_bias_[p]) - ifn.rate(-dn_gain_[p] + dn_bias_[p]);
    }
    // The on-minus-off spike count of a dimension's pairs, per step, is dt * net at value 1;
    // the post encoders are scaled so that it decodes to exactly 1 there.
    dn_scale_ = 1.0 / (dt * net);
  }

  void ensemble(std::size_t e) {
    const BuiltEnsemble& b = m_.ensembles[e];
    ChipEnsemble ce;
    ce.amplitude = b.neuron->amplitude();
    Block blk;
    blk.name = b.name;
    blk.object = b.name;
    blk.ensemble = e;
    const std::string where = ens_name(e);
    ce.neuron = lower_neuron(*b.neuron, blk, m_.dt, where);
    // Only spikes reach the chip from the host, so a host signal cannot be added to the
    // compartments' currents (see host_input): noise would be dropped or changed, so it is
    // refused.
    if (b.noise_node)
      throw BuildError("loihi: " + where +
                       ": noise (Ensemble.noise) cannot be mapped: only spikes reach the chip's "
                       "compartments from the host; run it on the reference backend");
    if (!b.initial_state.empty()) {
      std::vector<std::string> names;
      for (const auto& kv : b.initial_state) names.push_back(kv.first);
      // The chip's voltages are discretized per block after lowering, and its compartments
      // start at rest; mapping given voltages would need both, so they are refused, not dropped.
      throw BuildError("loihi: " + where + ": initial_state (" + join(names) +
                       ") cannot be mapped: every compartment starts at voltage 0 on the chip");
    }
    // nengo-loihi limits intercepts to 0.95 so that gains stay within the weights' range.
    ce.intercepts = b.intercepts.cwiseMin(kInterceptLimit);
    const auto clipped = (b.intercepts.array() > kInterceptLimit).count();
    if (clipped > 0) {
      try {
        b.neuron->gain_bias(b.max_rates, ce.intercepts, ce.gain, ce.bias);
      } catch (const ValidationError& e) {
        throw BuildError(
            "loihi: " + where + ": limiting intercepts to " + format_number(kInterceptLimit) +
            " needs new gains, but " + e.attr() + ": " + e.message() +
            " (an explicit gain and bias that never fire cannot be re-tuned for the chip)");
      }
      chip_.warnings.push_back(where + ": " + std::to_string(clipped) + " intercepts above " +
                               format_number(kInterceptLimit) +
                               " limited to it (as nengo-loihi does), changing their gains");
    } else {
      ce.gain = b.gain;
      ce.bias = b.bias;
    }
    ce.gain_ratio = ce.gain.cwiseQuotient(b.gain);
    ce.scaled_encoders = b.encoders.array().colwise() * (ce.gain.array() / b.radius);
    blk.bias = ce.bias;
    chip_.tuning.push_back(
        {ce.gain, ce.bias, [neuron = ce.neuron](const double* J, double* out, std::size_t k) {
           neuron.rates(J, out, k);
         }});
    ce.block = add_block(std::move(blk));
    ens_.push_back(std::move(ce));
  }

  std::size_t add_block(Block b) {
    chip_.blocks.push_back(std::move(b));
    return chip_.blocks.size() - 1;
  }

  std::size_t add_synapse(std::size_t block, BlockSynapse s) {
    chip_.blocks[block].synapses.push_back(std::move(s));
    return chip_.blocks[block].synapses.size() - 1;
  }

  void add_axon(std::size_t source, std::size_t target, std::size_t synapse,
                std::vector<std::int32_t> row_of) {
    chip_.axons.push_back({source, target, synapse, std::move(row_of)});
  }

  static std::vector<std::int32_t> identity_rows(std::size_t n) {
    std::vector<std::int32_t> r(n);
    for (std::size_t i = 0; i < n; ++i) r[i] = static_cast<std::int32_t>(i);
    return r;
  }

  // A Loihi compartment has one current filter, shared by every synapse into it.
  void set_filter(std::size_t block, double tau, const std::string& source) {
    Block& b = chip_.blocks[block];
    if (b.tau_s_source.empty()) {
      b.tau_s = tau;
      b.tau_s_source = source;
      return;
    }
    if (b.tau_s != tau)
      throw BuildError(
          "loihi: block '" + b.name + "': " + source + " needs an input filter of " +
          format_number(tau) + " s but " + b.tau_s_source + " set " + format_number(b.tau_s) +
          " s; a chip compartment has one current filter, so give them the same synapse");
  }

  double chip_tau(const BuiltConnection& c) const {
    // The chip's compartments have one first-order current filter: Lowpass (tau = 0 is no
    // filter, as none is) or nothing.
    if (c.synapse.kind != Synapse::Kind::lowpass && !c.synapse.is_none()) {
      const std::string what = c.synapse.kind == Synapse::Kind::alpha ? "an Alpha synapse"
                               : c.synapse.kind == Synapse::Kind::triangle
                                   ? "a Triangle synapse"
                                   : "a LinearFilter synapse";
      throw BuildError("loihi: " + conn_name(c) + ": " + what + " (" + c.synapse.describe() +
                       ") cannot run on the chip (its compartments have one first-order "
                       "current filter); use a Lowpass synapse");
    }
    if (c.delay_steps > 0)
      throw BuildError("loihi: " + conn_name(c) + ": a delay of " + std::to_string(c.delay_steps) +
                       " steps cannot run on the chip (the emulator, like nengo-loihi's, has no "
                       "synaptic delays)");
    return c.synapse.kind == Synapse::Kind::lowpass ? c.synapse.tau : 0.0;
  }

  // Probes read from compartment state stay on the chip; every other probe is fed on the
  // host by a connection (from a readout or a node).
  void host_probes() {
    chip_.host_probe_of.assign(m_.probes.size(), npos);
    for (std::size_t p = 0; p < m_.probes.size(); ++p) {
      const BuiltProbe& bp = m_.probes[p];
      if (bp.kind == BuiltProbe::Kind::weights) {
        chip_.weight_probes.push_back({p, learning_of_[bp.connection_index]});
        continue;
      }
      if (bp.kind == BuiltProbe::Kind::connection) {
        chip_.host_probe_of[p] = chip_.host.probes.size();
        chip_.host.probes.push_back(bp);
        continue;
      }
      if (bp.kind == BuiltProbe::Kind::current)
        throw BuildError("loihi: probe '" + bp.name +
                         "': the neurons' input current is not read from the chip (probe their "
                         "voltage or spikes)");
      std::vector<std::size_t> comps(bp.neuron_slice.begin(), bp.neuron_slice.end());
      const ChipEnsemble& ce = ens_[bp.ensemble_index];
      chip_.state_probes.push_back({p, ce.block, std::move(comps), ce.amplitude / m_.dt});
    }
  }

  std::size_t host_sink_index(const BuiltConnection& c) const {
    return c.sink == SinkKind::probe ? chip_.host_probe_of[c.sink_index] : c.sink_index;
  }

  // The host's copy of a connection from a node, with a probe sink renumbered.
  BuiltConnection host_copy(const BuiltConnection& c) const {
    BuiltConnection h = c;
    h.sink_index = host_sink_index(c);
    return h;
  }

  // The host's side of a connection that reads the chip's outputs [slot, slot + size): from
  // the chip node (numbered in finish_host) through W, with the connection's sink and synapse.
  BuiltConnection from_chip(const BuiltConnection& c, std::size_t slot, std::size_t size,
                            const Eigen::SparseMatrix<double>& W) const {
    NodeConnection source{npos, std::vector<std::size_t>(size), {}};
    for (std::size_t k = 0; k < size; ++k) source.slice[k] = slot + k;
    BuiltConnection h;
    h.label = c.label;
    h.kind = std::move(source);
    h.sink = c.sink;
    h.sink_index = host_sink_index(c);
    h.weights = W;  // Eigen's SparseMatrix has no move assignment
    h.synapse = c.synapse;
    h.delay_steps = c.delay_steps;
    return h;
  }

  // Learning connections (PES) get a learning synapse each and their errors slots in the
  // chip node's input, assigned before any connection is lowered, since an error connection
  // may come before the connection it teaches. What the chip cannot learn is refused here.
  void plan_learning() {
    learning_of_.assign(m_.connections.size(), npos);
    for (std::size_t ci = 0; ci < m_.connections.size(); ++ci) {
      const BuiltConnection& c = m_.connections[ci];
      if (c.learned_encoders)
        throw BuildError("loihi: " + conn_name(c) +
                         ": Voja cannot run on the chip (the chip's encoders are fixed); run it "
                         "on the reference backend");
      const LearnedConnection* learned = c.learned();
      if (!learned) continue;
      const Pes* pes = std::get_if<Pes>(&learned->rule);
      if (!pes)
        throw BuildError("loihi: " + conn_name(c) + ": " + rule_name(learned->rule) +
                         " cannot run on the chip (nefsim's chip learns with PES only); run it "
                         "on the reference backend");
      if (!learned->decoded())
        throw BuildError("loihi: " + conn_name(c) +
                         ": PES from an ensemble's neurons cannot run on the chip (it learns "
                         "decoders); learn from the ensemble's decoded value");
      const Synapse& pre_synapse = pes->pre_synapse;
      if (pre_synapse.kind != Synapse::Kind::lowpass)
        throw BuildError("loihi: " + conn_name(c) +
                         ": PES on the chip needs a Lowpass pre_synapse (the chip's trace is a "
                         "first-order filter), got " +
                         pre_synapse.describe());
      if (pre_synapse.tau < m_.dt)
        throw BuildError("loihi: " + conn_name(c) + ": the pre_synapse tau " +
                         format_number(pre_synapse.tau) + " s is below the step " +
                         format_number(m_.dt) + " s, too short for the chip's trace");
      if (c.sink == SinkKind::neurons)
        throw BuildError("loihi: " + conn_name(c) +
                         ": PES into an ensemble's neurons cannot run on the chip (nengo-loihi "
                         "refuses it too); learn into the ensemble or a node");
      LearningSynapse ls;
      ls.label = conn_name(c);
      ls.connection = ci;
      ls.dims = learned->rows.size();
      ls.error_slot = chip_.error_in_size;
      chip_.error_in_size += ls.dims;
      ls.trace_tau_steps = pre_synapse.tau / m_.dt;
      learning_of_[ci] = chip_.learning.size();
      chip_.learning.push_back(std::move(ls));
    }
  }

  // Each kind of connection is lowered by its own function, chosen here once.
  void connection(std::size_t ci) {
    const BuiltConnection& c = m_.connections[ci];
    if (c.sink == SinkKind::learning_rule) return error_input(ci);
    std::visit(Overloaded{
                   [&](const DecodedConnection& d) { decoded_connection(ci, d); },
                   [&](const NeuronConnection& n) { neuron_connection(c, n); },
                   [&](const LearnedConnection&) { learned_connection(ci); },
                   [&](const NodeConnection&) { node_connection(c); },
               },
               c.kind);
  }

  static bool chip_sink(const BuiltConnection& c) {
    return c.sink == SinkKind::ensemble || c.sink == SinkKind::neurons;
  }
  // Spikes carry no 1/dt height on the chip: weights absorb it (and the amplitude).
  double per_spike(std::size_t ensemble) const { return ens_[ensemble].amplitude / m_.dt; }

  void node_connection(const BuiltConnection& c) {
    if (chip_sink(c)) host_input(c);
    else chip_.host.connections.push_back(host_copy(c));
  }

  void decoded_connection(std::size_t ci, const DecodedConnection& d) {
    const BuiltConnection& c = m_.connections[ci];
    const Eigen::MatrixXd D = resolve(ci, d);  // mid x n_pre
    if (!chip_sink(c)) {
      decoded_readout(c, d, D);
    } else if (c.sink == SinkKind::ensemble) {
      decoded_to_ensemble(c, d.ensemble, d.problem->transform * D);
    } else {
      const Eigen::MatrixXd W =
          ens_[c.sink_index].gain_ratio.asDiagonal() * (d.problem->transform * D);
      direct_weights(c, d.ensemble, W);
    }
  }

  void neuron_connection(const BuiltConnection& c, const NeuronConnection& n) {
    const Eigen::MatrixXd W(c.weights);
    if (!chip_sink(c)) {
      spike_readout(c, n.ensemble);
    } else if (c.sink == SinkKind::ensemble) {
      direct_weights(c, n.ensemble, ens_[c.sink_index].scaled_encoders * W);
    } else {
      direct_weights(c, n.ensemble, ens_[c.sink_index].gain_ratio.asDiagonal() * W);
    }
  }

  // Decoders for the chip: the connection's own problem solved against the chip's rates.
  // Explicit decoders (a problem without a solver) are used as given.
  Eigen::MatrixXd resolve(std::size_t ci, const DecodedConnection& d) {
    const auto& prob = *d.problem;
    if (!prob.solver) {
      chip_.solves[ci] = d.solve;
      return d.decoders;
    }
    SolveInfo info;
    Eigen::MatrixXd D = chip_decoders(m_.connections[ci], d, prob.targets, info);
    chip_.solves[ci] =
        SolveReport{info.rmses, info.seconds, static_cast<std::size_t>(prob.eval_points.rows()),
                    prob.solver->describe(), info.method};
    return D;
  }

  // Decoders of the connection's pre for `targets` at its eval points, on the chip's curves.
  Eigen::MatrixXd chip_decoders(const BuiltConnection& c, const DecodedConnection& d,
                                const Eigen::MatrixXd& targets, SolveInfo& info) {
    const ChipEnsemble& pre = ens_[d.ensemble];
    const auto& prob = *d.problem;
    if (!prob.solver)
      throw BuildError("loihi: " + conn_name(c) +
                       ": explicit decoders leave no eval points to scale a learned "
                       "connection's weights by; give it a solver");
    const TuningCurves tuning{
        m_.ensembles[d.ensemble].encoders, pre.intercepts, pre.scaled_encoders, pre.bias,
        [&](const double* J, double* out, std::size_t k) { pre.neuron.rates(J, out, k); }};
    try {
      return cache_.solve(d.ensemble, *prob.solver, tuning, prob.eval_points, targets, info);
    } catch (const Error& e) {
      throw BuildError("loihi: " + conn_name(c) +
                       ": decoder solve against the chip's tuning curves failed: " + e.what());
    }
  }

  // A non-spiking readout block of 2 d compartments, on and off, whose voltages are D's
  // decoded values (d x n, per Nengo spike output) over `scale`, fed by the pre's neurons
  // through synapse `syn` (its weights filled here), and d slots in the chip's host output.
  // Returns the block; its slot is readouts.back().slot.
  std::size_t readout(const std::string& name, std::size_t pre_ensemble, const Eigen::MatrixXd& D,
                      double scale, BlockSynapse syn) {
    const std::size_t d = static_cast<std::size_t>(D.rows()),
                      n = static_cast<std::size_t>(D.cols());
    const double per = per_spike(pre_ensemble);
    Block blk;
    blk.name = name;
    blk.object = m_.ensembles[pre_ensemble].name;
    blk.kind = CompartmentKind::nonspiking;
    blk.bias = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(2 * d));
    blk.vth = kReadoutThreshold;
    blk.tau_s_source = "its readout";
    syn.weights.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(2 * d));
    for (std::size_t k = 0; k < d; ++k) {
      syn.weights.col(static_cast<Eigen::Index>(2 * k)) =
          D.row(static_cast<Eigen::Index>(k)).transpose() * (per / scale);
      syn.weights.col(static_cast<Eigen::Index>(2 * k + 1)) =
          -syn.weights.col(static_cast<Eigen::Index>(2 * k));
    }
    blk.synapses.push_back(std::move(syn));
    const std::size_t b = add_block(std::move(blk));
    add_axon(ens_[pre_ensemble].block, b, 0, identity_rows(n));
    chip_.readouts.push_back(
        {Readout::Kind::decoded, chip_.blocks[b].name, b, chip_.host_out_size, d, scale});
    chip_.host_out_size += d;
    return b;
  }

  // A learning connection (PES): a non-spiking readout like decoded_readout's, whose synapse
  // from the pre neurons learns (nengo-loihi builds the same block); the host takes its value
  // to the post through the connection's synapse. A post ensemble receives it back as on/off
  // spikes (nengo-loihi moves such a post to the host instead; here it stays on the chip, a
  // relay that adds the host input's delay and decode filter).
  void learned_connection(std::size_t ci) {
    const BuiltConnection& c = m_.connections[ci];
    const LearnedConnection& learn = *c.learned();
    const DecodedConnection& dec = *learn.decoded();  // plan_learning refused the others
    const BuiltEnsemble& pre = m_.ensembles[dec.ensemble];
    const double per = per_spike(dec.ensemble);
    const std::size_t d = learn.rows.size(), n = pre.n_neurons;
    const Eigen::MatrixXd transform(dec.problem->transform);  // small: the learned rows x d
    Eigen::MatrixXd T(static_cast<Eigen::Index>(d), transform.cols());
    for (std::size_t r = 0; r < d; ++r)
      T.row(static_cast<Eigen::Index>(r)) = transform.row(static_cast<Eigen::Index>(learn.rows[r]));
    const Eigen::MatrixXd initial = T * resolve(ci, dec);  // L at t = 0, on the chip's curves
    // The readout's scale: the largest target, the pre's radius or a post ensemble's, so that
    // learned values within it keep the readout well below its threshold.
    double scale = pre.radius;
    if (dec.problem->targets.size())
      scale = std::max(scale, (dec.problem->targets * T.transpose()).cwiseAbs().maxCoeff());
    if (c.sink == SinkKind::ensemble) scale = std::max(scale, m_.ensembles[c.sink_index].radius);
    // Learned weights must fit the 8-bit mantissa: it covers twice the weights that decode
    // the pre's value at full scale (its identity decoders), or the initial ones if larger.
    SolveInfo info;
    const Eigen::MatrixXd unit = chip_decoders(c, dec, dec.problem->eval_points / pre.radius, info);
    BlockSynapse syn{c.label + " (learning decoders)", ci, {}};
    syn.weight_limit =
        std::max(2.0 * unit.cwiseAbs().maxCoeff(), initial.cwiseAbs().maxCoeff() / scale) * per;
    syn.learning = true;
    const std::size_t b =
        readout(c.label + ": learning readout", dec.ensemble, initial, scale, std::move(syn));
    const std::size_t slot = chip_.readouts.back().slot;

    LearningSynapse& ls = chip_.learning[learning_of_[ci]];
    ls.block = b;
    ls.synapse = 0;
    ls.pre_block = ens_[dec.ensemble].block;
    ls.scale = scale;
    ls.per_spike = per;
    // Nengo's step: delta L = -(learning_rate dt / n) e a; in readout weights (L x per_spike /
    // scale) and over the 4 steps of a learning epoch.
    ls.rate = 4.0 * std::get<Pes>(learn.rule).learning_rate * m_.dt / static_cast<double>(n) * per /
              scale;

    // On the host: readout slot r goes to the post's row rows[r].
    const std::size_t sink_size = static_cast<std::size_t>(c.weights.rows());
    std::vector<Eigen::Triplet<double>> trip;
    for (std::size_t r = 0; r < d; ++r)
      trip.emplace_back(static_cast<int>(learn.rows[r]), static_cast<int>(r),
                        learn.row_scale[static_cast<Eigen::Index>(r)]);
    Eigen::SparseMatrix<double> W(static_cast<Eigen::Index>(sink_size),
                                  static_cast<Eigen::Index>(d));
    W.setFromTriplets(trip.begin(), trip.end());
    BuiltConnection h = from_chip(c, slot, d, W);
    if (c.sink == SinkKind::ensemble) host_input(h, ci);
    else chip_.host.connections.push_back(std::move(h));
  }

  // An error into a learning rule: computed on the host (from a node, or from an ensemble
  // through a readout) and sent into the rule's error slots of the chip node's input.
  void error_input(std::size_t ci) {
    const BuiltConnection& c = m_.connections[ci];
    std::visit(Overloaded{
                   [&](const NodeConnection&) { chip_.host.connections.push_back(host_copy(c)); },
                   [&](const DecodedConnection& d) { decoded_readout(c, d, resolve(ci, d)); },
                   [&](const NeuronConnection& n) { spike_readout(c, n.ensemble); },
                   // The graph check refuses a learning connection as an error.
                   [&](const LearnedConnection&) {
                     throw InternalError("a learning connection feeds a learning rule");
                   },
               },
               c.kind);
    BuiltConnection& h = chip_.host.connections.back();
    h.sink = SinkKind::node;
    h.sink_index = npos;
    error_hosts_.emplace_back(chip_.host.connections.size() - 1,
                              chip_.learning[learning_of_[c.sink_index]].error_slot);
  }

  // Node -> ensemble: the host applies transform, function, synapse and 1/radius, then
  // on/off-encodes each value into spikes; on the chip the pairs drive +-encoders (their
  // net spike count per step is the value, so the scale is 1), filtered by decode_tau.
  void host_input(const BuiltConnection& c) { host_input(c, connection_index(c)); }
  void host_input(const BuiltConnection& c, std::size_t index) {
    if (c.sink == SinkKind::neurons)
      throw BuildError("loihi: " + conn_name(c) +
                       ": a node cannot drive an ensemble's neurons on the chip; connect it "
                       "to the ensemble (its value is spike-encoded on the host)");
    const std::size_t e = c.sink_index;
    const BuiltEnsemble& post = m_.ensembles[e];
    const std::size_t d = post.dimensions, slot = chip_.host_in_size;
    chip_.host_in_size += d;
    BuiltConnection h = host_copy(c);
    h.sink = SinkKind::node;
    h.sink_index = npos;  // the chip node, numbered in finish_host
    h.weights = rows_moved(c.weights / post.radius, slot, slot + d);
    chip_.host.connections.push_back(std::move(h));

    const ChipEnsemble& ce = ens_[e];
    Eigen::MatrixXd rows(2 * d, post.n_neurons);
    for (std::size_t k = 0; k < d; ++k) {
      const Eigen::VectorXd enc =
          post.encoders.col(static_cast<Eigen::Index>(k)).cwiseProduct(ce.gain);
      rows.row(static_cast<Eigen::Index>(2 * k)) = enc.transpose();
      rows.row(static_cast<Eigen::Index>(2 * k + 1)) = -enc.transpose();
    }
    const std::size_t syn =
        add_synapse(ce.block, {c.label + " (host input)", index, std::move(rows)});
    set_filter(ce.block, kDecodeTau, "the host input " + conn_name(c));
    chip_.inputs.push_back({c.label, slot, d, ce.block, syn});
  }

  std::size_t connection_index(const BuiltConnection& c) const {
    return static_cast<std::size_t>(&c - m_.connections.data());
  }

  // Ensemble -> host (a node or a probe): a readout of the decoded value; the host applies
  // the transform and the connection's synapse.
  void decoded_readout(const BuiltConnection& c, const DecodedConnection& d,
                       const Eigen::MatrixXd& D) {
    // The readout's values stay near +-1 whatever the function's range (nengo-loihi divides
    // by the radius, which a function such as x^2 can exceed).
    const double max_target =
        d.problem->targets.size() ? d.problem->targets.cwiseAbs().maxCoeff() : 0.0;
    const double scale = max_target > 0 ? max_target : 1.0;
    const std::string name =
        (c.sink == SinkKind::probe ? "probe " + m_.probes[c.sink_index].name : c.label) +
        ": readout";
    readout(name, d.ensemble, D, scale, {c.label + " (decoders)", connection_index(c), {}});
    chip_.host.connections.push_back(from_chip(
        c, chip_.readouts.back().slot, static_cast<std::size_t>(D.rows()), d.problem->transform));
  }

  // Neurons -> host: the ensemble's spikes (1/dt each) sent to the host once per ensemble,
  // where each such connection applies its weights and synapse.
  void spike_readout(const BuiltConnection& c, std::size_t ensemble) {
    ChipEnsemble& pre = ens_[ensemble];
    const std::size_t n = m_.ensembles[ensemble].n_neurons;
    if (pre.spike_readout == npos) {
      pre.spike_readout = chip_.readouts.size();
      chip_.readouts.push_back({Readout::Kind::spikes, m_.ensembles[ensemble].name + " spikes",
                                pre.block, chip_.host_out_size, n, pre.amplitude / m_.dt});
      chip_.host_out_size += n;
    }
    chip_.host.connections.push_back(
        from_chip(c, chip_.readouts[pre.spike_readout].slot, n, c.weights));
  }

  // Pre spikes straight into the post compartments: W (n_post x n_pre, in current units of
  // the post neurons per unit of Nengo spike output) times the spike's worth.
  void direct_weights(const BuiltConnection& c, std::size_t pre_ensemble,
                      const Eigen::MatrixXd& W) {
    const double tau = chip_tau(c);
    const std::size_t post = ens_[c.sink_index].block, pre = ens_[pre_ensemble].block;
    const std::size_t syn = add_synapse(post, {c.label + " (weights)", connection_index(c),
                                               W.transpose() * per_spike(pre_ensemble)});
    set_filter(post, tau, conn_name(c));
    add_axon(pre, post, syn, identity_rows(static_cast<std::size_t>(W.cols())));
  }

  // Ensemble -> ensemble, decoded: decode neurons (10 on/off integrate-and-fire pairs per
  // used dimension, filtered by the connection's synapse) represent value / post radius;
  // all on neurons of a dimension share one axon into the post's encoder synapse, and all
  // off neurons another (filtered by decode_tau).
  void decoded_to_ensemble(const BuiltConnection& c, std::size_t e_pre, const Eigen::MatrixXd& W) {
    const double tau = chip_tau(c);
    const double per_spike = this->per_spike(e_pre);
    const std::size_t e_post = c.sink_index;
    const BuiltEnsemble& post = m_.ensembles[e_post];
    std::vector<std::size_t> dims;
    for (Eigen::Index k = 0; k < W.rows(); ++k)
      if (W.row(k).cwiseAbs().maxCoeff() > 0) dims.push_back(static_cast<std::size_t>(k));
    if (dims.empty()) return;  // a zero transform: nothing reaches the post
    const std::size_t per_dim = 2 * kDecodePairs, n_pre = static_cast<std::size_t>(W.cols());
    Block blk;
    blk.name = c.label + ": decode neurons";
    blk.object = m_.ensembles[e_pre].name;
    blk.kind = CompartmentKind::integrate_and_fire;
    blk.bias.resize(static_cast<Eigen::Index>(per_dim * dims.size()));
    Eigen::MatrixXd w(n_pre, per_dim * dims.size());
    std::vector<std::int32_t> to_post(per_dim * dims.size());
    for (std::size_t a = 0; a < dims.size(); ++a)
      for (int p = 0; p < kDecodePairs; ++p) {
        const std::size_t on = a * per_dim + 2 * static_cast<std::size_t>(p), off = on + 1;
        blk.bias[static_cast<Eigen::Index>(on)] = blk.bias[static_cast<Eigen::Index>(off)] =
            dn_bias_[p];
        const Eigen::VectorXd col = W.row(static_cast<Eigen::Index>(dims[a])).transpose() *
                                    (dn_gain_[p] * per_spike / post.radius);
        w.col(static_cast<Eigen::Index>(on)) = col;
        w.col(static_cast<Eigen::Index>(off)) = -col;
        to_post[on] = static_cast<std::int32_t>(2 * dims[a]);
        to_post[off] = static_cast<std::int32_t>(2 * dims[a] + 1);
      }
    blk.synapses.push_back({c.label + " (decoders)", connection_index(c), std::move(w)});
    const std::size_t dn = add_block(std::move(blk));
    set_filter(dn, tau, conn_name(c));
    add_axon(ens_[e_pre].block, dn, 0, identity_rows(n_pre));

    ChipEnsemble& ce = ens_[e_post];
    if (ce.decode_synapse == npos) {
      Eigen::MatrixXd rows(2 * post.dimensions, post.n_neurons);
      for (std::size_t k = 0; k < post.dimensions; ++k) {
        const Eigen::VectorXd enc =
            post.encoders.col(static_cast<Eigen::Index>(k)).cwiseProduct(ce.gain) * dn_scale_;
        rows.row(static_cast<Eigen::Index>(2 * k)) = enc.transpose();
        rows.row(static_cast<Eigen::Index>(2 * k + 1)) = -enc.transpose();
      }
      ce.decode_synapse =
          add_synapse(ce.block, {post.name + " decode-neuron encoders", npos, std::move(rows)});
    }
    set_filter(ce.block, kDecodeTau, "the decode neurons of " + conn_name(c));
    add_axon(dn, ce.block, ce.decode_synapse, std::move(to_post));
  }

  // The host model: the model's nodes, the chip as one more node evaluated first (its output
  // is the state read at the start of the step), and the host connections resized to it.
  void finish_host() {
    BuiltModel& h = chip_.host;
    h.dt = m_.dt;
    h.seed = m_.seed;
    h.nodes = m_.nodes;
    chip_.chip_node = h.nodes.size();
    const std::size_t in_size = chip_.host_in_size + chip_.error_in_size;
    h.nodes.push_back({"loihi", in_size, chip_.host_out_size, false, nullptr});
    h.order.push_back({BuiltModel::Unit::Kind::node, chip_.chip_node});
    for (const auto& u : m_.order)
      if (u.kind == BuiltModel::Unit::Kind::node) h.order.push_back(u);
    // Errors go after the host inputs, whose count is known only now.
    for (const auto& [index, slot] : error_hosts_) {
      Eigen::SparseMatrix<double>& W = h.connections[index].weights;
      W = rows_moved(W, chip_.host_in_size + slot, in_size);
    }
    for (BuiltConnection& c : h.connections) {
      if (auto* source = std::get_if<NodeConnection>(&c.kind); source && source->node == npos)
        source->node = chip_.chip_node;
      if (c.sink_index == npos) {
        c.sink_index = chip_.chip_node;
        c.weights.conservativeResize(static_cast<Eigen::Index>(in_size), c.weights.cols());
      }
    }
  }

  const BuiltModel& m_;
  ChipModel chip_;
  std::vector<ChipEnsemble> ens_;
  DecoderCache cache_;
  std::vector<std::size_t> learning_of_;  // per model connection: its ChipModel::learning entry
  std::vector<std::pair<std::size_t, std::size_t>> error_hosts_;  // host connection, error slot
  double dn_gain_[kDecodePairs], dn_bias_[kDecodePairs], dn_scale_ = 1.0;
};

}  // namespace

ChipModel lower(const BuiltModel& model) { return Lowering(model).run(); }

}  // namespace nefsim::loihi
