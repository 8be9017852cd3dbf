#pragma once
// Decoders kept on disk between builds (`nefsim run --decoder-cache DIR`, which a sweep
// passes to every row), so that rows differing only in runtime values (a plant's mass, a
// synapse, the duration) do not solve the same decoders again. A problem is keyed by a
// 128-bit hash of everything the solve reads: the neuron type with its parameters, the
// ensemble's encoders, intercepts, scaled encoders and biases, the eval points, the targets
// and the solver. A hit returns the bits the solve wrote.
//
// An entry, <key>.decoders, is trusted only when everything in it checks out (decode()):
//   header   magic "nefsimDC", format version (u32), method name's length (u32),
//            build identity (2 x u64), rows, cols, number of RMSEs (3 x i64)
//   payload  the decoders (rows x cols doubles, column-major), the RMSEs (doubles), the
//            solve's method name (printable ASCII)
//   trailer  a 128-bit checksum of header and payload
// all in the machine's byte order. The build identity changes whenever the numbers a solve
// gives could (build_identity()), so a cache left by another build, CPU or OpenBLAS is solved
// again instead of used. Anything else, in a file of any size, is a miss with a warning.
// Private to the frontend's builder (and its tests and fuzzer, which include it from here).

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Dense>

#include "nefsim/core/built_model.hpp"
#include "nefsim/core/solvers.hpp"

namespace nefsim::frontend {

namespace decoder_entry {

using Identity = std::array<std::uint64_t, 2>;

/// This process's: the GNU build-id of the code that solves (sources, compiler, flags), the
/// CPU (the LIF kernels and OpenBLAS choose their kernels from it) and the OpenBLAS library
/// the loader will find. Computed once.
const Identity& build_identity();

/// Decoders stored this many bytes of method name at most.
constexpr std::size_t kMaxMethodBytes = 256;

/// The bytes of an entry.
std::string encode(const Eigen::MatrixXd& decoders, const SolveInfo& info,
                   const Identity& identity);

struct Entry {
  Eigen::MatrixXd decoders;
  SolveInfo info;
};

/// The entry in `bytes` (of file `name`, for messages) for a problem whose decoders are
/// rows x cols (targets' columns x neurons), written by `identity`'s build. Throws
/// nefsim::Error naming the file and what does not check out; allocates nothing before the
/// header's sizes match the problem's and the file's.
Entry decode(std::string_view bytes, const std::string& name, Eigen::Index rows, Eigen::Index cols,
             const Identity& identity);

/// The largest entry for such a problem, so that a reader can refuse a bigger file unread.
std::size_t max_bytes(Eigen::Index rows, Eigen::Index cols);

}  // namespace decoder_entry

class DecoderStore {
 public:
  explicit DecoderStore(std::string dir) : dir_(std::move(dir)) {}
  static std::string key(const BuiltEnsemble& pre, const Solver& solver,
                         const Eigen::MatrixXd& eval_points, const Eigen::MatrixXd& targets);
  /// The stored decoders (rows x cols) and their solve's report, or nothing: no entry, or
  /// one that does not check out, which is reported on stderr in one line naming the file.
  std::optional<Eigen::MatrixXd> load(const std::string& key, Eigen::Index rows, Eigen::Index cols,
                                      SolveInfo& info) const;
  /// Stores through a temporary file of a unique name and a rename, so that a concurrent row
  /// or thread never reads half a file. Throws nefsim::Error when the folder cannot be written.
  void save(const std::string& key, const Eigen::MatrixXd& decoders, const SolveInfo& info) const;

 private:
  std::string path(const std::string& key) const { return dir_ + "/" + key + ".decoders"; }
  std::string dir_;
};

}  // namespace nefsim::frontend
