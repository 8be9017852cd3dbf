// The LIF kernel for AVX-512 (F and VL) with FMA: 8 neurons per vector. Built with
// -mavx512f -mavx512vl -mavx2 -mfma (see core/CMakeLists.txt) and run only where the CPU has them.

#include <immintrin.h>

#include <sleef.h>

#include "lif_step.hpp"

namespace nefsim::lif_kernels {
namespace {

// Appends the lanes of `mask` as indices base + lane at list + count, compressed in a register
// and stored whole (a masked compress-store to memory is microcoded and slow on some cores).
// count <= base, so the eight stores stay below base + 8, within the list's capacity n.
inline std::size_t append(std::uint32_t* list, std::size_t count, __mmask8 mask, __m256i index) {
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(list + count),
                      _mm256_maskz_compress_epi32(mask, index));
  return count + static_cast<std::size_t>(__builtin_popcount(mask));
}

// GCC 12 warns that the _mm512_undefined_pd() inside the unmasked _mm512_max_pd "may be used
// uninitialized": a false positive, its all-ones mask never reads it.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
struct Avx512 {
  static constexpr std::size_t width = 8;

  static std::size_t pass(const Constants& c, double* v, double* rt, const double* J, std::size_t n,
                          std::uint32_t* active, std::uint32_t* partial, std::size_t& n_partial) {
    const __m512d dt = _mm512_set1_pd(c.dt), decay = _mm512_set1_pd(c.decay);
    const __m512d hold = _mm512_set1_pd(-0.0), v_min = _mm512_set1_pd(c.v_min);
    const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0);
    const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    std::size_t k = 0, np = n_partial, i = 0;
    for (; i + 8 <= n; i += 8) {
      const __m512d r = _mm512_sub_pd(_mm512_loadu_pd(rt + i), dt);
      _mm512_storeu_pd(rt + i, r);
      const __m512d vi = _mm512_loadu_pd(v + i);
      const __m512d factor =
          _mm512_mask_blend_pd(_mm512_cmp_pd_mask(r, zero, _CMP_LE_OQ), hold, decay);
      const __m512d vn =
          _mm512_sub_pd(vi, _mm512_mul_pd(_mm512_sub_pd(_mm512_loadu_pd(J + i), vi), factor));
      // maxpd returns its second operand when either is NaN: v_min first keeps a NaN voltage.
      _mm512_storeu_pd(v + i, _mm512_max_pd(v_min, vn));
      const __m512d next = _mm512_sub_pd(r, dt);
      const __mmask8 leaving =
          _mm512_cmp_pd_mask(next, zero, _CMP_GT_OQ) & _mm512_cmp_pd_mask(next, dt, _CMP_LT_OQ);
      const __m256i index = _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(i)), lane);
      k = append(active, k, _mm512_cmp_pd_mask(vn, one, _CMP_GT_OQ), index);
      np = append(partial, np, leaving, index);
    }
    n_partial = np;
    return pass_one_by_one<Avx512>(c, v, rt, J, i, n, active, k, partial, n_partial);
  }
  static void log1p(double* x, std::size_t m) {
    for (std::size_t f = 0; f < m; f += 8)
      _mm512_storeu_pd(x + f, Sleef_finz_log1pd8_u10avx512f(_mm512_loadu_pd(x + f)));
  }
  static void expm1(double* x, std::size_t m) {
    for (std::size_t f = 0; f < m; f += 8)
      _mm512_storeu_pd(x + f, Sleef_finz_expm1d8_u10avx512f(_mm512_loadu_pd(x + f)));
  }
};
#pragma GCC diagnostic pop

}  // namespace

std::size_t step_avx512(const Constants& c, State& s, const double* J, std::size_t n,
                        std::uint32_t* active, double* value) {
  return lif_step<Avx512>(c, s, J, n, active, value);
}

}  // namespace nefsim::lif_kernels
