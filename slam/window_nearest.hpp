// The matcher's per-return look-up (eq. (11), and p(z | m, x) in eq. (13)-(15), (17)): the squared
// distance from a return's end point to the mean hit of the nearest obstacle among the 3 x 3 cells
// around it. Three forms of one computation: a scalar one; where the compiler targets SSE2 (every
// x86-64 build), one that does a row of the window in four lanes; and, on x86-64 CPUs with AVX2
// (checked at run time by the caller), one that does two windows at once in eight-lane registers.
// The vector forms compute each cell's distance with the same single-precision operations in the
// same order as the scalar one (no fused multiply-add: none is built with FMA), and their minimum
// in another order, which is exact (no NaN or -0 arises), so all give bit-identical results
// (window_nearest_test.cpp checks it), and so does a replay with any.
#pragma once

#include <cstring>

#include "slam/tiled_grid.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#if defined(__x86_64__) && defined(__GNUC__)
// WindowNearestPairAvx2 exists: x86-64 with GCC or Clang, whose target("avx2") builds it for
// CPUs that have AVX2 whatever the build's flags; its caller checks the CPU
// (__builtin_cpu_supports("avx2")).
#define TESTBED_WINDOW_NEAREST_AVX2 1
#include <immintrin.h>
#endif

namespace testbed::slam {

/// What the look-up returns when no obstacle lies in the window (cells^2).
constexpr float kNoMatch = 8.0f;  // (2 cells)^2 * 2: the farthest point of the window

/// A return's surface normal (nu, nv), a unit vector in the cell frame, and the weight of the part
/// of its squared distance along that surface (the part along the normal, across the surface,
/// counts whole): MatcherOptions::along_weight, or 1 for a return without a normal.
struct Across {
  float nu = 0.0f, nv = 0.0f;
  float along = 1.0f;
};

/// The window's three rows of cells, j = -1, 0, 1 (row[0] is j = -1), each pointing at its cell
/// i = -1; the cells i = -1, 0, 1 follow it. Each pointer must have 16 readable bytes (four
/// cells): the vector form loads the fourth cell and ignores it.
struct WindowRows {
  const GridCell* row[3];
};
static_assert(sizeof(GridCell) == 4, "the vector form reads a cell as one 32-bit lane");

/// Squared distance (cells^2) from (fu, fv), the end point's position in the centre cell (cells,
/// from its lower-left corner), to the mean hit of the nearest cell of `w` that is an obstacle
/// (IsObstacle with `threshold_q`); kNoMatch if none is. With kAcross, the part of the squared
/// distance along the surface counts `across.along` of itself (Across).
template <bool kAcross>
inline float WindowNearestScalar(const WindowRows& w, float fu, float fv, int threshold_q,
                                 const Across& across = {}) {
  constexpr float kHit = 1.0f / 256.0f;  // GridCell::hit_x, hit_y are in 1/256 of a cell
  float best = kNoMatch;
  for (int j = -1; j <= 1; ++j) {
    const GridCell* row = w.row[j + 1] + 1;
    for (int i = -1; i <= 1; ++i) {
      const GridCell& cell = row[i];
      const float du = (fu - static_cast<float>(i)) - static_cast<float>(cell.hit_x) * kHit;
      const float dv = (fv - static_cast<float>(j)) - static_cast<float>(cell.hit_y) * kHit;
      float d2 = du * du + dv * dv;
      if constexpr (kAcross) {
        const float a = du * across.nu + dv * across.nv;  // across the surface: d.n
        d2 = a * a + across.along * (d2 - a * a);
      }
      // Branch-free: which cells are obstacles is unpredictable, and a mispredicted branch costs
      // more than the arithmetic.
      const bool obstacle = IsObstacle(cell, threshold_q);
      best = obstacle && d2 < best ? d2 : best;
    }
  }
  return best;
}

#if defined(__SSE2__)
/// WindowNearestScalar, a row at a time in four lanes (i = -1, 0, 1 and an unused fourth).
template <bool kAcross>
inline float WindowNearestSse2(const WindowRows& w, float fu, float fv, int threshold_q,
                               const Across& across = {}) {
  const __m128 hit = _mm_set1_ps(1.0f / 256.0f);
  const __m128 no_match = _mm_set1_ps(kNoMatch);
  const __m128 fu4 = _mm_sub_ps(_mm_set1_ps(fu), _mm_set_ps(2.0f, 1.0f, 0.0f, -1.0f));
  const __m128i threshold = _mm_set1_epi32(threshold_q);
  const __m128i three_lanes = _mm_set_epi32(0, -1, -1, -1);
  const __m128i byte = _mm_set1_epi32(0xff);
  __m128 best = no_match;
  for (int r = 0; r < 3; ++r) {
    __m128i c;
    std::memcpy(&c, w.row[r], sizeof(c));  // four cells; little-endian lanes (x86)
    // GridCell as a 32-bit lane: bits 0-15 log_odds (signed), 16-23 hit_x, 24-31 hit_y.
    const __m128i q = _mm_srai_epi32(_mm_slli_epi32(c, 16), 16);
    const __m128 hx = _mm_cvtepi32_ps(_mm_and_si128(_mm_srli_epi32(c, 16), byte));
    const __m128 hy = _mm_cvtepi32_ps(_mm_srli_epi32(c, 24));
    const __m128 du = _mm_sub_ps(fu4, _mm_mul_ps(hx, hit));
    const __m128 dv = _mm_sub_ps(_mm_set1_ps(fv - static_cast<float>(r - 1)), _mm_mul_ps(hy, hit));
    __m128 d2 = _mm_add_ps(_mm_mul_ps(du, du), _mm_mul_ps(dv, dv));
    if constexpr (kAcross) {
      const __m128 a = _mm_add_ps(_mm_mul_ps(du, _mm_set1_ps(across.nu)),
                                  _mm_mul_ps(dv, _mm_set1_ps(across.nv)));
      const __m128 aa = _mm_mul_ps(a, a);
      d2 = _mm_add_ps(aa, _mm_mul_ps(_mm_set1_ps(across.along), _mm_sub_ps(d2, aa)));
    }
    const __m128 obstacle =
        _mm_castsi128_ps(_mm_and_si128(_mm_cmpgt_epi32(q, threshold), three_lanes));
    best = _mm_min_ps(best, _mm_or_ps(_mm_and_ps(obstacle, d2), _mm_andnot_ps(obstacle, no_match)));
  }
  best = _mm_min_ps(best, _mm_shuffle_ps(best, best, _MM_SHUFFLE(1, 0, 3, 2)));
  best = _mm_min_ps(best, _mm_shuffle_ps(best, best, _MM_SHUFFLE(2, 3, 0, 1)));
  return _mm_cvtss_f32(best);
}
#endif

#if defined(TESTBED_WINDOW_NEAREST_AVX2)
namespace avx2 {
// Two rows of four cells in one register (`lo` in lanes 0-3).
[[gnu::target("avx2")]] inline __m256i Rows(const GridCell* lo, const GridCell* hi) {
  __m128i l, h;
  std::memcpy(&l, lo, sizeof(l));
  std::memcpy(&h, hi, sizeof(h));
  return _mm256_inserti128_si256(_mm256_castsi128_si256(l), h, 1);
}
[[gnu::target("avx2")]] inline __m256 Halves(__m128 lo, __m128 hi) {
  return _mm256_insertf128_ps(_mm256_castps128_ps256(lo), hi, 1);
}
[[gnu::target("avx2")]] inline __m256 Each(float lo, float hi) {
  return Halves(_mm_set1_ps(lo), _mm_set1_ps(hi));
}
// Two rows of WindowNearestSse2's loop body: each lane's squared distance where its cell is an
// obstacle (lanes 3 and 7 never are), kNoMatch elsewhere.
template <bool kAcross>
[[gnu::target("avx2")]] inline __m256 Lanes(__m256i c, __m256 fu, __m256 fv, __m256 nu, __m256 nv,
                                            __m256 along, int threshold_q) {
  const __m256 hit = _mm256_set1_ps(1.0f / 256.0f);
  const __m256 no_match = _mm256_set1_ps(kNoMatch);
  const __m256i three_lanes = _mm256_set_epi32(0, -1, -1, -1, 0, -1, -1, -1);
  const __m256i byte = _mm256_set1_epi32(0xff);
  // GridCell as a 32-bit lane: bits 0-15 log_odds (signed), 16-23 hit_x, 24-31 hit_y.
  const __m256i q = _mm256_srai_epi32(_mm256_slli_epi32(c, 16), 16);
  const __m256 hx = _mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srli_epi32(c, 16), byte));
  const __m256 hy = _mm256_cvtepi32_ps(_mm256_srli_epi32(c, 24));
  const __m256 du = _mm256_sub_ps(fu, _mm256_mul_ps(hx, hit));
  const __m256 dv = _mm256_sub_ps(fv, _mm256_mul_ps(hy, hit));
  __m256 d2 = _mm256_add_ps(_mm256_mul_ps(du, du), _mm256_mul_ps(dv, dv));
  if constexpr (kAcross) {
    const __m256 a = _mm256_add_ps(_mm256_mul_ps(du, nu), _mm256_mul_ps(dv, nv));
    const __m256 aa = _mm256_mul_ps(a, a);
    d2 = _mm256_add_ps(aa, _mm256_mul_ps(along, _mm256_sub_ps(d2, aa)));
  }
  const __m256 obstacle = _mm256_castsi256_ps(
      _mm256_and_si256(_mm256_cmpgt_epi32(q, _mm256_set1_epi32(threshold_q)), three_lanes));
  return _mm256_or_ps(_mm256_and_ps(obstacle, d2), _mm256_andnot_ps(obstacle, no_match));
}
}  // namespace avx2

/// WindowNearestSse2 for two windows at once, in eight-lane registers: A holds rows j = -1, 0 of
/// window 0, B its row 1 and row -1 of window 1, C rows 0, 1 of window 1. Every lane does the
/// single-precision operations of the four-lane form in the same order (no fused multiply-add: the
/// target is avx2 alone), and a minimum is exact in any order, so each result is the scalar
/// form's to the bit (window_nearest_test.cpp checks it). Needs a CPU with AVX2.
template <bool kAcross>
[[gnu::target("avx2")]] inline void WindowNearestPairAvx2(const WindowRows& w0, float fu0,
                                                          float fv0, const Across& a0,
                                                          const WindowRows& w1, float fu1,
                                                          float fv1, const Across& a1,
                                                          int threshold_q, float* d0, float* d1) {
  using avx2::Each;
  using avx2::Halves;
  using avx2::Rows;
  const __m128 columns = _mm_set_ps(2.0f, 1.0f, 0.0f, -1.0f);
  const __m128 u0 = _mm_sub_ps(_mm_set1_ps(fu0), columns);
  const __m128 u1 = _mm_sub_ps(_mm_set1_ps(fu1), columns);
  // Row r's fv - (r - 1), as the four-lane form computes it.
  const float v0[3] = {fv0 - (-1.0f), fv0 - 0.0f, fv0 - 1.0f};
  const float v1[3] = {fv1 - (-1.0f), fv1 - 0.0f, fv1 - 1.0f};
  const __m256 a = avx2::Lanes<kAcross>(Rows(w0.row[0], w0.row[1]), Halves(u0, u0),
                                        Each(v0[0], v0[1]), Each(a0.nu, a0.nu), Each(a0.nv, a0.nv),
                                        Each(a0.along, a0.along), threshold_q);
  const __m256 b = avx2::Lanes<kAcross>(Rows(w0.row[2], w1.row[0]), Halves(u0, u1),
                                        Each(v0[2], v1[0]), Each(a0.nu, a1.nu), Each(a0.nv, a1.nv),
                                        Each(a0.along, a1.along), threshold_q);
  const __m256 c = avx2::Lanes<kAcross>(Rows(w1.row[1], w1.row[2]), Halves(u1, u1),
                                        Each(v1[1], v1[2]), Each(a1.nu, a1.nu), Each(a1.nv, a1.nv),
                                        Each(a1.along, a1.along), threshold_q);
  // Window 0: a's two halves and b's low one; window 1: b's high half and c's two.
  const __m128 m0 = _mm_min_ps(_mm_min_ps(_mm256_castps256_ps128(a), _mm256_extractf128_ps(a, 1)),
                               _mm256_castps256_ps128(b));
  const __m128 m1 = _mm_min_ps(_mm_min_ps(_mm256_extractf128_ps(b, 1), _mm256_castps256_ps128(c)),
                               _mm256_extractf128_ps(c, 1));
  __m256 m = Halves(m0, m1);  // the shuffles below stay within each 128-bit half
  m = _mm256_min_ps(m, _mm256_shuffle_ps(m, m, _MM_SHUFFLE(1, 0, 3, 2)));
  m = _mm256_min_ps(m, _mm256_shuffle_ps(m, m, _MM_SHUFFLE(2, 3, 0, 1)));
  *d0 = _mm256_cvtss_f32(m);
  *d1 = _mm_cvtss_f32(_mm256_extractf128_ps(m, 1));
}
#endif

/// The form the matcher uses: the vector one where available.
template <bool kAcross>
inline float WindowNearest(const WindowRows& w, float fu, float fv, int threshold_q,
                           const Across& across = {}) {
#if defined(__SSE2__)
  return WindowNearestSse2<kAcross>(w, fu, fv, threshold_q, across);
#else
  return WindowNearestScalar<kAcross>(w, fu, fv, threshold_q, across);
#endif
}

}  // namespace testbed::slam
