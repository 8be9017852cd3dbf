#pragma once
// The few dense kernels the decoder solve spends its time in, on OpenBLAS: its Cholesky is
// about 3x faster than Eigen's LLT on this project's machines (n = 2048: 0.063 s vs 0.186 s).
// OpenBLAS's results depend on its thread count and on the kernels it runs, so every call runs
// with the same fixed count, and the kernels are chosen from the CPU (dense_kernels.cpp),
// whatever the environment (OPENBLAS_NUM_THREADS, OPENBLAS_CORETYPE) or nefsim's own
// parallelism: same inputs and CPU, same bits.

#include <cstddef>
#include <memory>

#include <Eigen/Dense>

namespace nefsim::dense {

/// A zeroed n x n matrix in 2 MiB-aligned memory marked for transparent huge pages. First
/// touching fresh memory is the slow part of a large solve on a virtual machine (an 800 MB
/// Gram matrix took 2.1 s to zero in 4 KiB pages, 1.2 s in 2 MiB pages).
class SquareBuffer {
 public:
  explicit SquareBuffer(Eigen::Index n);
  Eigen::Map<Eigen::MatrixXd>& matrix() { return map_; }

 private:
  struct Free {
    void operator()(double* p) const;
  };
  std::unique_ptr<double, Free> data_;
  Eigen::Map<Eigen::MatrixXd> map_;
};

/// G[lo:lo+w, lo:lo+w] (lower triangle) += B^T B for B = block.middleCols(lo, w).
void add_gram(Eigen::Ref<Eigen::MatrixXd> G, const Eigen::MatrixXd& block, Eigen::Index lo,
              Eigen::Index w);

/// Factors the lower triangle of G in place as L L^T; false when G is not positive definite.
bool cholesky(Eigen::Ref<Eigen::MatrixXd> G);

/// Solves (L L^T) X = B in place of B, with L from cholesky().
void cholesky_solve(const Eigen::Ref<const Eigen::MatrixXd>& L, Eigen::MatrixXd& B);

}  // namespace nefsim::dense
