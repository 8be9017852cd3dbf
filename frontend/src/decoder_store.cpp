#include "decoder_store.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "nefsim/core/errors.hpp"

namespace nefsim::frontend {
namespace {

constexpr std::uint32_t kFormat = 1;  // bump when the stored layout or any solve changes

// Two FNV-1a streams with different offset bases: 128 bits, ample for a cache's keys.
struct Hash128 {
  std::uint64_t a = 14695981039346656037ull, b = 0x84222325cbf29ce4ull;
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) {
      a = (a ^ c[i]) * 1099511628211ull;
      b = (b ^ c[i]) * 0x100000001b3ull + 0x9e3779b97f4a7c15ull;
    }
  }
  void text(const std::string& s) {
    const std::uint64_t n = s.size();
    bytes(&n, sizeof n);
    bytes(s.data(), s.size());
  }
  template <class M>
  void matrix(const M& m) {
    const std::int64_t shape[2] = {m.rows(), m.cols()};
    bytes(shape, sizeof shape);
    bytes(m.data(), static_cast<std::size_t>(m.size()) * sizeof(double));
  }
  std::string hex() const {
    char out[33];
    std::snprintf(out, sizeof out, "%016llx%016llx", static_cast<unsigned long long>(a), static_cast<unsigned long long>(b));
    return out;
  }
};

}  // namespace

std::string DecoderStore::key(const BuiltEnsemble& pre, const Solver& solver, const Eigen::MatrixXd& eval_points,
                              const Eigen::MatrixXd& targets) {
  Hash128 h;
  h.bytes(&kFormat, sizeof kFormat);
  h.text(pre.neuron->describe());
  h.text(solver.describe());
  h.matrix(pre.encoders);
  h.matrix(pre.intercepts);
  h.matrix(pre.scaled_encoders);
  h.matrix(pre.bias);
  h.matrix(eval_points);
  h.matrix(targets);
  return h.hex();
}

std::optional<Eigen::MatrixXd> DecoderStore::load(const std::string& key, SolveInfo& info) const {
  std::ifstream in(dir_ + "/" + key + ".decoders", std::ios::binary);
  if (!in) return std::nullopt;
  std::int64_t rows = 0, cols = 0, n_rmse = 0, n_method = 0;
  in.read(reinterpret_cast<char*>(&rows), sizeof rows).read(reinterpret_cast<char*>(&cols), sizeof cols);
  in.read(reinterpret_cast<char*>(&n_rmse), sizeof n_rmse).read(reinterpret_cast<char*>(&n_method), sizeof n_method);
  if (!in || rows < 0 || cols < 0 || n_rmse < 0 || n_method < 0 || n_method > 256) return std::nullopt;
  Eigen::MatrixXd d(rows, cols);
  Eigen::VectorXd rmses(n_rmse);
  std::string method(static_cast<std::size_t>(n_method), ' ');
  in.read(reinterpret_cast<char*>(d.data()), static_cast<std::streamsize>(d.size() * sizeof(double)));
  in.read(reinterpret_cast<char*>(rmses.data()), static_cast<std::streamsize>(rmses.size() * sizeof(double)));
  in.read(method.data(), n_method);
  if (!in) return std::nullopt;
  info.rmses = std::move(rmses);
  info.method = method + " (from the decoder cache)";
  info.seconds = 0.0;
  return d;
}

void DecoderStore::save(const std::string& key, const Eigen::MatrixXd& d, const SolveInfo& info) const {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw Error("decoder cache: cannot create '" + dir_ + "': " + ec.message());
  const std::string path = dir_ + "/" + key + ".decoders";
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    const std::int64_t head[4] = {d.rows(), d.cols(), info.rmses.size(), static_cast<std::int64_t>(info.method.size())};
    out.write(reinterpret_cast<const char*>(head), sizeof head);
    out.write(reinterpret_cast<const char*>(d.data()), static_cast<std::streamsize>(d.size() * sizeof(double)));
    out.write(reinterpret_cast<const char*>(info.rmses.data()), static_cast<std::streamsize>(info.rmses.size() * sizeof(double)));
    out.write(info.method.data(), static_cast<std::streamsize>(info.method.size()));
    if (!out) throw Error("decoder cache: cannot write '" + tmp + "': " + std::strerror(errno));
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw Error("decoder cache: cannot move '" + tmp + "' to '" + path + "': " + ec.message());
}

}  // namespace nefsim::frontend
