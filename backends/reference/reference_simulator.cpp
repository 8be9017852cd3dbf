#include "reference/reference_simulator.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <optional>
#include <span>
#include <string>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"
#include "nefsim/core/memory.hpp"
#include "nefsim/core/overloaded.hpp"

namespace nefsim::reference {
namespace {

// A connection's weights as flat fan-out lists: the sink entries and weights reached by
// source entry j are row[start[j] .. start[j+1]) and w[...].
struct FanOut {
  std::vector<std::uint32_t> start, row;
  std::vector<double> w;

  explicit FanOut(const Eigen::SparseMatrix<double>& m) {
    Eigen::SparseMatrix<double> c = m;
    c.makeCompressed();
    start.assign(c.outerIndexPtr(), c.outerIndexPtr() + c.outerSize() + 1);
    row.assign(c.innerIndexPtr(), c.innerIndexPtr() + c.nonZeros());
    w.assign(c.valuePtr(), c.valuePtr() + c.nonZeros());
  }
  // sink[row] += v * w for every entry of column j.
  void deliver(std::uint32_t j, double v, double* sink) const {
    for (std::uint32_t p = start[j], e = start[j + 1]; p < e; ++p) sink[row[p]] += w[p] * v;
  }
};

struct EnsembleRun;
struct Conn;

// One ensemble's neuron outputs as a learning rule reads them: through the rule's synapse, up
// to and including this step's outputs (Nengo builds a rule's synapses in "set" mode, so its
// rules read the filter's output of the same step), or without one this step's outputs. The
// step's outputs are scattered densely for the filter and cleared again, so the cost is the
// filter's n plus the spikes.
struct Activity {
  const EnsembleRun* ens = nullptr;
  std::unique_ptr<FilterState> filter;  // null: no synapse
  std::vector<double> outputs, filtered;

  Activity(const EnsembleRun& e, std::size_t n, const Synapse& synapse, double dt)
      : ens(&e), outputs(n, 0.0) {
    if (synapse.is_none()) return;
    filter = std::make_unique<FilterState>(discretize(synapse, dt), n);
    filtered.assign(n, 0.0);
  }
  const double* read() const { return filter ? filtered.data() : outputs.data(); }
  void advance();  // takes in this step's outputs
  void clear();    // once read
};

// A connection that learns: its matrix L (rows x columns), the activities its rule reads (the
// pre's, and for BCM and Oja the post's and theta), and for PES the error connections into it.
// L is row-major: the update, which touches every weight every step, runs along contiguous
// rows and vectorizes; a spike reads one weight per row.
struct Learner {
  enum class Rule { pes, bcm, oja };
  const LearnedConnection* spec;
  Rule rule;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> L;
  double alpha;  // PES: -learning_rate * dt / columns; BCM, Oja: learning_rate * dt
  double beta = 0;
  std::unique_ptr<Activity> pre, post, theta;
  // The pre activities by column (a copy when the columns are a slice of the neurons), and the
  // columns each pre neuron feeds: column_list[column_start[i] .. column_start[i+1]).
  bool identity_columns = true;
  std::vector<double> pre_columns;
  std::vector<std::uint32_t> column_start, column_list;
  std::vector<const Conn*> errors;
  std::vector<double> error;

  Learner(const LearnedConnection& l, double dt)
      : spec(&l),
        rule(std::holds_alternative<Pes>(l.rule)   ? Rule::pes
             : std::holds_alternative<Bcm>(l.rule) ? Rule::bcm
                                                   : Rule::oja),
        L(l.initial),
        error(static_cast<std::size_t>(l.initial.rows()), 0.0) {
    std::visit(Overloaded{[&](const Pes& r) {
                            alpha = -r.learning_rate * dt /
                                    static_cast<double>(std::max<Eigen::Index>(1, L.cols()));
                          },
                          [&](const Bcm& r) { alpha = r.learning_rate * dt; },
                          [&](const Oja& r) {
                            alpha = r.learning_rate * dt;
                            beta = r.beta;
                          },
                          [&](const Voja&) { alpha = 0; }},  // an EncoderLearner's
               l.rule);
  }

  // The activities, sized for the pre ensemble (and the post's, for BCM and Oja).
  void attach(const EnsembleRun& pre_ens, const EnsembleRun* post_ens, double dt);
};

// A connection whose rule (Voja) learns its post ensemble's scaled encoders E: the ensemble
// encodes with E (column-major, as the built ones) instead of its built encoders.
struct EncoderLearner {
  const LearnedEncoders* spec;
  EnsembleRun* ens = nullptr;
  Eigen::MatrixXd E;  // n x d
  double alpha;       // learning_rate * dt
  std::unique_ptr<Activity> post;
  std::vector<const Conn*> signals;  // into the rule: the learning signal is 1 + their sum

  EncoderLearner(const LearnedEncoders& l, double dt)
      : spec(&l), alpha(l.rule.learning_rate * dt) {}
  void attach(EnsembleRun& e, double dt);
};

// A first-order synapse (Lowpass, the common one) as FilterState's first-order step, y = a y
// + b x, with its state as its output, stepped in the pass that also empties the arrival slot
// it reads: one pass over the connection's entries each step rather than three (the filter,
// its copy into the output, the slot's clearing).
struct FirstOrder {
  double a, b;
  std::vector<double> y;

  static std::optional<FirstOrder> of(const DiscreteFilter& f, std::size_t n) {
    if (f.a.size() != 1 || f.b.size() != 1) return std::nullopt;
    return FirstOrder{f.a[0], f.b[0], std::vector<double>(n, 0.0)};
  }
  void step_clearing(double* x) {
    const double a1 = a, b0 = b;
    double* out = y.data();
    for (std::size_t i = 0, n = y.size(); i < n; ++i) {
      out[i] = a1 * out[i] + b0 * x[i];
      x[i] = 0.0;
    }
  }
};

struct Conn {
  const BuiltConnection* built;
  FanOut fan;
  std::size_t size, slots;
  std::vector<double> arrivals;  // slots x size ring of per-step arrivals
  // The synapse, read in the step after it is computed: a first-order one, or any other
  // (FilterState) with its output in filtered.
  std::optional<FirstOrder> lowpass;
  std::unique_ptr<FilterState> filter;
  std::vector<double> filtered;
  // Node sources: the node's record, the sliced output and the function's result, when not
  // the output itself.
  const NodeConnection* node = nullptr;
  bool node_identity = true;
  std::vector<double> gathered, mapped;
  std::unique_ptr<Learner> learner;
  std::unique_ptr<EncoderLearner> encoder_learner;

  Conn(const BuiltConnection& c, double dt)
      : built(&c),
        fan(c.weights),
        size(static_cast<std::size_t>(c.weights.rows())),
        slots(c.delay_steps + 1),
        arrivals(slots * size, 0.0),
        ahead(c.delay_steps % slots) {
    if (!c.synapse.is_none()) {
      const DiscreteFilter f = discretize(c.synapse, dt);
      lowpass = FirstOrder::of(f, size);
      if (!lowpass) {
        filter = std::make_unique<FilterState>(f, size);
        filtered.assign(size, 0.0);
      }
    }
    if (const LearnedConnection* l = c.learned()) learner = std::make_unique<Learner>(*l, dt);
    if (c.learned_encoders)
      encoder_learner = std::make_unique<EncoderLearner>(*c.learned_encoders, dt);
  }
  // The ring slots of the current step k (k % slots) and of its arrivals ((k + delay) % slots),
  // kept as cursors rather than recomputed: a division per use costs more than the delivery.
  std::size_t now = 0, ahead = 0;
  double* arrival_slot() { return arrivals.data() + ahead * size; }
  double* current_slot() { return arrivals.data() + now * size; }
  const double* visible() const {
    if (lowpass) return lowpass->y.data();
    return filter ? filtered.data() : arrivals.data() + now * size;
  }
  // The end of the step: the synapse takes in the step's arrivals, whose slot is emptied for
  // its next use, and the ring turns.
  void end_step() {
    double* slot = current_slot();
    if (lowpass) {
      lowpass->step_clearing(slot);
    } else {
      if (filter) filter->step(slot, filtered.data());
      std::fill(slot, slot + size, 0.0);
    }
    if (++now == slots) now = 0;
    if (++ahead == slots) ahead = 0;
  }
};

struct EnsembleRun {
  const BuiltEnsemble* built;
  std::unique_ptr<NeuronGroup> group;
  std::vector<double> x, J, value;
  std::vector<std::uint32_t> active;
  std::size_t n_active = 0;
  std::vector<Conn*> in_value, in_current, out;
  const double* encoders = nullptr;  // n x d, column-major: the built ones, or Voja's
  std::uint64_t spikes = 0;
  // dt / amplitude where a step may hold several spikes of a neuron, else 0
  double spikes_per_value = 0;
};

void Activity::advance() {
  for (std::size_t a = 0; a < ens->n_active; ++a) outputs[ens->active[a]] = ens->value[a];
  if (filter) filter->step(outputs.data(), filtered.data());
}

void Activity::clear() {
  for (std::size_t a = 0; a < ens->n_active; ++a) outputs[ens->active[a]] = 0.0;
}

void Learner::attach(const EnsembleRun& pre_ens, const EnsembleRun* post_ens, double dt) {
  const std::size_t n = pre_ens.built->n_neurons;
  const Synapse pre_synapse =
      std::visit(Overloaded{[](const Voja&) { return Synapse::none(); },  // not a Learner's
                            [](const auto& r) { return r.pre_synapse; }},
                 spec->rule);
  pre = std::make_unique<Activity>(pre_ens, n, pre_synapse, dt);
  if (const Bcm* b = std::get_if<Bcm>(&spec->rule)) {
    post = std::make_unique<Activity>(*post_ens, post_ens->built->n_neurons, b->post_synapse, dt);
    theta = std::make_unique<Activity>(*post_ens, post_ens->built->n_neurons, b->theta_synapse, dt);
  } else if (const Oja* o = std::get_if<Oja>(&spec->rule)) {
    post = std::make_unique<Activity>(*post_ens, post_ens->built->n_neurons, o->post_synapse, dt);
  }
  const auto& cols = spec->columns;
  identity_columns = cols.size() == n;
  for (std::size_t c = 0; identity_columns && c < cols.size(); ++c) identity_columns = cols[c] == c;
  pre_columns.assign(cols.size(), 0.0);
  column_start.assign(n + 1, 0);
  for (std::size_t i : cols) ++column_start[i + 1];
  for (std::size_t i = 0; i < n; ++i) column_start[i + 1] += column_start[i];
  column_list.assign(cols.size(), 0);
  std::vector<std::uint32_t> next(column_start.begin(), column_start.end() - 1);
  for (std::size_t c = 0; c < cols.size(); ++c)
    column_list[next[cols[c]]++] = static_cast<std::uint32_t>(c);
}

void EncoderLearner::attach(EnsembleRun& e, double dt) {
  ens = &e;
  E = e.built->scaled_encoders;
  e.encoders = E.data();
  post = std::make_unique<Activity>(e, e.built->n_neurons, spec->rule.post_synapse, dt);
}

struct NodeRun {
  const BuiltNode* built;
  std::unique_ptr<NodeModel> model;
  std::vector<double> in, out;
  std::vector<Conn*> inputs, outputs;
  /// Probes of a stateful node without direct feedthrough (a plant): fed with its output
  /// after it advances, the state at the step's end (NodeModel::stateful).
  std::vector<Conn*> probes_after_advance;
};

struct ProbeRun {
  const BuiltProbe* built;
  const Conn* conn = nullptr;        // for connection-fed probes
  std::vector<std::int32_t> column;  // spike probes: neuron -> recorded column, or -1
  std::size_t until_sample = 0;      // steps left before the next sample (no modulo per step)
};

void add_into(double* dst, const double* src, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) dst[i] += src[i];
}

// J[i] = current(i) for every i, and whether every J[i] is finite, in the one pass: the AND of
// compares vectorizes, so the check costs next to nothing (an int, not a bool: GCC vectorizes
// the AND of int compares, not of bools).
template <class Current>
bool fill_checked(double* J, std::size_t n, Current current) {
  constexpr double largest = std::numeric_limits<double>::max();
  int finite = 1;
  for (std::size_t i = 0; i < n; ++i) {
    const double v = current(i);
    J[i] = v;
    finite &= static_cast<int>(std::abs(v) <= largest);
  }
  return finite != 0;
}

// J = base + c0 + c1, left to right, as adding the currents one by one would; c0 or c1 null:
// no such term (base may be J itself).
bool sum_currents(double* J, const double* base, const double* c0, const double* c1,
                  std::size_t n) {
  if (c1) return fill_checked(J, n, [&](std::size_t i) { return base[i] + c0[i] + c1[i]; });
  if (c0) return fill_checked(J, n, [&](std::size_t i) { return base[i] + c0[i]; });
  return fill_checked(J, n, [&](std::size_t i) { return base[i]; });
}

class ReferenceSimulator final : public Simulator {
 public:
  // Keeps its own copy of the model, so the simulator outlives whatever built it.
  explicit ReferenceSimulator(const BuiltModel& model) : model_(model) {
    conns_.reserve(model_.connections.size());
    for (const auto& c : model_.connections) conns_.emplace_back(c, model_.dt);
    for (const auto& e : model_.ensembles) {
      EnsembleRun& r = ens_.emplace_back();
      r.built = &e;
      r.encoders = e.scaled_encoders.data();
      Rng rng(derive_seed(e.seed, "neuron_state"));
      r.group = e.neuron->make_group(e.n_neurons, model_.dt, rng, e.initial_state);
      r.x.assign(e.dimensions, 0.0);
      r.J.assign(e.n_neurons, 0.0);
      r.value.assign(e.n_neurons, 0.0);
      r.active.assign(e.n_neurons, 0);
      if (e.neuron->spiking() && e.neuron->multiple_spikes_per_step())
        r.spikes_per_value = model_.dt / e.neuron->amplitude();
    }
    for (const auto& n : model_.nodes) {
      NodeRun& r = nodes_.emplace_back();
      r.built = &n;
      r.model = n.model->clone();
      r.in.assign(n.size_in, 0.0);
      r.out.assign(n.size_out, 0.0);
    }
    for (Conn& c : conns_) wire(c);
    for (const auto& p : model_.probes) {
      if (p.kind == BuiltProbe::Kind::voltage && !ens_[p.ensemble_index].group->voltage())
        throw BuildError("probe '" + p.name + "': neuron type '" +
                         model_.ensembles[p.ensemble_index].neuron->name() +
                         "' has no voltage to probe");
      ProbeRun& r = probes_.emplace_back();
      r.built = &p;
      r.until_sample = p.period_steps;
      if (p.kind == BuiltProbe::Kind::spikes) {
        r.column.assign(model_.ensembles[p.ensemble_index].n_neurons, -1);
        for (std::size_t c = 0; c < p.neuron_slice.size(); ++c)
          r.column[p.neuron_slice[c]] = static_cast<std::int32_t>(c);
      }
      ProbeData& d = data_.emplace_back();
      d.name = p.name;
      d.size = p.size;
      d.sparse = p.kind == BuiltProbe::Kind::spikes;
    }
    for (const Conn& c : conns_)
      if (c.built->sink == SinkKind::probe) probes_[c.built->sink_index].conn = &c;
  }

  void run_steps(std::size_t n) override {
    reserve_probes(n);
    for (std::size_t i = 0; i < n; ++i) step();
  }
  std::size_t steps() const override { return steps_; }
  double dt() const override { return model_.dt; }
  NeuronTuning tuning(std::size_t ensemble) const override {
    const BuiltEnsemble& e = model_.ensembles.at(ensemble);
    return {e.gain, e.bias, [neuron = e.neuron](const double* J, double* out, std::size_t n) {
              neuron->rates(J, out, n);
            }};
  }
  const std::vector<ProbeData>& probe_data() const override { return data_; }
  std::vector<ProbeData> release_probe_data() override { return std::move(data_); }
  std::vector<std::uint64_t> spike_counts() const override {
    std::vector<std::uint64_t> counts;
    for (const auto& e : ens_) counts.push_back(e.spikes);
    return counts;
  }

 private:
  // Each kind of connection joins its source here, the one place that tells them apart.
  void wire(Conn& c) {
    const BuiltConnection& b = *c.built;
    if (c.encoder_learner) {
      c.encoder_learner->attach(ens_[c.encoder_learner->spec->ensemble], model_.dt);
      encoder_learners_.push_back(c.encoder_learner.get());
    }
    std::visit(Overloaded{
                   [&](const DecodedConnection& d) { ens_[d.ensemble].out.push_back(&c); },
                   [&](const NeuronConnection& n) { ens_[n.ensemble].out.push_back(&c); },
                   [&](const LearnedConnection& l) {
                     ens_[l.ensemble()].out.push_back(&c);
                     // BCM and Oja read the post's neurons (their sink, by the graph check).
                     const EnsembleRun* post =
                         b.sink == SinkKind::neurons ? &ens_[b.sink_index] : nullptr;
                     c.learner->attach(ens_[l.ensemble()], post, model_.dt);
                     learners_.push_back(c.learner.get());
                   },
                   [&](const NodeConnection& n) { wire_node_source(c, n); },
               },
               b.kind);
    switch (b.sink) {
      case SinkKind::ensemble: ens_[b.sink_index].in_value.push_back(&c); break;
      case SinkKind::neurons: ens_[b.sink_index].in_current.push_back(&c); break;
      case SinkKind::node: nodes_[b.sink_index].inputs.push_back(&c); break;
      case SinkKind::probe: break;
      case SinkKind::learning_rule:
        if (Conn& rule = conns_[b.sink_index]; rule.encoder_learner)
          rule.encoder_learner->signals.push_back(&c);
        else rule.learner->errors.push_back(&c);
        break;
    }
  }

  void wire_node_source(Conn& c, const NodeConnection& n) {
    NodeRun& src = nodes_[n.node];
    const bool after_advance =
        c.built->sink == SinkKind::probe && !src.built->direct_feedthrough && src.model->stateful();
    (after_advance ? src.probes_after_advance : src.outputs).push_back(&c);
    c.node = &n;
    c.node_identity = n.function.empty() && n.slice.size() == src.out.size();
    for (std::size_t i = 0; c.node_identity && i < n.slice.size(); ++i)
      c.node_identity = n.slice[i] == i;
    c.gathered.assign(n.slice.size(), 0.0);
    c.mapped.assign(static_cast<std::size_t>(c.built->weights.cols()), 0.0);
  }

  void reserve_probes(std::size_t n) {
    double bytes = 0;
    for (std::size_t p = 0; p < probes_.size(); ++p) {
      // Whole samples: one every period_steps steps.
      const std::size_t whole = (steps_ + n) / probes_[p].built->period_steps;
      const double samples = static_cast<double>(whole);
      bytes += samples * 8.0 *
               (1.0 + (data_[p].sparse ? 1.0 + 12.0 / 8.0 * data_[p].size / 8.0 : data_[p].size));
    }
    require_memory(bytes, "recording the probes for " + std::to_string(steps_ + n) +
                              " steps (use sample_every, fewer probes or a shorter run)");
    for (std::size_t p = 0; p < probes_.size(); ++p)
      data_[p].reserve((steps_ + n) / probes_[p].built->period_steps);
  }

  void step() {
    const std::size_t k = steps_;
    const double t = static_cast<double>(k + 1) * model_.dt;
    for (const auto& unit : model_.order) {
      if (unit.kind == BuiltModel::Unit::Kind::ensemble) run_ensemble(ens_[unit.index]);
      else run_node(nodes_[unit.index], t);
    }
    for (NodeRun& n : nodes_) {
      if (!n.built->direct_feedthrough) gather(n);
      call_node(n, t, [&] { n.model->advance(t, n.in); });
      if (!n.probes_after_advance.empty()) {
        compute_output(n, t, {});
        deliver(n, n.probes_after_advance);
      }
    }
    // Probes record before the synapses filter this step's arrivals: a filtered probe reads
    // the previous step's filter output, as a connection's post does (Nengo's probe synapse
    // is an update too), and an unfiltered one this step's value.
    ++steps_;
    record_probes();
    for (Learner* l : learners_) learn(*l);
    for (EncoderLearner* l : encoder_learners_) learn_encoders(*l);
    for (Conn& c : conns_) c.end_step();
  }

  void run_ensemble(EnsembleRun& e) {
    const BuiltEnsemble& b = *e.built;
    const std::size_t n = b.n_neurons, d = b.dimensions;
    std::fill(e.x.begin(), e.x.end(), 0.0);
    for (const Conn* c : e.in_value) add_into(e.x.data(), c->visible(), d);
    double* J = e.J.data();
    bool encoded = false;
    for (const double xj : e.x) encoded |= xj != 0.0;
    // J = bias + encoders x + the currents into .neurons, summed in this order. Neurons
    // driven only through .neurons (a spiking network such as CUBA) skip the encoding and
    // start from the bias.
    const double* base = b.bias.data();
    if (encoded) {
      std::copy(b.bias.begin(), b.bias.end(), J);
      for (std::size_t j = 0; j < d; ++j) {
        const double xj = e.x[j];
        if (xj == 0.0) continue;
        const double* col = e.encoders + j * n;
        for (std::size_t i = 0; i < n; ++i) J[i] += col[i] * xj;
      }
      base = J;
    }
    // The currents two to a pass, the last pass checking that every current is finite (a sum
    // with a non-finite term is non-finite, so the final one tells).
    const std::vector<Conn*>& in = e.in_current;
    std::size_t k = 0;
    bool finite = false;
    do {
      const double* c0 = k < in.size() ? in[k]->visible() : nullptr;
      const double* c1 = k + 1 < in.size() ? in[k + 1]->visible() : nullptr;
      finite = sum_currents(J, base, c0, c1, n);
      base = J;
      k += 2;
    } while (k < in.size());
    if (!finite) throw_non_finite_current(e);
    e.n_active = e.group->step(e.J.data(), e.active.data(), e.value.data());
    if (e.spikes_per_value > 0) {
      // A step may hold several spikes of one neuron (spiking_rectified_linear, membrane_lif,
      // regular_spiking), or negative ones (a rate-to-spike tanh), each counted once.
      // A non-finite or absurd output (a NaN or infinite current) counts as no spikes rather
      // than as undefined behaviour in the conversion.
      double spikes = 0;
      for (std::size_t a = 0; a < e.n_active; ++a) spikes += std::abs(e.value[a]);
      spikes *= e.spikes_per_value;
      if (spikes > 0 && spikes < 1e18) e.spikes += static_cast<std::uint64_t>(std::llround(spikes));
    } else if (b.neuron->spiking()) {
      e.spikes += e.n_active;
    }
    for (Conn* c : e.out) {
      double* slot = c->arrival_slot();
      if (c->learner) {
        deliver_learned(*c->learner, e, slot);
        continue;
      }
      for (std::size_t a = 0; a < e.n_active; ++a) c->fan.deliver(e.active[a], e.value[a], slot);
    }
  }

  // The step's delta, once the step has delivered and its probes recorded (Nengo's rules
  // compute delta after its weights are read; weights += delta runs in the next step, before
  // they are read again). Every rule reads the activities filtered up to this step's outputs,
  // and PES the error visible this step (filtered at the end of the previous step, or this
  // step's arrivals without a synapse). A zero coefficient leaves its row untouched.
  static void learn(Learner& l) {
    l.pre->advance();
    if (l.post) l.post->advance();
    if (l.theta) l.theta->advance();
    if (l.rule == Learner::Rule::pes) {
      std::fill(l.error.begin(), l.error.end(), 0.0);
      for (const Conn* c : l.errors) add_into(l.error.data(), c->visible(), l.error.size());
    }
    if (l.alpha != 0.0) update(l);
    l.pre->clear();
    if (l.post) l.post->clear();
    if (l.theta) l.theta->clear();
  }

  // Nengo's SimPES, SimBCM and SimOja, row by row: row r of L reads post neuron rows[r].
  static void update(Learner& l) {
    const double* a = l.pre->read();
    if (!l.identity_columns) {
      const auto& cols = l.spec->columns;
      for (std::size_t c = 0; c < cols.size(); ++c) l.pre_columns[c] = a[cols[c]];
      a = l.pre_columns.data();
    }
    const std::size_t n = l.pre_columns.size();
    const auto& rows = l.spec->rows;
    const double* post = l.post ? l.post->read() : nullptr;
    const double* theta = l.theta ? l.theta->read() : nullptr;
    for (std::size_t r = 0; r < rows.size(); ++r) {
      double* row = l.L.row(static_cast<Eigen::Index>(r)).data();
      switch (l.rule) {
        case Learner::Rule::pes:
        case Learner::Rule::bcm: {
          // PES: alpha e_r; BCM: alpha p (p - theta).
          const double c = l.rule == Learner::Rule::pes
                               ? l.alpha * l.error[r]
                               : l.alpha * post[rows[r]] * (post[rows[r]] - theta[rows[r]]);
          if (c == 0.0) continue;
          for (std::size_t j = 0; j < n; ++j) row[j] += c * a[j];
          break;
        }
        case Learner::Rule::oja: {
          // delta = alpha p a - beta (alpha p^2) w, in Nengo's order of operations.
          const double p = post[rows[r]];
          if (p == 0.0) continue;
          const double ap = l.alpha * p, forget = l.alpha * p * p;
          for (std::size_t j = 0; j < n; ++j) row[j] += -l.beta * row[j] * forget + ap * a[j];
          break;
        }
      }
    }
  }

  // Nengo's SimVoja, after the step as the other rules: E += alpha s (scale p x^T - p E), with
  // x the ensemble's input this step, p its outputs filtered up to this step and s the
  // learning signal visible this step.
  static void learn_encoders(EncoderLearner& l) {
    l.post->advance();
    double signal = 1.0;
    for (const Conn* c : l.signals) signal += c->visible()[0];
    const double a = l.alpha * signal;
    if (a != 0.0) {
      const double* p = l.post->read();
      const double* x = l.ens->x.data();
      const double* scale = l.spec->scale.data();
      const std::size_t n = static_cast<std::size_t>(l.E.rows());
      for (Eigen::Index j = 0; j < l.E.cols(); ++j) {
        double* col = l.E.col(j).data();
        const double xj = x[j];
        for (std::size_t i = 0; i < n; ++i) col[i] += a * (scale[i] * (p[i] * xj) - p[i] * col[i]);
      }
    }
    l.post->clear();
  }

  static void deliver_learned(const Learner& l, const EnsembleRun& e, double* slot) {
    const auto& rows = l.spec->rows;
    const double* scale = l.spec->row_scale.data();
    const double* L = l.L.data();
    const std::size_t n = static_cast<std::size_t>(l.L.cols());
    for (std::size_t a = 0; a < e.n_active; ++a) {
      const std::uint32_t i = e.active[a];
      const double v = e.value[a];
      if (l.identity_columns) {
        const double* w = L + i;
        for (std::size_t r = 0; r < rows.size(); ++r) slot[rows[r]] += scale[r] * w[r * n] * v;
        continue;
      }
      for (std::uint32_t p = l.column_start[i], end = l.column_start[i + 1]; p < end; ++p) {
        const double* w = L + l.column_list[p];
        for (std::size_t r = 0; r < rows.size(); ++r) slot[rows[r]] += scale[r] * w[r * n] * v;
      }
    }
  }

  // A non-finite current (an input that overflowed through a huge transform) would leave NaN
  // voltages that never fire again: the run stops, saying where and when.
  [[noreturn]] void throw_non_finite_current(const EnsembleRun& e) const {
    const double* J = e.J.data();
    std::size_t i = 0;
    while (std::abs(J[i]) <= std::numeric_limits<double>::max()) ++i;
    throw SimulationError("ensemble '" + e.built->name +
                          "' at t = " + format_number(static_cast<double>(steps_ + 1) * model_.dt) +
                          " s: the input current of neuron " + std::to_string(i) +
                          " is not finite (" + format_number(J[i]) +
                          "); an input or transform is too large");
  }

  void gather(NodeRun& n) {
    std::fill(n.in.begin(), n.in.end(), 0.0);
    for (const Conn* c : n.inputs) add_into(n.in.data(), c->visible(), n.in.size());
  }

  template <class F>
  void call_node(const NodeRun& n, double t, F&& f) {
    try {
      f();
    } catch (const SimulationError& e) {
      // A node model (a plant that fell, a controller that failed) says what; this says where.
      throw SimulationError("node '" + n.built->name + "' at t = " + format_number(t) +
                            " s: " + e.what());
    } catch (const Error&) {
      throw;
    } catch (const std::exception& e) {
      throw SimulationError("node '" + n.built->name + "' failed at t = " + std::to_string(t) +
                            " s: " + e.what());
    }
  }

  void run_node(NodeRun& n, double t) {
    std::span<const double> in;
    if (n.built->direct_feedthrough) {
      gather(n);
      in = n.in;
    }
    compute_output(n, t, in);
    deliver(n, n.outputs);
  }

  void compute_output(NodeRun& n, double t, std::span<const double> in) {
    call_node(n, t, [&] { n.model->output(t, in, n.out); });
    for (std::size_t i = 0; i < n.out.size(); ++i)
      if (!std::isfinite(n.out[i]))
        throw SimulationError("node '" + n.built->name + "' output[" + std::to_string(i) +
                              "] is not finite at t = " + std::to_string(t) + " s");
  }

  // The node's output (n.out) into the arrival slots of `conns`, sliced and mapped per connection.
  static void deliver(NodeRun& n, const std::vector<Conn*>& conns) {
    for (Conn* c : conns) {
      const double* src = n.out.data();
      if (!c->node_identity) {
        const auto& slice = c->node->slice;
        for (std::size_t i = 0; i < slice.size(); ++i) c->gathered[i] = n.out[slice[i]];
        src = c->gathered.data();
        if (!c->node->function.empty()) {
          c->node->function.fn(c->gathered, c->mapped);
          src = c->mapped.data();
        }
      }
      double* slot = c->arrival_slot();
      const std::size_t cols = c->fan.start.size() - 1;
      for (std::uint32_t j = 0; j < cols; ++j)
        if (src[j] != 0.0) c->fan.deliver(j, src[j], slot);
    }
  }

  void record_probes() {
    for (std::size_t p = 0; p < probes_.size(); ++p) {
      const BuiltProbe& b = *probes_[p].built;
      if (--probes_[p].until_sample != 0) continue;
      probes_[p].until_sample = b.period_steps;
      ProbeData& d = data_[p];
      d.t.push_back(static_cast<double>(steps_) * model_.dt);
      switch (b.kind) {
        case BuiltProbe::Kind::connection: {
          const double* v = probes_[p].conn->visible();
          d.values.insert(d.values.end(), v, v + b.size);
          break;
        }
        case BuiltProbe::Kind::current: {
          const std::vector<double>& J = ens_[b.ensemble_index].J;
          for (std::size_t i : b.neuron_slice) d.values.push_back(J[i]);
          break;
        }
        case BuiltProbe::Kind::voltage: {
          const double* v = ens_[b.ensemble_index].group->voltage();
          for (std::size_t i : b.neuron_slice) d.values.push_back(v[i]);
          break;
        }
        case BuiltProbe::Kind::weights: {
          if (const EncoderLearner* v = conns_[b.connection_index].encoder_learner.get()) {
            for (Eigen::Index i = 0; i < v->E.rows(); ++i)  // row-major, as recorded
              for (Eigen::Index j = 0; j < v->E.cols(); ++j) d.values.push_back(v->E(i, j));
            break;
          }
          const auto& L = conns_[b.connection_index].learner->L;  // row-major, as recorded
          d.values.insert(d.values.end(), L.data(), L.data() + L.size());
          break;
        }
        case BuiltProbe::Kind::spikes: {
          // The neurons that fired, in ascending order, so the sample's indices are sorted
          // whenever the slice is (a reordering slice sorts them below).
          const EnsembleRun& e = ens_[b.ensemble_index];
          const std::size_t first = d.index.size();
          for (std::size_t a = 0; a < e.n_active; ++a) {
            const std::int32_t col = probes_[p].column[e.active[a]];
            if (col < 0) continue;
            d.index.push_back(static_cast<std::uint32_t>(col));
            d.nonzero.push_back(e.value[a]);
          }
          if (!std::is_sorted(d.index.begin() + static_cast<std::ptrdiff_t>(first), d.index.end()))
            sort_sample(d, first);
          d.row_start.push_back(d.index.size());
          break;
        }
      }
    }
  }

  // Sorts one sample's (index, value) pairs by index; only needed for a reordering slice.
  static void sort_sample(ProbeData& d, std::size_t first) {
    std::vector<std::pair<std::uint32_t, double>> pairs;
    for (std::size_t i = first; i < d.index.size(); ++i)
      pairs.emplace_back(d.index[i], d.nonzero[i]);
    std::sort(pairs.begin(), pairs.end());
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      d.index[first + i] = pairs[i].first;
      d.nonzero[first + i] = pairs[i].second;
    }
  }

  const BuiltModel model_;
  std::vector<Conn> conns_;
  std::deque<EnsembleRun> ens_;
  std::deque<NodeRun> nodes_;
  std::vector<ProbeRun> probes_;
  std::vector<Learner*> learners_;
  std::vector<EncoderLearner*> encoder_learners_;
  std::vector<ProbeData> data_;
  std::size_t steps_ = 0;
};

}  // namespace

std::unique_ptr<Simulator> ReferenceBackend::compile(const BuiltModel& model,
                                                     const BackendOptions& options) const {
  if (!options.chip.empty())
    throw Error("--chip applies to the loihi backend only, not 'reference'");
  return std::make_unique<ReferenceSimulator>(model);
}

}  // namespace nefsim::reference
