#include "dense_kernels.hpp"

#include <dlfcn.h>
#include <sys/mman.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <optional>
#include <string>

#include "nefsim/core/blas_kernels.hpp"
#include "nefsim/core/errors.hpp"

namespace nefsim::dense {
namespace {

// Two threads: the machines this project targets have two cores.
constexpr int kThreads = 2;
constexpr std::size_t kHugePage = std::size_t{2} << 20;

int as_int(Eigen::Index v) {
  if (v > std::numeric_limits<int>::max()) throw Error("matrix dimension too large for BLAS");
  return static_cast<int>(v);
}

// OpenBLAS, loaded at its first use rather than linked, so that nefsim chooses its kernels as it
// chooses its thread count: from the CPU alone, so that the environment cannot change a
// decoder's bits. OpenBLAS reads its choice from OPENBLAS_CORETYPE while it loads, so the
// variable is set (or cleared, for OpenBLAS's own detection) for the load and then restored.
// Why choose at all: OpenBLAS 0.3.21 (Debian 12) does not know AMD's AVX-512 cores (Zen 4 and
// 5) and runs its AVX2 (Haswell) kernels there, a third slower than its AVX-512 (SkylakeX)
// ones (10,000-neuron solve: 12.2 s vs 9.0 s).
struct OpenBlas {
  void (*dsyrk)(const char* uplo, const char* trans, const int* n, const int* k,
                const double* alpha, const double* a, const int* lda, const double* beta, double* c,
                const int* ldc);
  void (*dpotrf)(const char* uplo, const int* n, double* a, const int* lda, int* info);
  void (*dpotrs)(const char* uplo, const int* n, const int* nrhs, const double* a, const int* lda,
                 double* b, const int* ldb, int* info);
  void (*set_num_threads)(int n);
  char* (*corename)();
};

// The core type to ask for, or none for OpenBLAS's own detection.
const char* preferred_core() {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  __builtin_cpu_init();
  if (__builtin_cpu_is("amd") && __builtin_cpu_supports("avx512f") &&
      __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512bw") &&
      __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl"))
    return "SKYLAKEX";
#endif
  return nullptr;
}

template <class Fn>
void bind(void* lib, Fn& fn, const char* name) {
  fn = reinterpret_cast<Fn>(dlsym(lib, name));
  if (!fn) throw Error(std::string("OpenBLAS (libopenblas.so.0) has no ") + name);
}

// setenv is not thread-safe; nefsim has no other thread of its own at its first solve (a sweep
// runs its rows as processes). When something loaded OpenBLAS first (LD_PRELOAD, a host
// program), that load's choice stands: slower, perhaps, never wrong.
OpenBlas load() {
  constexpr const char* kVar = "OPENBLAS_CORETYPE";
  const char* user = std::getenv(kVar);
  const std::optional<std::string> saved = user ? std::optional<std::string>(user) : std::nullopt;
  if (const char* core = preferred_core()) setenv(kVar, core, 1);
  else unsetenv(kVar);
  void* lib = dlopen("libopenblas.so.0", RTLD_NOW | RTLD_LOCAL);
  const std::string why = lib ? "" : dlerror();
  if (saved)  // child processes (nefsim plot's numpy) see the environment they were given
    setenv(kVar, saved->c_str(), 1);
  else unsetenv(kVar);
  if (!lib)
    throw Error("cannot load OpenBLAS (libopenblas.so.0), which the decoder solve needs: " + why +
                "; install Debian's libopenblas-dev (./dev.sh does)");
  OpenBlas b{};
  try {
    bind(lib, b.dsyrk, "dsyrk_");
    bind(lib, b.dpotrf, "dpotrf_");
    bind(lib, b.dpotrs, "dpotrs_");
    bind(lib, b.set_num_threads, "openblas_set_num_threads");
    bind(lib, b.corename, "openblas_get_corename");
  } catch (...) {
    dlclose(lib);
    throw;
  }
  return b;  // never unloaded: its threads live as long as the process
}

// OpenBLAS with its thread count fixed, for one call.
const OpenBlas& blas() {
  static const OpenBlas b = load();
  b.set_num_threads(kThreads);
  return b;
}

double* allocate_zeroed(Eigen::Index n) {
  const std::size_t bytes =
      static_cast<std::size_t>(n) * static_cast<std::size_t>(n) * sizeof(double);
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

void add_gram(Eigen::Ref<Eigen::MatrixXd> G, const Eigen::MatrixXd& block, Eigen::Index lo,
              Eigen::Index w) {
  if (w <= 0) return;
  const int n = as_int(w), k = as_int(block.rows()), lda = as_int(block.rows()),
            ldc = as_int(G.outerStride());
  const double one = 1.0;
  blas().dsyrk("L", "T", &n, &k, &one, block.data() + lo * block.rows(), &lda, &one,
               G.data() + lo + lo * G.outerStride(), &ldc);
}

bool cholesky(Eigen::Ref<Eigen::MatrixXd> G) {
  const int n = as_int(G.rows()), lda = as_int(G.outerStride());
  int info = 0;
  blas().dpotrf("L", &n, G.data(), &lda, &info);
  return info == 0;
}

void cholesky_solve(const Eigen::Ref<const Eigen::MatrixXd>& L, Eigen::MatrixXd& B) {
  const int n = as_int(L.rows()), lda = as_int(L.outerStride()), nrhs = as_int(B.cols()),
            ldb = as_int(B.rows());
  int info = 0;
  blas().dpotrs("L", &n, &nrhs, L.data(), &lda, B.data(), &ldb, &info);
  if (info != 0) throw InternalError("dpotrs rejected argument " + std::to_string(-info));
}

}  // namespace nefsim::dense

namespace nefsim {

std::string blas_kernels() { return dense::blas().corename(); }

bool blas_kernels_chosen() {
  const char* preferred = dense::preferred_core();
  if (!preferred) return true;  // OpenBLAS's own detection, whoever loaded it
  const std::string in_use = blas_kernels();
  return std::equal(in_use.begin(), in_use.end(), preferred, preferred + std::strlen(preferred),
                    [](char a, char b) { return std::toupper(a) == std::toupper(b); });
}

}  // namespace nefsim
