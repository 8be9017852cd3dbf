// Writes the decoder-cache fuzz target's seed inputs into the folder argv[1]: good entries of
// a few shapes, as the target reads them (two shape bytes, then the entry), with the identity
// the target expects. A mutated seed fails its checksum, so these are the inputs that reach
// the decoding past it.

#include <cstdio>
#include <cstdlib>
#include <string>

#include "decoder_store.hpp"
#include "entries.hpp"

namespace {

void write_seed(const std::string& dir, Eigen::Index rows, Eigen::Index cols,
                const std::string& method) {
  Eigen::MatrixXd d(rows, cols);
  for (Eigen::Index i = 0; i < d.size(); ++i) d.data()[i] = 0.001 * static_cast<double>(i) - 0.5;
  nefsim::SolveInfo info;
  info.rmses = Eigen::VectorXd::Constant(rows, 0.01);
  info.method = method;
  const nefsim::frontend::decoder_entry::Identity id{nefsim::fuzz::kDecoderCacheIdentity[0],
                                                     nefsim::fuzz::kDecoderCacheIdentity[1]};
  std::string bytes{static_cast<char>(rows - 1), static_cast<char>(cols - 1)};
  bytes += nefsim::frontend::decoder_entry::encode(d, info, id);
  const std::string path = dir + "/entry_" + std::to_string(rows) + "x" + std::to_string(cols);
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f || std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size() || std::fclose(f) != 0) {
    std::fprintf(stderr, "make_decoder_cache_seeds: cannot write %s\n", path.c_str());
    std::exit(1);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_decoder_cache_seeds DIR\n");
    return 2;
  }
  write_seed(argv[1], 1, 1, "cholesky-primal");
  write_seed(argv[1], 2, 5, "cholesky-dual");
  write_seed(argv[1], 4, 8, "");
  return 0;
}
