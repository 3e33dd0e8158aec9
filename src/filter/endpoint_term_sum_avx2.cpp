// AVX2 version of SumEndpointTerms: eight particles across the lanes of a
// register, one beam at a time, the distance codes and table values fetched
// with gathers. Compiled with -mavx2 -ffp-contract=off on x86-64 only (see
// CMakeLists.txt); every float operation mirrors ForEachEndpointCode so the
// sums equal the scalar loop's bit for bit.
#include "endpoint_term_sum.h"

#if defined(TAG_AMCL_WITH_AVX2)
#include <immintrin.h>

#include <cmath>

namespace tag_amcl {
namespace internal {

bool SumEndpointTermsAvx2(const GridView& grid, const SelectedBeams& beams,
                          const ParticleSet& particles, const float* table, float* sums) {
  static const bool cpu_has_avx2 = __builtin_cpu_supports("avx2");
  if (!cpu_has_avx2) return false;

  const size_t n = particles.size();
  const int n_beams = static_cast<int>(beams.size());
  const float k = grid.inv_resolution;
  const float* ex = beams.end_x.data();
  const float* ey = beams.end_y.data();
  const __m256 width = _mm256_set1_ps(static_cast<float>(grid.width));
  const __m256 height = _mm256_set1_ps(static_cast<float>(grid.height));
  const __m256 zero = _mm256_setzero_ps();
  const __m256i stride = _mm256_set1_epi32(grid.width);
  const __m256i low16 = _mm256_set1_epi32(0xFFFF);
  const __m256i outside = _mm256_set1_epi32(grid.outside_code);
  // The codes are 16-bit; a 32-bit gather reads two bytes past the last
  // cell, which LikelihoodField pads.
  const int* codes = reinterpret_cast<const int*>(grid.codes);

  size_t i = 0;
  alignas(32) float px[8], py[8], pc[8], ps[8];
  for (; i + 8 <= n; i += 8) {
    for (int lane = 0; lane < 8; ++lane) {
      // Same per-particle set-up as ForEachEndpointCode.
      const Pose2 base_in_grid = grid.grid_from_map * particles.pose(i + lane);
      px[lane] = static_cast<float>(base_in_grid.x) * k;
      py[lane] = static_cast<float>(base_in_grid.y) * k;
      pc[lane] = static_cast<float>(std::cos(base_in_grid.yaw)) * k;
      ps[lane] = static_cast<float>(std::sin(base_in_grid.yaw)) * k;
    }
    const __m256 x = _mm256_load_ps(px), y = _mm256_load_ps(py);
    const __m256 c = _mm256_load_ps(pc), s = _mm256_load_ps(ps);
    __m256 sum = _mm256_setzero_ps();
    for (int b = 0; b < n_beams; ++b) {
      const __m256 bx = _mm256_set1_ps(ex[b]), by = _mm256_set1_ps(ey[b]);
      // gx = px + c*ex - s*ey, evaluated left to right as in the scalar loop.
      const __m256 gx = _mm256_sub_ps(_mm256_add_ps(x, _mm256_mul_ps(c, bx)), _mm256_mul_ps(s, by));
      const __m256 gy = _mm256_add_ps(_mm256_add_ps(y, _mm256_mul_ps(s, bx)), _mm256_mul_ps(c, by));
      const __m256 inside = _mm256_and_ps(
          _mm256_and_ps(_mm256_cmp_ps(gx, zero, _CMP_GE_OQ), _mm256_cmp_ps(gy, zero, _CMP_GE_OQ)),
          _mm256_and_ps(_mm256_cmp_ps(gx, width, _CMP_LT_OQ), _mm256_cmp_ps(gy, height, _CMP_LT_OQ)));
      const __m256i cell = _mm256_add_epi32(_mm256_mullo_epi32(_mm256_cvttps_epi32(gy), stride),
                                            _mm256_cvttps_epi32(gx));
      __m256i code = _mm256_mask_i32gather_epi32(outside, codes, cell, _mm256_castps_si256(inside), 2);
      code = _mm256_and_si256(code, low16);
      sum = _mm256_add_ps(sum, _mm256_i32gather_ps(table, code, 4));
    }
    _mm256_storeu_ps(sums + i, sum);
  }
  SumEndpointTermsScalar(grid, beams, particles, i, n, table, sums);
  return true;
}

}  // namespace internal
}  // namespace tag_amcl
#endif  // TAG_AMCL_WITH_AVX2
