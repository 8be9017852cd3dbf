// Decoded connections: targets f(x[pre slice]) at the eval points, decoders solved on the pre
// ensemble's tuning curves (or read from the on-disk cache), weights = transform * decoders.

#include <cmath>
#include <memory>
#include <optional>

#include "build/connection_units.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"
#include "nefsim/core/memory.hpp"

namespace nefsim::frontend::builder {
namespace {

// Every solver here holds at least a min(m, n)^2 Gram matrix of doubles.
void check_solve_fits(std::size_t n, std::size_t m, const std::string& where) {
  const double k = static_cast<double>(std::min(n, m));
  require_memory(8.0 * k * k, where + "the decoder solve for " + std::to_string(n) +
                                  " neurons and " + std::to_string(m) + " eval points");
}

// The pre's own eval points, or the connection's: as many as the pre's, sampled from its seed
// and scaled to the radius, or explicit ones, as many as are given (as Nengo's).
Eigen::MatrixXd eval_points_of(const ConnectionRequest& r, const BuiltEnsemble& pre) {
  if (!r.eval_points) return pre.eval_points;
  Rng rng(r.eval_seed);
  const auto* given = dynamic_cast<const Samples*>(r.eval_points.get());
  const auto m = static_cast<std::size_t>(given ? given->values().rows() : pre.eval_points.rows());
  Eigen::MatrixXd points =
      sample_or_explain(*r.eval_points, m, pre.dimensions, rng, r.where, "eval_points");
  if (!dynamic_cast<const Samples*>(r.eval_points.get())) points *= pre.radius;
  require_finite(points, r.where + "eval_points");
  return points;
}

Eigen::MatrixXd targets_of(const ConnectionRequest& r, const Eigen::MatrixXd& eval_points) {
  const std::vector<std::size_t>& pre_dims = r.pre.indices;
  const std::size_t m = static_cast<std::size_t>(eval_points.rows()), mid = r.mid;
  Eigen::MatrixXd targets(m, mid);
  if (r.function.empty()) {
    // The identity: the sliced columns themselves, copied whole (eval points are finite).
    for (std::size_t k = 0; k < mid; ++k)
      targets.col(static_cast<Eigen::Index>(k)) =
          eval_points.col(static_cast<Eigen::Index>(pre_dims[k]));
    return targets;
  }
  std::vector<double> x(pre_dims.size()), y(mid);
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t k = 0; k < pre_dims.size(); ++k)
      x[k] = eval_points(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(pre_dims[k]));
    r.function.fn(x, y);
    for (std::size_t k = 0; k < mid; ++k) {
      if (!std::isfinite(y[k]))
        throw BuildError(r.where + "function '" + r.function.name +
                         "' is not finite at an eval point");
      targets(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = y[k];
    }
  }
  return targets;
}

// The decoders from the on-disk cache when it holds them, else solved (and stored).
Eigen::MatrixXd solve_decoders(const ConnectionRequest& r, BuildContext& ctx,
                               const BuiltEnsemble& pre, const Eigen::MatrixXd& eval_points,
                               const Eigen::MatrixXd& targets, SolveInfo& info) {
  check_solve_fits(pre.n_neurons, static_cast<std::size_t>(eval_points.rows()), r.where);
  const NeuronType& neuron = *pre.neuron;
  const TuningCurves tuning{
      pre.encoders, pre.intercepts, pre.scaled_encoders, pre.bias,
      [&](const double* J, double* out, std::size_t k) { neuron.rates(J, out, k); }};
  const DecoderStore* store = ctx.store ? &*ctx.store : nullptr;
  const std::string key =
      store ? DecoderStore::key(pre, *r.solver, eval_points, targets) : std::string();
  if (store)
    if (std::optional<Eigen::MatrixXd> stored =
            store->load(key, targets.cols(), static_cast<Eigen::Index>(pre.n_neurons), info))
      return std::move(*stored);
  Eigen::MatrixXd decoders;
  try {
    decoders = ctx.cache.solve(r.pre.index, *r.solver, tuning, eval_points, targets, info);
  } catch (const Error& e) {
    throw BuildError(r.where + "decoder solve failed: " + e.what());
  }
  if (store) store->save(key, decoders, info);
  return decoders;
}

// Explicit decoders (Nengo's NoSolver values, n_pre x mid) as the model's mid x n_pre.
Eigen::MatrixXd given_decoders(const ConnectionRequest& r, const BuiltEnsemble& pre,
                               DecodedConnection& d) {
  const Eigen::MatrixXd& given = *r.decoders;
  const auto n = static_cast<Eigen::Index>(pre.n_neurons), mid = static_cast<Eigen::Index>(r.mid);
  if (given.rows() != n || given.cols() != mid)
    throw ValidationError(r.where.substr(0, r.where.size() - 2), "decoders",
                          "expected " + std::to_string(n) + "x" + std::to_string(mid) + " (pre '" +
                              pre.name + "' neurons x the " + std::to_string(mid) +
                              " values the connection decodes), got " +
                              std::to_string(given.rows()) + "x" + std::to_string(given.cols()));
  d.solve = SolveReport{Eigen::VectorXd(), 0.0, 0, "explicit decoders", "given"};
  return given.transpose();
}

}  // namespace

void build_decoded(const ConnectionRequest& r, BuildContext& ctx, BuiltConnection& bc) {
  const BuiltEnsemble& pre = ctx.model.ensembles[r.pre.index];
  DecodedConnection d;
  d.ensemble = r.pre.index;

  // The transform with its rows scattered into the post slice, kept sparse (a scalar on 10,000
  // dimensions is 10,000 entries, not 10^8); weights are its product with the decoders, scaled
  // by the gains of a neuron sink. Full weights: the post's scaled encoders times that, into
  // the post's neurons (Nengo's weights = encoders transform decoders).
  const Sink& decoded_sink = r.encoded ? *r.encoded : r.sink;
  Eigen::SparseMatrix<double> sink_transform =
      sparse_transform(r.transform, r.mid, decoded_sink.rows, decoded_sink.size);
  if (r.encoded) {
    const Eigen::MatrixXd encode =
        ctx.model.ensembles[r.sink.index].scaled_encoders * sink_transform;  // n_post x mid
    sink_transform = encode.sparseView(1.0, 0.0);
  }

  Eigen::MatrixXd eval_points, targets;
  if (r.decoders) {
    d.decoders = given_decoders(r, pre, d);
    eval_points.resize(0, static_cast<Eigen::Index>(pre.dimensions));
  } else {
    eval_points = eval_points_of(r, pre);
    targets = targets_of(r, eval_points);
    // A non-compositional solver's full weights are solved for directly: its targets are the
    // post neurons' input currents, targets x (encoders transform)^T (Nengo's build_decoders),
    // and the problem's transform is then the identity on the post's neurons.
    if (r.encoded && !r.solver->compositional()) {
      targets = targets * Eigen::MatrixXd(sink_transform).transpose();
      Eigen::SparseMatrix<double> identity(sink_transform.rows(), sink_transform.rows());
      identity.setIdentity();
      sink_transform.swap(identity);
    }
    SolveInfo info;
    d.decoders = solve_decoders(r, ctx, pre, eval_points, targets, info);
    require_finite(d.decoders, r.where + "decoders, for targets up to " +
                                   format_number(targets.cwiseAbs().maxCoeff()));
    // Finite decoders can still miss by more than a double holds (targets near 1e308, from a
    // radius or a function that large): an infinite RMSE says the solve means nothing.
    require_finite(info.rmses, r.where +
                                   "decoders' RMSE over the eval points (are the targets "
                                   "within a double's range?)");
    d.solve = SolveReport{info.rmses, info.seconds, static_cast<std::size_t>(eval_points.rows()),
                          r.solver->describe(), info.method};
  }

  Eigen::MatrixXd W = sink_transform * d.decoders;  // sink x n
  if (r.sink.gain) {
    W = r.sink.gain->asDiagonal() * W;
    sink_transform = r.sink.gain->asDiagonal() * sink_transform;
  }
  bc.weights = W.sparseView(1.0, 0.0);
  // Explicit decoders leave the problem without a solver: a backend uses them as given.
  auto problem = std::make_shared<DecodeProblem>(DecodeProblem{
      std::move(eval_points), std::move(targets), r.decoders ? nullptr : r.solver, {}});
  problem->transform.swap(sink_transform);  // Eigen 3.4's SparseMatrix does not move
  d.problem = std::move(problem);
  bc.kind = std::move(d);
}

}  // namespace nefsim::frontend::builder
