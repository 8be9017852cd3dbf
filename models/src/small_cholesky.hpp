#pragma once
// In-place Cholesky solve of a small symmetric positive definite system on raw row-major
// storage: a few dozen flops at the sizes of a plant's mass matrix or an MPC subproblem, where
// Eigen's dynamic-size LLT costs more in overhead and would allocate. Private to models/.

#include <cmath>
#include <cstddef>

namespace nefsim::models::detail {

/// Factors the lower triangle of the N x N row-major `a` in place (L L' = a) and overwrites `b`
/// with the solution of a x = b. N is NN when NN > 0 (the loops then unroll), else n_runtime.
/// Returns false, leaving a and b partly overwritten, when a pivot is not positive.
template <std::size_t NN = 0>
bool cholesky_solve(double* a, double* b, std::size_t n_runtime) {
  const std::size_t N = NN ? NN : n_runtime;
  for (std::size_t j = 0; j < N; ++j) {
    double d = a[j * N + j];
    for (std::size_t k = 0; k < j; ++k) d -= a[j * N + k] * a[j * N + k];
    if (!(d > 0)) return false;
    d = std::sqrt(d);
    a[j * N + j] = d;
    for (std::size_t i = j + 1; i < N; ++i) {
      double s = a[i * N + j];
      for (std::size_t k = 0; k < j; ++k) s -= a[i * N + k] * a[j * N + k];
      a[i * N + j] = s / d;
    }
  }
  for (std::size_t i = 0; i < N; ++i) {
    double s = b[i];
    for (std::size_t k = 0; k < i; ++k) s -= a[i * N + k] * b[k];
    b[i] = s / a[i * N + i];
  }
  for (std::size_t i = N; i-- > 0;) {
    double s = b[i];
    for (std::size_t k = i + 1; k < N; ++k) s -= a[k * N + i] * b[k];
    b[i] = s / a[i * N + i];
  }
  return true;
}

}  // namespace nefsim::models::detail
