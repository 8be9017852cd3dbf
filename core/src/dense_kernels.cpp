#include "dense_kernels.hpp"

#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <string>

#include <sys/mman.h>

#include "nefsim/core/errors.hpp"

extern "C" {
void dsyrk_(const char* uplo, const char* trans, const int* n, const int* k, const double* alpha,
            const double* a, const int* lda, const double* beta, double* c, const int* ldc);
void dpotrf_(const char* uplo, const int* n, double* a, const int* lda, int* info);
void dpotrs_(const char* uplo, const int* n, const int* nrhs, const double* a, const int* lda,
             double* b, const int* ldb, int* info);
void openblas_set_num_threads(int n);
}

namespace nefsim::dense {
namespace {

// Two threads: the machines this project targets have two cores.
constexpr int kThreads = 2;
constexpr std::size_t kHugePage = std::size_t{2} << 20;

int as_int(Eigen::Index v) {
  if (v > std::numeric_limits<int>::max()) throw Error("matrix dimension too large for BLAS");
  return static_cast<int>(v);
}

void fix_threads() { openblas_set_num_threads(kThreads); }

double* allocate_zeroed(Eigen::Index n) {
  const std::size_t bytes = static_cast<std::size_t>(n) * static_cast<std::size_t>(n) * sizeof(double);
  const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
  void* p = std::aligned_alloc(kHugePage, rounded ? rounded : kHugePage);
  if (!p) throw std::bad_alloc();
  madvise(p, rounded, MADV_HUGEPAGE);  // advice only: without THP it is ordinary memory
  std::memset(p, 0, bytes);
  return static_cast<double*>(p);
}

}  // namespace

void SquareBuffer::Free::operator()(double* p) const { std::free(p); }

SquareBuffer::SquareBuffer(Eigen::Index n) : data_(allocate_zeroed(n)), map_(data_.get(), n, n) {}

void add_gram(Eigen::Ref<Eigen::MatrixXd> G, const Eigen::MatrixXd& block, Eigen::Index lo, Eigen::Index w) {
  if (w <= 0) return;
  fix_threads();
  const int n = as_int(w), k = as_int(block.rows()), lda = as_int(block.rows()), ldc = as_int(G.outerStride());
  const double one = 1.0;
  dsyrk_("L", "T", &n, &k, &one, block.data() + lo * block.rows(), &lda, &one,
         G.data() + lo + lo * G.outerStride(), &ldc);
}

bool cholesky(Eigen::Ref<Eigen::MatrixXd> G) {
  fix_threads();
  const int n = as_int(G.rows()), lda = as_int(G.outerStride());
  int info = 0;
  dpotrf_("L", &n, G.data(), &lda, &info);
  return info == 0;
}

void cholesky_solve(const Eigen::Ref<const Eigen::MatrixXd>& L, Eigen::MatrixXd& B) {
  fix_threads();
  const int n = as_int(L.rows()), lda = as_int(L.outerStride()), nrhs = as_int(B.cols()), ldb = as_int(B.rows());
  int info = 0;
  dpotrs_("L", &n, &nrhs, L.data(), &lda, B.data(), &ldb, &info);
  if (info != 0) throw InternalError("dpotrs rejected argument " + std::to_string(-info));
}

}  // namespace nefsim::dense
