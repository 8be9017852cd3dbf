// The LIF kernel for AVX2 with FMA: 4 neurons per vector. Built with -mavx2 -mfma (see
// core/CMakeLists.txt) and run only where the CPU has both.

#include <immintrin.h>

#include <sleef.h>

#include "lif_step.hpp"

namespace nefsim::lif_kernels {
namespace {

// Lane offsets of the set bits of a 4-bit mask, packed to the front: AVX2's stand-in for a
// compress instruction.
struct Lanes4 {
  alignas(16) std::uint32_t of[16][4] = {};
  constexpr Lanes4() {
    for (unsigned m = 0; m < 16; ++m)
      for (unsigned b = 0, k = 0; b < 4; ++b)
        if (m >> b & 1) of[m][k++] = b;
  }
};
constexpr Lanes4 kLanes4{};

// Appends the lanes of `mask` as indices base + lane at list + count. count <= base, so the
// four stores stay below base + 4, within the list's capacity n.
inline std::size_t append(std::uint32_t* list, std::size_t count, unsigned mask, __m128i base) {
  const __m128i lanes = _mm_load_si128(reinterpret_cast<const __m128i*>(kLanes4.of[mask]));
  _mm_storeu_si128(reinterpret_cast<__m128i*>(list + count), _mm_add_epi32(base, lanes));
  return count + static_cast<std::size_t>(__builtin_popcount(mask));
}

struct Avx2 {
  static constexpr std::size_t width = 4;

  static std::size_t pass(const Constants& c, double* v, double* rt, const double* J, std::size_t n,
                          std::uint32_t* active, std::uint32_t* partial, std::size_t& n_partial) {
    const __m256d dt = _mm256_set1_pd(c.dt), decay = _mm256_set1_pd(c.decay);
    const __m256d hold = _mm256_set1_pd(-0.0), v_min = _mm256_set1_pd(c.v_min);
    const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0);
    std::size_t k = 0, np = n_partial, i = 0;
    for (; i + 4 <= n; i += 4) {
      const __m256d r = _mm256_sub_pd(_mm256_loadu_pd(rt + i), dt);
      _mm256_storeu_pd(rt + i, r);
      const __m256d vi = _mm256_loadu_pd(v + i);
      const __m256d factor = _mm256_blendv_pd(hold, decay, _mm256_cmp_pd(r, zero, _CMP_LE_OQ));
      const __m256d vn =
          _mm256_sub_pd(vi, _mm256_mul_pd(_mm256_sub_pd(_mm256_loadu_pd(J + i), vi), factor));
      // maxpd returns its second operand when either is NaN: v_min first keeps a NaN voltage.
      _mm256_storeu_pd(v + i, _mm256_max_pd(v_min, vn));
      const __m256d next = _mm256_sub_pd(r, dt);
      const __m256d leaving =
          _mm256_and_pd(_mm256_cmp_pd(next, zero, _CMP_GT_OQ), _mm256_cmp_pd(next, dt, _CMP_LT_OQ));
      const __m128i base = _mm_set1_epi32(static_cast<int>(i));
      k = append(active, k,
                 static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(vn, one, _CMP_GT_OQ))),
                 base);
      np = append(partial, np, static_cast<unsigned>(_mm256_movemask_pd(leaving)), base);
    }
    n_partial = np;
    return pass_one_by_one<Avx2>(c, v, rt, J, i, n, active, k, partial, n_partial);
  }
  static void log1p(double* x, std::size_t m) {
    for (std::size_t f = 0; f < m; f += 4)
      _mm256_storeu_pd(x + f, Sleef_finz_log1pd4_u10avx2(_mm256_loadu_pd(x + f)));
  }
  static void expm1(double* x, std::size_t m) {
    for (std::size_t f = 0; f < m; f += 4)
      _mm256_storeu_pd(x + f, Sleef_finz_expm1d4_u10avx2(_mm256_loadu_pd(x + f)));
  }
};

}  // namespace

std::size_t step_avx2(const Constants& c, State& s, const double* J, std::size_t n,
                      std::uint32_t* active, double* value) {
  return lif_step<Avx2>(c, s, J, n, active, value);
}

}  // namespace nefsim::lif_kernels
