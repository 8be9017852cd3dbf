#include "nefsim/frontend/builder.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <optional>
#include <string>


#include "nefsim/core/decoder_solve.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"
#include "nefsim/core/memory.hpp"
#include "nefsim/core/rng.hpp"
#include "nefsim/frontend/graph.hpp"
#include "decoder_store.hpp"

namespace nefsim::frontend {
namespace {

using Triplets = std::vector<Eigen::Triplet<double>>;

// Seeds: an ensemble's stream depends only on the network seed and the ensemble's name (or
// on its own seed when set), and each sampled quantity has its own child stream, so adding
// an object or changing how many eval points are drawn leaves every other number unchanged.
Rng stream(std::uint64_t ensemble_seed, const char* what) {
  return Rng(derive_seed(ensemble_seed, what));
}

std::string ens_where(const Ensemble& e) { return e.location().prefix() + "ensemble '" + e.name() + "': "; }

// Every solver here holds at least a min(m, n)^2 Gram matrix of doubles.
void check_solve_fits(std::size_t n, std::size_t m, const std::string& where) {
  const double k = static_cast<double>(std::min(n, m));
  require_memory(8.0 * k * k, where + "the decoder solve for " + std::to_string(n) + " neurons and " +
                                  std::to_string(m) + " eval points");
}


Eigen::MatrixXd sample_or_explain(const Distribution& dist, std::size_t n, std::size_t d, Rng& rng,
                                  const std::string& where, const char* attr) {
  try {
    return dist.sample(n, d, rng);
  } catch (const Error& e) {
    throw BuildError(where + attr + ": " + e.what());
  }
}

// Gains and biases given by the user (Nengo's Ensemble.gain and .bias); the max rates and
// intercepts they imply are recorded for reports and the chip mapper.
void explicit_gain_bias(const Ensemble& e, BuiltEnsemble& b, const std::string& where) {
  if (!e.gain() || !e.bias())
    throw BuildError(where + (e.gain() ? "gain" : "bias") + " is set but " + (e.gain() ? "bias" : "gain") +
                     " is not; give both or neither");
  if (e.tuning_set())
    throw BuildError(where + "gain and bias replace max_rates and intercepts; set one pair, not both");
  const std::size_t n = b.n_neurons;
  Rng gain_rng = stream(b.seed, "gain");
  b.gain = sample_or_explain(*e.gain(), n, 1, gain_rng, where, "gain").col(0);
  Rng bias_rng = stream(b.seed, "bias");
  b.bias = sample_or_explain(*e.bias(), n, 1, bias_rng, where, "bias").col(0);
  for (std::size_t i = 0; i < n; ++i) {
    const double g = b.gain[static_cast<Eigen::Index>(i)], c = b.bias[static_cast<Eigen::Index>(i)];
    if (!(std::isfinite(g) && g > 0))
      throw BuildError(where + "gain: neuron " + std::to_string(i) + ": must be finite and > 0 (got " +
                       format_number(g) + ")");
    if (!std::isfinite(c))
      throw BuildError(where + "bias: neuron " + std::to_string(i) + ": must be finite (got " + format_number(c) + ")");
  }
  e.neuron()->max_rates_intercepts(b.gain, b.bias, b.max_rates, b.intercepts);
}

// What every object will cost, checked before anything is allocated: the graph check alone
// lists an ensemble's neurons and a node's values, and a size such as n_neurons: 1e9 must be
// refused with what it needs, not end in bad_alloc minutes later.
void check_sizes(const Network& net) {
  for (const Ensemble& e : net.ensembles()) {
    const double n = static_cast<double>(e.n_neurons()), d = static_cast<double>(e.dimensions());
    // Encoders, scaled encoders, five per-neuron vectors, the eval points and the targets of
    // one decode of its value, all doubles.
    require_memory(8.0 * (2.0 * n * d + 2.0 * static_cast<double>(e.n_eval_points()) * d + 5.0 * n),
                   ens_where(e) + "sampling " + std::to_string(e.n_neurons()) + " neurons in " +
                       std::to_string(e.dimensions()) + " dimensions with " + std::to_string(e.n_eval_points()) +
                       " eval points");
  }
  for (const Node& node : net.nodes())
    // Its input and output, and a connection's buffers of each.
    require_memory(8.0 * 4.0 * static_cast<double>(node.size_in() + node.size_out()),
                   node.location().prefix() + "node '" + node.name() + "': " + std::to_string(node.size_in()) +
                       " inputs and " + std::to_string(node.size_out()) + " outputs");
}

// Non-finite numbers would pass silently into a run (NaN currents never spike): refused where
// they arise, naming what.
void require_finite(const Eigen::Ref<const Eigen::MatrixXd>& values, const std::string& what) {
  if (values.allFinite()) return;
  Eigen::Index i = 0;
  while (std::isfinite(values.data()[i])) ++i;
  throw BuildError(what + ": not finite (" + format_number(values.data()[i]) + " at entry " + std::to_string(i) + ")");
}

BuiltEnsemble build_ensemble(const Ensemble& e, std::uint64_t network_seed) {
  BuiltEnsemble b;
  b.name = e.name();
  b.n_neurons = e.n_neurons();
  b.dimensions = e.dimensions();
  b.radius = e.radius();
  b.neuron = e.neuron();
  b.seed = e.seed().value_or(derive_seed(network_seed, "ensemble/" + e.name()));
  const std::string where = ens_where(e);
  const std::size_t n = b.n_neurons, d = b.dimensions;

  Rng enc_rng = stream(b.seed, "encoders");
  b.encoders = sample_or_explain(*e.encoders(), n, d, enc_rng, where, "encoders");
  for (std::size_t i = 0; i < n; ++i) {
    const double norm = b.encoders.row(i).norm();
    if (!(norm > 0) || !std::isfinite(norm))
      throw BuildError(where + "encoder " + std::to_string(i) + " has zero or non-finite length");
    b.encoders.row(i) /= norm;
  }
  if (e.gain() || e.bias()) {
    explicit_gain_bias(e, b, where);
  } else {
    Rng icpt_rng = stream(b.seed, "intercepts");
    b.intercepts = sample_or_explain(*e.intercepts(), n, 1, icpt_rng, where, "intercepts").col(0);
    Rng rate_rng = stream(b.seed, "max_rates");
    b.max_rates = sample_or_explain(*e.max_rates(), n, 1, rate_rng, where, "max_rates").col(0);
    try {
      e.neuron()->gain_bias(b.max_rates, b.intercepts, b.gain, b.bias);
    } catch (const ValidationError& err) {
      throw BuildError(where + err.attr() + ": " + err.message());
    }
  }
  require_finite(b.gain, where + "gain");
  require_finite(b.bias, where + "bias");
  b.scaled_encoders = b.encoders.array().colwise() * (b.gain.array() / b.radius);
  require_finite(b.scaled_encoders, where + "encoders scaled by gain / radius (radius " + format_number(b.radius) + ")");

  Rng eval_rng = stream(b.seed, "eval_points");
  b.eval_points = sample_or_explain(*e.eval_points(), e.n_eval_points(), d, eval_rng, where, "eval_points");
  // Sampled eval points live in the unit ball and are scaled to the radius; explicit ones are
  // already in represented units (as in Nengo).
  if (!dynamic_cast<const Samples*>(e.eval_points().get())) b.eval_points *= b.radius;
  require_finite(b.eval_points, where + "eval_points (radius " + format_number(b.radius) + ")");
  return b;
}

// A designed transform (LQR gains on a plant) as the matrix it designs, with its gains
// recorded for the run report; any other transform as it is.
Transform designed_transform(const Connection& conn, const std::string& where, BuiltModel& m) {
  const Transform& t = conn.transform();
  if (t.kind != Transform::Kind::designed) return t;
  DesignedTransform d;
  try {
    d = t.design->design();
  } catch (const Error& e) {
    throw BuildError(where + "transform " + t.describe() + ": " + e.what());
  }
  m.gains.emplace_back(conn.label(), std::move(d.gains));
  return Transform::matrix(std::move(d.matrix));
}

// Each metric's probes by index, with its value indices checked against the probes' sizes.
BuiltMetric build_metric(const Metric& metric, const std::vector<BuiltProbe>& probes) {
  const std::string where = metric.location().prefix() + "metric '" + metric.name() + "': ";
  const auto probe_index = [&](const std::string& name, std::size_t index, const char* key) {
    std::vector<std::string> names;
    for (std::size_t p = 0; p < probes.size(); ++p) {
      if (probes[p].name != name) {
        names.push_back(probes[p].name);
        continue;
      }
      if (index >= probes[p].size)
        throw BuildError(where + key + " " + std::to_string(index) + " is out of range for probe '" + name +
                         "', which records " + std::to_string(probes[p].size) + " value" + (probes[p].size == 1 ? "" : "s"));
      return p;
    }
    throw BuildError(where + "unknown probe '" + name + "'" + (names.empty() ? " (no probes)" : " (probes: " + join(names) + ")"));
  };
  BuiltMetric b;
  b.name = metric.name();
  b.signal = probe_index(metric.signal(), metric.index(), "index");
  b.index = metric.index();
  if (metric.control()) b.control = probe_index(*metric.control(), metric.control_index(), "control_index");
  b.control_index = metric.control_index();
  b.reference = metric.reference();
  b.band = metric.band();
  b.steady_fraction = metric.steady_fraction();
  return b;
}

// Appends T (post_slice x mid) as triplets whose rows go to the post slice and whose columns
// go through `column_of` (the source entry feeding each mid entry), times a row scale.
void transform_triplets(const Transform& t, std::size_t mid, const std::vector<std::size_t>& post_rows,
                        const std::vector<std::size_t>& column_of, const Eigen::VectorXd* row_scale,
                        Triplets& out) {
  auto push = [&](std::size_t r, std::size_t c, double v) {
    if (v == 0.0) return;
    const std::size_t row = post_rows[r];
    out.emplace_back(static_cast<int>(row), static_cast<int>(column_of[c]),
                     row_scale ? v * (*row_scale)[static_cast<Eigen::Index>(row)] : v);
  };
  switch (t.kind) {
    case Transform::Kind::scalar:
      for (std::size_t i = 0; i < mid; ++i) push(i, i, t.scalar);
      break;
    case Transform::Kind::diagonal:
      for (std::size_t i = 0; i < mid; ++i) push(i, i, t.diagonal[static_cast<Eigen::Index>(i)]);
      break;
    case Transform::Kind::dense:
      for (Eigen::Index c = 0; c < t.dense.cols(); ++c)
        for (Eigen::Index r = 0; r < t.dense.rows(); ++r)
          push(static_cast<std::size_t>(r), static_cast<std::size_t>(c), t.dense(r, c));
      break;
    case Transform::Kind::sparse:
      for (int c = 0; c < t.sparse.outerSize(); ++c)
        for (Eigen::SparseMatrix<double>::InnerIterator it(t.sparse, c); it; ++it)
          push(static_cast<std::size_t>(it.row()), static_cast<std::size_t>(it.col()), it.value());
      break;
    case Transform::Kind::designed: throw InternalError("a designed transform reached the build undesigned");
  }
}

std::vector<std::size_t> iota(std::size_t n) {
  std::vector<std::size_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = i;
  return v;
}

// T (post slice x mid) as a sparse rows x mid matrix whose row r is post row `post_rows[r]`.
Eigen::SparseMatrix<double> sparse_transform(const Transform& t, std::size_t mid, const std::vector<std::size_t>& post_rows,
                                             std::size_t rows) {
  Triplets trip;
  transform_triplets(t, mid, post_rows, iota(mid), nullptr, trip);
  Eigen::SparseMatrix<double> T(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(mid));
  T.setFromTriplets(trip.begin(), trip.end());
  return T;
}

struct SinkSpec {
  SinkKind kind;
  std::size_t index, size;
  std::vector<std::size_t> rows;
  const Eigen::VectorXd* gain = nullptr;  // connections into neurons are scaled by their gains
};

SinkSpec sink_of(const ResolvedEnd& post, const std::vector<BuiltEnsemble>& ensembles) {
  SinkSpec s{SinkKind::node, post.index, post.full_size, post.indices, nullptr};
  if (post.kind == Endpoint::Kind::ensemble) s.kind = SinkKind::ensemble;
  if (post.kind == Endpoint::Kind::learning_rule) s.kind = SinkKind::learning_rule;
  if (post.kind == Endpoint::Kind::neurons) {
    s.kind = SinkKind::neurons;
    s.gain = &ensembles[post.index].gain;
  }
  return s;
}

// A decoded connection: decoders for f(x[pre slice]) over eval points, then the transform.
// `mid` is the function's output size (the graph check computed it), or pre_dims' size.
void build_decoded(BuiltConnection& bc, DecoderCache& cache, const DecoderStore* store, std::size_t pre_index, const BuiltEnsemble& pre,
                   const std::vector<std::size_t>& pre_dims,
                   const ValueFunction& function, std::size_t mid, const DistributionPtr& eval_dist, const SolverPtr& solver,
                   const Transform& transform, const SinkSpec& sink, const std::string& where,
                   std::uint64_t seed) {
  Eigen::MatrixXd eval_points = pre.eval_points;
  if (eval_dist) {
    Rng rng(seed);
    eval_points = sample_or_explain(*eval_dist, pre.eval_points.rows(), pre.dimensions, rng, where, "eval_points");
    if (!dynamic_cast<const Samples*>(eval_dist.get())) eval_points *= pre.radius;
    require_finite(eval_points, where + "eval_points");
  }
  const std::size_t m = static_cast<std::size_t>(eval_points.rows());
  Eigen::MatrixXd targets(m, mid);
  if (function.empty()) {
    // The identity: the sliced columns themselves, copied whole (eval points are finite).
    for (std::size_t k = 0; k < mid; ++k)
      targets.col(static_cast<Eigen::Index>(k)) = eval_points.col(static_cast<Eigen::Index>(pre_dims[k]));
  } else {
    std::vector<double> x(pre_dims.size()), y(mid);
    for (std::size_t i = 0; i < m; ++i) {
      for (std::size_t k = 0; k < pre_dims.size(); ++k)
        x[k] = eval_points(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(pre_dims[k]));
      function.fn(x, y);
      for (std::size_t k = 0; k < mid; ++k) {
        if (!std::isfinite(y[k]))
          throw BuildError(where + "function '" + function.name + "' is not finite at an eval point");
        targets(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = y[k];
      }
    }
  }
  check_solve_fits(pre.n_neurons, m, where);
  SolveInfo info;
  const NeuronType& neuron = *pre.neuron;
  const TuningCurves tuning{pre.encoders, pre.intercepts, pre.scaled_encoders, pre.bias,
                            [&](const double* J, double* out, std::size_t k) { neuron.rates(J, out, k); }};
  const std::string key = store ? DecoderStore::key(pre, *solver, eval_points, targets) : std::string();
  std::optional<Eigen::MatrixXd> stored = store ? store->load(key, targets.cols(), static_cast<Eigen::Index>(pre.n_neurons), info) : std::nullopt;
  if (stored) {
    bc.decoders = std::move(*stored);
  } else {
    try {
      bc.decoders = cache.solve(pre_index, *solver, tuning, eval_points, targets, info);
    } catch (const Error& e) {
      throw BuildError(where + "decoder solve failed: " + e.what());
    }
    if (store) store->save(key, bc.decoders, info);
  }
  require_finite(bc.decoders, where + "decoders, for targets up to " + format_number(targets.cwiseAbs().maxCoeff()));
  // Finite decoders can still miss by more than a double holds (targets near 1e308, from a
  // radius or a function that large): an infinite RMSE says the solve means nothing.
  require_finite(info.rmses, where + "decoders' RMSE over the eval points (are the targets within a double's range?)");
  bc.solve = SolveReport{info.rmses, info.seconds, m, solver->describe(), info.method};

  // The transform with its rows scattered into the post slice, kept sparse (a scalar on 10,000
  // dimensions is 10,000 entries, not 10^8); weights are its product with the decoders, scaled
  // by the gains of a neuron sink.
  Eigen::SparseMatrix<double> sink_transform = sparse_transform(transform, mid, sink.rows, sink.size);
  Eigen::MatrixXd W = sink_transform * bc.decoders;  // sink x n
  if (sink.gain) {
    W = sink.gain->asDiagonal() * W;
    sink_transform = sink.gain->asDiagonal() * sink_transform;
  }
  bc.weights = W.sparseView(1.0, 0.0);
  bc.problem = std::make_shared<const BuiltConnection::DecodeProblem>(BuiltConnection::DecodeProblem{std::move(eval_points), std::move(targets), solver,
                                              std::move(sink_transform)});
}

// A connection whose source entries feed the transform directly: neurons (sliced) or a node's
// output (sliced, then through its function).
void build_direct(BuiltConnection& bc, std::size_t source_size, const std::vector<std::size_t>& columns,
                  std::size_t mid, const Transform& transform, const SinkSpec& sink) {
  Triplets trip;
  transform_triplets(transform, mid, sink.rows, columns, sink.gain, trip);
  bc.weights.resize(static_cast<Eigen::Index>(sink.size), static_cast<Eigen::Index>(source_size));
  bc.weights.setFromTriplets(trip.begin(), trip.end());
}

std::size_t period_steps(const Probe& p, double dt) {
  if (!p.sample_every()) return 1;
  const double ratio = *p.sample_every() / dt;
  const double rounded = std::round(ratio);
  if (rounded < 1 || std::abs(ratio - rounded) > 1e-9 * std::max(1.0, ratio))
    throw BuildError(p.location().prefix() + "probe '" + p.name() + "': sample_every " +
                     std::to_string(*p.sample_every()) + " s is not a whole number of steps of dt " +
                     std::to_string(dt) + " s");
  return static_cast<std::size_t>(rounded);
}

}  // namespace

BuiltModel build(const Network& net, const BuildOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!(options.dt > 0) || !std::isfinite(options.dt))
    throw ValidationError("build", "dt", "must be > 0 (got " + std::to_string(options.dt) + ")");
  check_sizes(net);
  const GraphCheck graph = check_graph(net);

  BuiltModel m;
  m.dt = options.dt;
  m.seed = net.seed();
  m.order = graph.order;
  for (const Ensemble& e : net.ensembles()) m.ensembles.push_back(build_ensemble(e, net.seed()));
  for (const Node& n : net.nodes()) {
    m.nodes.push_back({n.name(), n.size_in(), n.size_out(), n.model()->direct_feedthrough(), n.model()});
    if (auto K = n.model()->feedback_gains()) m.gains.emplace_back(n.name(), std::move(*K));
  }

  DecoderCache cache;
  std::optional<DecoderStore> store;
  if (!options.decoder_cache.empty()) store.emplace(options.decoder_cache);
  for (std::size_t c = 0; c < net.connections().size(); ++c) {
    const Connection& conn = net.connections()[c];
    const ResolvedEnd& pre = graph.pre[c];
    const std::string where = conn.location().prefix() + "connection '" + conn.label() + "': ";
    const Transform transform = designed_transform(conn, where, m);
    BuiltConnection bc;
    bc.label = conn.label();
    bc.synapse = conn.synapse();
    bc.delay_steps = conn.delay_steps();
    // A delay keeps one slot of the post's input per step in flight.
    require_memory(8.0 * (static_cast<double>(bc.delay_steps) + 1) * static_cast<double>(graph.post[c].full_size),
                   where + "a delay of " + std::to_string(bc.delay_steps) + " steps");
    const SinkSpec sink = sink_of(graph.post[c], m.ensembles);
    bc.sink = sink.kind;
    bc.sink_index = sink.index;
    bc.source_index = pre.index;
    if (pre.kind == Endpoint::Kind::ensemble) {
      bc.source = SourceKind::neurons;
      const std::uint64_t seed = derive_seed(net.seed(), "connection/" + conn.label() + "/eval_points");
      build_decoded(bc, cache, store ? &*store : nullptr, pre.index, m.ensembles[pre.index], pre.indices, conn.function(), graph.mid[c], conn.eval_points(),
                    conn.solver(), transform, sink, where, seed);
      if (conn.learning_rule()) {
        Eigen::VectorXd scale = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(sink.rows.size()));
        for (std::size_t r = 0; sink.gain && r < sink.rows.size(); ++r)
          scale[static_cast<Eigen::Index>(r)] = (*sink.gain)[static_cast<Eigen::Index>(sink.rows[r])];
        bc.learning = BuiltConnection::Learning{*conn.learning_rule(), sink.rows, std::move(scale),
                                                sparse_transform(transform, graph.mid[c], iota(sink.rows.size()), sink.rows.size()) *
                                                    bc.decoders};
      }
    } else if (pre.kind == Endpoint::Kind::neurons) {
      bc.source = SourceKind::neurons;
      build_direct(bc, pre.full_size, pre.indices, pre.indices.size(), transform, sink);
    } else {
      bc.source = SourceKind::node;
      bc.source_slice = pre.indices;
      bc.function = conn.function();
      build_direct(bc, graph.mid[c], iota(graph.mid[c]), graph.mid[c], transform, sink);
    }
    m.connections.push_back(std::move(bc));
  }

  // Probes: every probe but a voltage probe is fed by a connection into it, so filtering,
  // slicing and decoding work exactly as for any other connection.
  for (std::size_t p = 0; p < net.probes().size(); ++p) {
    const Probe& probe = net.probes()[p];
    const ResolvedEnd& target = graph.probe[p];
    BuiltProbe bp;
    bp.name = probe.name();
    bp.size = target.indices.size();
    bp.period_steps = period_steps(probe, options.dt);
    bp.target = probe.target().describe();
    bp.attr = Probe::attr_name(probe.attr());
    if (target.kind == Endpoint::Kind::connection) {
      if (!probe.synapse().is_none())
        throw BuildError(probe.location().prefix() + "probe '" + probe.name() + "': a weights probe records the "
                         "weights themselves; remove its synapse");
      bp.kind = BuiltProbe::Kind::weights;
      bp.connection_index = target.index;
      m.probes.push_back(std::move(bp));
      continue;
    }
    const bool raw_spikes = probe.attr() == Probe::Attr::spikes && probe.synapse().is_none();
    if (probe.attr() == Probe::Attr::voltage || raw_spikes) {
      bp.kind = raw_spikes ? BuiltProbe::Kind::spikes : BuiltProbe::Kind::voltage;
      bp.ensemble_index = target.index;
      bp.neuron_slice = target.indices;
      m.probes.push_back(std::move(bp));
      continue;
    }
    BuiltConnection bc;
    bc.label = "probe " + probe.name();
    bc.synapse = probe.synapse();
    bc.sink = SinkKind::probe;
    bc.sink_index = m.probes.size();
    bc.source_index = target.index;
    const SinkSpec sink{SinkKind::probe, bc.sink_index, bp.size, iota(bp.size), nullptr};
    const std::string where = probe.location().prefix() + "probe '" + probe.name() + "': ";
    if (target.kind == Endpoint::Kind::ensemble) {
      bc.source = SourceKind::neurons;
      build_decoded(bc, cache, store ? &*store : nullptr, target.index, m.ensembles[target.index], target.indices, {}, bp.size, nullptr, probe.solver(),
                    Transform::identity(), sink, where, 0);
    } else if (target.kind == Endpoint::Kind::neurons) {
      bc.source = SourceKind::neurons;
      build_direct(bc, target.full_size, target.indices, bp.size, Transform::identity(), sink);
    } else {
      bc.source = SourceKind::node;
      bc.source_slice = target.indices;
      build_direct(bc, bp.size, iota(bp.size), bp.size, Transform::identity(), sink);
    }
    m.connections.push_back(std::move(bc));
    m.probes.push_back(std::move(bp));
  }
  for (const Metric& metric : net.metrics()) m.metrics.push_back(build_metric(metric, m.probes));
  m.build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return m;
}

}  // namespace nefsim::frontend
