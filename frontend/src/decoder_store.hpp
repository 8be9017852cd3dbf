#pragma once
// Decoders kept on disk between builds (`nefsim run --decoder-cache DIR`, which a sweep
// passes to every row), so that rows differing only in runtime values (a plant's mass, a
// synapse, the duration) do not solve the same decoders again. A problem is keyed by a
// 128-bit hash of everything the solve reads: the neuron type with its parameters, the
// ensemble's encoders, intercepts, scaled encoders and biases, the eval points, the targets,
// the solver, and this store's format version. A hit returns the bits the solve wrote.
// Private to the frontend's builder.

#include <optional>
#include <string>

#include <Eigen/Dense>

#include "nefsim/core/built_model.hpp"
#include "nefsim/core/solvers.hpp"

namespace nefsim::frontend {

class DecoderStore {
 public:
  explicit DecoderStore(std::string dir) : dir_(std::move(dir)) {}
  static std::string key(const BuiltEnsemble& pre, const Solver& solver, const Eigen::MatrixXd& eval_points,
                         const Eigen::MatrixXd& targets);
  /// The stored decoders and their solve's report, or nothing (missing or unreadable).
  std::optional<Eigen::MatrixXd> load(const std::string& key, SolveInfo& info) const;
  /// Stores through a temporary file and a rename, so a concurrent row never reads half a
  /// file. Throws nefsim::Error when the folder cannot be written.
  void save(const std::string& key, const Eigen::MatrixXd& decoders, const SolveInfo& info) const;

 private:
  std::string dir_;
};

}  // namespace nefsim::frontend
