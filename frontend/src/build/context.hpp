#pragma once
// What the build steps share (one file per kind of object in this folder, as Nengo's builder
// has one build function per object type): the network, its checked graph, the options, the
// model being built and the decoder solves' caches, plus the few helpers every step uses.

#include <cstdint>
#include <optional>
#include <string>

#include <Eigen/Dense>

#include "decoder_store.hpp"
#include "nefsim/core/built_model.hpp"
#include "nefsim/core/decoder_solve.hpp"
#include "nefsim/core/distributions.hpp"
#include "nefsim/core/rng.hpp"
#include "nefsim/frontend/builder.hpp"
#include "nefsim/frontend/graph.hpp"
#include "nefsim/frontend/network.hpp"

namespace nefsim::frontend::builder {

struct BuildContext {
  const Network& net;
  const GraphCheck& graph;
  const BuildOptions& options;
  BuiltModel& model;
  DecoderCache cache;                 // a pre ensemble's factorization, shared by its connections
  std::optional<DecoderStore> store;  // decoders solved by earlier runs, when asked for
};

/// Seeds: an ensemble's stream depends only on the network seed and the ensemble's name (or
/// on its own seed when set), and each sampled quantity has its own child stream, so adding
/// an object or changing how many eval points are drawn leaves every other number unchanged.
inline Rng stream(std::uint64_t ensemble_seed, const char* what) {
  return Rng(derive_seed(ensemble_seed, what));
}

/// "file:line:col: ensemble 'a': ", the prefix of the build's errors about an ensemble.
inline std::string ensemble_where(const Ensemble& e) {
  return e.location().prefix() + "ensemble '" + e.name() + "': ";
}

/// dist.sample(n, d), its errors prefixed by where and which attribute.
Eigen::MatrixXd sample_or_explain(const Distribution& dist, std::size_t n, std::size_t d, Rng& rng,
                                  const std::string& where, const char* attr);

/// Non-finite numbers would pass silently into a run (NaN currents never spike): refused where
/// they arise, naming what.
void require_finite(const Eigen::Ref<const Eigen::MatrixXd>& values, const std::string& what);

}  // namespace nefsim::frontend::builder
