// Lowering (loihi.md §4, after nengo-loihi builder/connection.py): ensembles become blocks
// of LIF compartments; decoded ensemble -> ensemble connections pass through on/off decode
// neurons; host -> chip values are on/off spike-encoded on the host; chip -> host values are
// read from non-spiking readout compartments (or as spikes); nodes stay on the host.

#include <algorithm>
#include <cmath>
#include <map>

#include "chip_model.hpp"
#include "loihi_rates.hpp"
#include "nefsim/core/decoder_solve.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"

namespace nefsim::loihi {
namespace {

// nengo-loihi's defaults (loihi.md §4): the filter on decode-neuron and host-input synapses,
// the intercept limit, and the Preset10 decode neurons (10 on/off pairs per dimension).
constexpr double kDecodeTau = 0.005;
constexpr double kInterceptLimit = 0.95;
constexpr int kDecodePairs = 10;
constexpr double kDecodeInterceptLow = -1.171, kDecodeInterceptHigh = 0.484;
constexpr double kDecodeRateLow = 171.2, kDecodeRateHigh = 74.6;
// A readout compartment's threshold in float units: values stay within about +-1, so it
// never fires (nengo-loihi's vth_nonspiking).
constexpr double kReadoutVth = 10.0;

struct ChipEnsemble {
  std::size_t block = 0;
  ChipNeuron neuron;
  double amplitude = 1.0;
  Eigen::VectorXd intercepts, gain, bias;  // after the intercept limit
  Eigen::MatrixXd scaled_encoders;  // encoders * gain / radius, with these gains
  Eigen::VectorXd gain_ratio;       // chip gain / reference gain, for neuron-sink weights
  std::size_t decode_synapse = npos;  // the shared decode-neuron encoder synapse, once made
  std::size_t spike_readout = npos;   // the shared spike readout, once made
};

class Lowering {
 public:
  explicit Lowering(const BuiltModel& m) : m_(m) {
    chip_.dt = m.dt;
    chip_.solves.resize(m.connections.size());
    decode_neurons();
  }

  ChipModel run() {
    refuse_learning();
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
      const double f = p / double(kDecodePairs - 1);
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
    const auto params = b.neuron->params();
    const auto param = [&](const char* k, double dflt) {
      const auto it = params.find(k);
      return it == params.end() ? dflt : it->second;
    };
    ChipEnsemble ce;
    ce.amplitude = param("amplitude", 1.0);
    Block blk;
    blk.name = b.name;
    blk.object = b.name;
    blk.ensemble = e;
    const std::string where = ens_name(e);
    if (b.neuron->name() == "lif") {
      if (param("min_voltage", 0.0) != 0.0)
        throw BuildError("loihi: " + where + ": min_voltage " + format_number(param("min_voltage", 0)) +
                         " cannot be mapped (the chip's LIF floor is 0); use min_voltage 0");
      blk.kind = CompartmentKind::lif;
      blk.tau_rc = param("tau_rc", 0.02);
      blk.tau_ref = param("tau_ref", 0.002);
      ce.neuron = chip_lif(blk.tau_rc, blk.tau_ref, m_.dt, where);
    } else if (b.neuron->name() == "spiking_rectified_linear") {
      blk.kind = CompartmentKind::integrate_and_fire;
      ce.neuron = chip_integrate_and_fire(m_.dt);
    } else {
      throw BuildError("loihi: " + where + ": neuron type '" + b.neuron->name() +
                       "' cannot run on the chip (it runs lif and spiking_rectified_linear)");
    }
    // nengo-loihi limits intercepts to 0.95 so that gains stay within the weights' range.
    ce.intercepts = b.intercepts.cwiseMin(kInterceptLimit);
    const auto clipped = (b.intercepts.array() > kInterceptLimit).count();
    if (clipped > 0) {
      b.neuron->gain_bias(b.max_rates, ce.intercepts, ce.gain, ce.bias);
      chip_.warnings.push_back(where + ": " + std::to_string(clipped) + " intercepts above " +
                               format_number(kInterceptLimit) + " limited to it (as nengo-loihi does), changing their gains");
    } else {
      ce.gain = b.gain;
      ce.bias = b.bias;
    }
    ce.gain_ratio = ce.gain.cwiseQuotient(b.gain);
    ce.scaled_encoders = b.encoders.array().colwise() * (ce.gain.array() / b.radius);
    blk.bias = ce.bias;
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

  void add_axon(std::size_t source, std::size_t target, std::size_t synapse, std::vector<std::int32_t> row_of) {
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
      throw BuildError("loihi: block '" + b.name + "': " + source + " needs an input filter of " + format_number(tau) +
                       " s but " + b.tau_s_source + " set " + format_number(b.tau_s) +
                       " s; a chip compartment has one current filter, so give them the same synapse");
  }

  double chip_tau(const BuiltConnection& c) const {
    if (c.synapse.kind == Synapse::Kind::alpha)
      throw BuildError("loihi: " + conn_name(c) + ": an Alpha synapse cannot run on the chip (its compartments have one "
                       "first-order current filter); use a Lowpass synapse");
    if (c.delay_steps > 0)
      throw BuildError("loihi: " + conn_name(c) + ": a delay of " + std::to_string(c.delay_steps) +
                       " steps cannot run on the chip (the emulator, like nengo-loihi's, has no synaptic delays)");
    return c.synapse.kind == Synapse::Kind::lowpass ? c.synapse.tau : 0.0;
  }

  // Probes read from compartment state stay on the chip; every other probe is fed on the
  // host by a connection (from a readout or a node).
  void host_probes() {
    chip_.host_probe_of.assign(m_.probes.size(), npos);
    for (std::size_t p = 0; p < m_.probes.size(); ++p) {
      const BuiltProbe& bp = m_.probes[p];
      if (bp.kind == BuiltProbe::Kind::connection) {
        chip_.host_probe_of[p] = chip_.host.probes.size();
        chip_.host.probes.push_back(bp);
        continue;
      }
      std::vector<std::size_t> comps(bp.neuron_slice.begin(), bp.neuron_slice.end());
      const ChipEnsemble& ce = ens_[bp.ensemble_index];
      chip_.state_probes.push_back({p, ce.block, std::move(comps), ce.amplitude / m_.dt});
    }
  }

  // The host's copy of a connection, with a probe sink renumbered.
  BuiltConnection host_copy(const BuiltConnection& c) const {
    BuiltConnection h = c;
    h.problem.reset();
    if (h.sink == SinkKind::probe) h.sink_index = chip_.host_probe_of[c.sink_index];
    return h;
  }

  // On Loihi, PES runs on the cores' learning engines: pre traces every 2 steps, weight
  // updates every 4, the error sent from the host rounded to +-127 after x100 (loihi.md 1d,
  // step 2). This emulator does not model that engine, so it refuses rather than run the
  // connection with frozen weights.
  void refuse_learning() const {
    for (const BuiltConnection& c : m_.connections)
      if (c.learning)
        throw BuildError("loihi: " + conn_name(c) + " learns with " + c.learning->rule.describe() +
                         "; the loihi backend does not run learning rules (its emulator has no model of the "
                         "chip's learning engine); run this model with --backend reference");
  }

  void connection(std::size_t ci) {
    const BuiltConnection& c = m_.connections[ci];
    const bool chip_sink = c.sink == SinkKind::ensemble || c.sink == SinkKind::neurons;
    if (c.source == SourceKind::node) {
      if (!chip_sink) {
        chip_.host.connections.push_back(host_copy(c));
      } else {
        host_input(c);
      }
      return;
    }
    const ChipEnsemble& pre = ens_[c.source_index];
    // Spikes carry no 1/dt height on the chip: weights absorb it (and the amplitude).
    const double per_spike = pre.amplitude / m_.dt;
    if (c.problem) {
      const Eigen::MatrixXd D = resolve(ci);  // mid x n_pre
      if (!chip_sink) {
        decoded_readout(c, D, per_spike);
      } else if (c.sink == SinkKind::ensemble) {
        decoded_to_ensemble(c, c.problem->transform * D, per_spike);
      } else {
        const Eigen::MatrixXd W = ens_[c.sink_index].gain_ratio.asDiagonal() * (c.problem->transform * D);
        direct_weights(c, W, per_spike);
      }
      return;
    }
    const Eigen::MatrixXd W(c.weights);
    if (!chip_sink) {
      spike_readout(c);
    } else if (c.sink == SinkKind::ensemble) {
      direct_weights(c, ens_[c.sink_index].scaled_encoders * W, per_spike);
    } else {
      direct_weights(c, ens_[c.sink_index].gain_ratio.asDiagonal() * W, per_spike);
    }
  }

  // Decoders for the chip: the connection's own problem solved against the chip's rates.
  Eigen::MatrixXd resolve(std::size_t ci) {
    const BuiltConnection& c = m_.connections[ci];
    const ChipEnsemble& pre = ens_[c.source_index];
    const auto& prob = *c.problem;
    const TuningCurves tuning{m_.ensembles[c.source_index].encoders, pre.intercepts, pre.scaled_encoders, pre.bias,
                              [&](const double* J, double* out, std::size_t k) { pre.neuron.rates(J, out, k); }};
    SolveInfo info;
    Eigen::MatrixXd D;
    try {
      D = cache_.solve(c.source_index, *prob.solver, tuning, prob.eval_points, prob.targets, info);
    } catch (const Error& e) {
      throw BuildError("loihi: " + conn_name(c) + ": decoder solve against the chip's tuning curves failed: " + e.what());
    }
    chip_.solves[ci] = SolveReport{info.rmses, info.seconds, static_cast<std::size_t>(prob.eval_points.rows()),
                                   prob.solver->describe(), info.method};
    return D;
  }

  // Node -> ensemble: the host applies transform, function, synapse and 1/radius, then
  // on/off-encodes each value into spikes; on the chip the pairs drive +-encoders (their
  // net spike count per step is the value, so the scale is 1), filtered by decode_tau.
  void host_input(const BuiltConnection& c) {
    if (c.sink == SinkKind::neurons)
      throw BuildError("loihi: " + conn_name(c) + ": a node cannot drive an ensemble's neurons on the chip; connect it "
                       "to the ensemble (its value is spike-encoded on the host)");
    const std::size_t e = c.sink_index;
    const BuiltEnsemble& post = m_.ensembles[e];
    const std::size_t d = post.dimensions, slot = chip_.host_in_size;
    chip_.host_in_size += d;
    BuiltConnection h = host_copy(c);
    h.sink = SinkKind::node;
    h.sink_index = npos;  // the chip node, numbered in finish_host
    Eigen::SparseMatrix<double> W = c.weights / post.radius;
    h.weights.resize(static_cast<Eigen::Index>(slot + d), W.cols());
    std::vector<Eigen::Triplet<double>> trip;
    for (int col = 0; col < W.outerSize(); ++col)
      for (Eigen::SparseMatrix<double>::InnerIterator it(W, col); it; ++it)
        trip.emplace_back(static_cast<int>(slot) + static_cast<int>(it.row()), col, it.value());
    h.weights.setFromTriplets(trip.begin(), trip.end());
    chip_.host.connections.push_back(std::move(h));

    const ChipEnsemble& ce = ens_[e];
    Eigen::MatrixXd rows(2 * d, post.n_neurons);
    for (std::size_t k = 0; k < d; ++k) {
      const Eigen::VectorXd enc = post.encoders.col(static_cast<Eigen::Index>(k)).cwiseProduct(ce.gain);
      rows.row(static_cast<Eigen::Index>(2 * k)) = enc.transpose();
      rows.row(static_cast<Eigen::Index>(2 * k + 1)) = -enc.transpose();
    }
    const std::size_t syn = add_synapse(ce.block, {c.label + " (host input)", connection_index(c), std::move(rows)});
    set_filter(ce.block, kDecodeTau, "the host input " + conn_name(c));
    chip_.inputs.push_back({c.label, slot, d, ce.block, syn});
  }

  std::size_t connection_index(const BuiltConnection& c) const {
    return static_cast<std::size_t>(&c - m_.connections.data());
  }

  // Ensemble -> host (a node or a probe): a non-spiking readout of 2 mid compartments, on
  // and off, whose voltage is the decoded value over `scale`; the host applies the transform
  // and the connection's synapse.
  void decoded_readout(const BuiltConnection& c, const Eigen::MatrixXd& D, double per_spike) {
    const ChipEnsemble& pre = ens_[c.source_index];
    const std::size_t mid = static_cast<std::size_t>(D.rows()), n = static_cast<std::size_t>(D.cols());
    // The readout's values stay near +-1 whatever the function's range (nengo-loihi divides
    // by the radius, which a function such as x^2 can exceed).
    const double max_target = c.problem->targets.size() ? c.problem->targets.cwiseAbs().maxCoeff() : 0.0;
    const double scale = max_target > 0 ? max_target : 1.0;
    Block blk;
    blk.name = (c.sink == SinkKind::probe ? "probe " + m_.probes[c.sink_index].name : c.label) + ": readout";
    blk.object = m_.ensembles[c.source_index].name;
    blk.kind = CompartmentKind::nonspiking;
    blk.bias = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(2 * mid));
    blk.vth = kReadoutVth;
    blk.tau_s_source = "its readout";
    Eigen::MatrixXd w(n, 2 * mid);
    for (std::size_t k = 0; k < mid; ++k) {
      w.col(static_cast<Eigen::Index>(2 * k)) = D.row(static_cast<Eigen::Index>(k)).transpose() * (per_spike / scale);
      w.col(static_cast<Eigen::Index>(2 * k + 1)) = -w.col(static_cast<Eigen::Index>(2 * k));
    }
    blk.synapses.push_back({c.label + " (decoders)", connection_index(c), std::move(w)});
    const std::size_t b = add_block(std::move(blk));
    add_axon(pre.block, b, 0, identity_rows(n));
    const std::size_t slot = chip_.host_out_size;
    chip_.host_out_size += mid;
    chip_.readouts.push_back({Readout::Kind::decoded, chip_.blocks[b].name, b, slot, mid, scale});
    BuiltConnection h = host_copy(c);
    h.source = SourceKind::node;
    h.source_index = npos;
    h.source_slice.resize(mid);
    for (std::size_t k = 0; k < mid; ++k) h.source_slice[k] = slot + k;
    h.weights = c.problem->transform.sparseView(1.0, 0.0);
    h.decoders.resize(0, 0);
    chip_.host.connections.push_back(std::move(h));
  }

  // Neurons -> host: the ensemble's spikes (1/dt each) sent to the host once per ensemble,
  // where each such connection applies its weights and synapse.
  void spike_readout(const BuiltConnection& c) {
    ChipEnsemble& pre = ens_[c.source_index];
    const std::size_t n = m_.ensembles[c.source_index].n_neurons;
    if (pre.spike_readout == npos) {
      pre.spike_readout = chip_.readouts.size();
      chip_.readouts.push_back({Readout::Kind::spikes, m_.ensembles[c.source_index].name + " spikes", pre.block,
                                chip_.host_out_size, n, pre.amplitude / m_.dt});
      chip_.host_out_size += n;
    }
    const Readout& r = chip_.readouts[pre.spike_readout];
    BuiltConnection h = host_copy(c);
    h.source = SourceKind::node;
    h.source_index = npos;
    h.source_slice.resize(n);
    for (std::size_t k = 0; k < n; ++k) h.source_slice[k] = r.slot + k;
    chip_.host.connections.push_back(std::move(h));
  }

  // Pre spikes straight into the post compartments: W (n_post x n_pre, in current units of
  // the post neurons per unit of Nengo spike output) times the spike's worth.
  void direct_weights(const BuiltConnection& c, const Eigen::MatrixXd& W, double per_spike) {
    const double tau = chip_tau(c);
    const std::size_t post = ens_[c.sink_index].block, pre = ens_[c.source_index].block;
    const std::size_t syn = add_synapse(post, {c.label + " (weights)", connection_index(c), W.transpose() * per_spike});
    set_filter(post, tau, conn_name(c));
    add_axon(pre, post, syn, identity_rows(static_cast<std::size_t>(W.cols())));
  }

  // Ensemble -> ensemble, decoded: decode neurons (10 on/off integrate-and-fire pairs per
  // used dimension, filtered by the connection's synapse) represent value / post radius;
  // all on neurons of a dimension share one axon into the post's encoder synapse, and all
  // off neurons another (filtered by decode_tau).
  void decoded_to_ensemble(const BuiltConnection& c, const Eigen::MatrixXd& W, double per_spike) {
    const double tau = chip_tau(c);
    const std::size_t e_post = c.sink_index, e_pre = c.source_index;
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
        blk.bias[static_cast<Eigen::Index>(on)] = blk.bias[static_cast<Eigen::Index>(off)] = dn_bias_[p];
        const Eigen::VectorXd col = W.row(static_cast<Eigen::Index>(dims[a])).transpose() * (dn_gain_[p] * per_spike / post.radius);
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
        const Eigen::VectorXd enc = post.encoders.col(static_cast<Eigen::Index>(k)).cwiseProduct(ce.gain) * dn_scale_;
        rows.row(static_cast<Eigen::Index>(2 * k)) = enc.transpose();
        rows.row(static_cast<Eigen::Index>(2 * k + 1)) = -enc.transpose();
      }
      ce.decode_synapse = add_synapse(ce.block, {post.name + " decode-neuron encoders", npos, std::move(rows)});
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
    h.nodes.push_back({"loihi", chip_.host_in_size, chip_.host_out_size, false, nullptr});
    h.order.push_back({BuiltModel::Unit::Kind::node, chip_.chip_node});
    for (const auto& u : m_.order)
      if (u.kind == BuiltModel::Unit::Kind::node) h.order.push_back(u);
    for (BuiltConnection& c : h.connections) {
      if (c.source_index == npos) c.source_index = chip_.chip_node;
      if (c.sink_index == npos) {
        c.sink_index = chip_.chip_node;
        c.weights.conservativeResize(static_cast<Eigen::Index>(chip_.host_in_size), c.weights.cols());
      }
    }
  }

  const BuiltModel& m_;
  ChipModel chip_;
  std::vector<ChipEnsemble> ens_;
  DecoderCache cache_;
  double dn_gain_[kDecodePairs], dn_bias_[kDecodePairs], dn_scale_ = 1.0;
};

}  // namespace

ChipModel lower(const BuiltModel& model) { return Lowering(model).run(); }

}  // namespace nefsim::loihi
