// SIMD packs of doubles (std::experimental::simd, in libstdc++ since GCC 11):
// as wide as the target allows, 8 with AVX-512, 4 with AVX2, 2 with SSE2.
// The physics templates (Vec3T, PairKinematicsT, ...) take them in place of
// double, so one formula serves the scalar tests and the vector kernel.
// Element-wise IEEE arithmetic and sqrt are correctly rounded in both, so a
// pack and the scalar code give the same bits.
#pragma once

#include <cstdint>
#include <experimental/simd>
#if defined(__AVX512VL__)
#include <immintrin.h>
#endif

#include "core/vec3.hpp"

namespace rockdem {

namespace stdx = std::experimental;
using Pack = stdx::native_simd<double>;
inline constexpr std::size_t kPackWidth = Pack::size();

// Lane l holds v[index[l]] (a gather).
template <class Get>
ROCKDEM_INLINE Pack gather(Get get) {
  return Pack([&](auto lane) { return get(static_cast<std::size_t>(lane)); });
}

// Lane l holds array[index[l]] for a Vec3 array. (Lane-by-lane loads:
// measured faster here than AVX-512 gather instructions on Zen 5.)
ROCKDEM_INLINE Vec3T<Pack> gather3(const Vec3* array, const std::uint32_t* index) {
  return {gather([&](std::size_t l) { return array[index[l]].x; }),
          gather([&](std::size_t l) { return array[index[l]].y; }),
          gather([&](std::size_t l) { return array[index[l]].z; })};
}

// gather3 for indices in ascending order, as a pack of slots' particles i
// (InteractionStore is sorted by i): the pack's particles then usually lie
// within five consecutive ones, whose 15 doubles two loads bring in, and
// each component is one permute instead of eight loads and inserts. The same
// values (so the same bits) for any sorted index; gather3 when they are
// further apart or the loads would run past the array's n elements.
// (GCC 12 reports a false -Wmaybe-uninitialized inside its own
// _mm512_cvtepu32_epi64: the undefined pass-through of the masked builtin.)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
ROCKDEM_INLINE Vec3T<Pack> gather3_sorted(const Vec3* array, std::size_t n,
                                          const std::uint32_t* index) {
#if defined(__AVX512VL__)
  static_assert(sizeof(Vec3) == 3 * sizeof(double) && kPackWidth == 8);
  const std::uint32_t first = index[0];
  if (index[kPackWidth - 1] - first > 4 || first + 6 > n) return gather3(array, index);
  const double* base = &array[first].x;
  const __m512d lo = _mm512_loadu_pd(base), hi = _mm512_loadu_pd(base + 8);
  const __m256i rel = _mm256_sub_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(index)),
                                       _mm256_set1_epi32(static_cast<int>(first)));
  const __m512i r = _mm512_cvtepu32_epi64(rel);
  const __m512i ox = _mm512_add_epi64(r, _mm512_add_epi64(r, r));  // 3 (index - first)
  const __m512i one = _mm512_set1_epi64(1);
  const __m512i oy = _mm512_add_epi64(ox, one), oz = _mm512_add_epi64(oy, one);
  return {Pack(_mm512_permutex2var_pd(lo, ox, hi)), Pack(_mm512_permutex2var_pd(lo, oy, hi)),
          Pack(_mm512_permutex2var_pd(lo, oz, hi))};
#else
  (void)n;
  return gather3(array, index);
#endif
}
#pragma GCC diagnostic pop

// gather3 by rows: each particle's x, y, z come in by one masked load (the
// fourth double masked off, so the last particle's load stays inside the
// array), two particles to a register, and two rounds of shuffles turn the
// eight rows into the three component packs: 15 instructions where the
// lane-by-lane gather takes some 40 and holds a register per address. The
// same values for any index. (GCC 12 reports a false
// -Wmaybe-uninitialized inside its own _mm512_insertf64x4: the upper half
// of the cast, undefined until the insert fills it.)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
ROCKDEM_INLINE Vec3T<Pack> gather3_rows(const Vec3* array, const std::uint32_t* index) {
#if defined(__AVX512VL__)
  static_assert(sizeof(Vec3) == 3 * sizeof(double) && kPackWidth == 8);
  // Lanes 0-2: particle index[l]; lanes 4-6: particle index[l + 4].
  const auto two_rows = [&](std::size_t l) {
    const __m256d lo = _mm256_maskz_loadu_pd(0x7, &array[index[l]].x);
    const __m256d hi = _mm256_maskz_loadu_pd(0x7, &array[index[l + 4]].x);
    return _mm512_insertf64x4(_mm512_castpd256_pd512(lo), hi, 1);
  };
  const __m512d r0 = two_rows(0), r1 = two_rows(1), r2 = two_rows(2), r3 = two_rows(3);
  // Within each 128-bit quarter: (x0 x1 | z0 z1 | x4 x5 | z4 z5) and (y0 y1 | 0 0 | y4 y5 | 0 0).
  const __m512d xz01 = _mm512_unpacklo_pd(r0, r1), y01 = _mm512_unpackhi_pd(r0, r1);
  const __m512d xz23 = _mm512_unpacklo_pd(r2, r3), y23 = _mm512_unpackhi_pd(r2, r3);
  const __m512i first = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13);
  const __m512i second = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  return {Pack(_mm512_permutex2var_pd(xz01, first, xz23)),
          Pack(_mm512_permutex2var_pd(y01, first, y23)),
          Pack(_mm512_permutex2var_pd(xz01, second, xz23))};
#else
  return gather3(array, index);
#endif
}
#pragma GCC diagnostic pop

// Lane l holds array[index[l]] for a double array.
ROCKDEM_INLINE Pack gather1(const double* array, const std::uint32_t* index) {
  return gather([&](std::size_t l) { return array[index[l]]; });
}

// The transpose of eight packs: row l of rows (8 doubles, 64-byte aligned,
// rows 8 doubles apart) gets lane l of column[0..7]. Three rounds of
// shuffles (8 unpacks, then twice 8 quarter shuffles) and one aligned store
// a row, where lane-by-lane copies take 64 scalar loads; the same values
// either way. (GCC 12 reports a false -Wuninitialized inside its own unpack
// and shuffle intrinsics when the packs are constants: the undefined
// pass-through of the masked builtins.)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
ROCKDEM_INLINE void store_transposed(const Pack (&column)[8], double* rows) {
#if defined(__AVX512VL__)
  static_assert(kPackWidth == 8);
  __m512d c[8];
  for (std::size_t k = 0; k < 8; ++k) c[k] = static_cast<__m512d>(column[k]);
  // Pairs of columns interleaved: t[2m] holds lanes 0, 2, 4, 6 of columns
  // 2m and 2m + 1 (one 128-bit quarter a lane), t[2m + 1] lanes 1, 3, 5, 7.
  __m512d t[8];
  for (std::size_t m = 0; m < 4; ++m) {
    t[2 * m] = _mm512_unpacklo_pd(c[2 * m], c[2 * m + 1]);
    t[2 * m + 1] = _mm512_unpackhi_pd(c[2 * m], c[2 * m + 1]);
  }
  // Then the quarters gathered: row r takes quarter (r / 2) of t[r % 2],
  // t[r % 2 + 2], t[r % 2 + 4] and t[r % 2 + 6].
  for (std::size_t odd = 0; odd < 2; ++odd) {
    const __m512d a02 = _mm512_shuffle_f64x2(t[odd], t[odd + 2], _MM_SHUFFLE(2, 0, 2, 0));
    const __m512d a13 = _mm512_shuffle_f64x2(t[odd], t[odd + 2], _MM_SHUFFLE(3, 1, 3, 1));
    const __m512d b02 = _mm512_shuffle_f64x2(t[odd + 4], t[odd + 6], _MM_SHUFFLE(2, 0, 2, 0));
    const __m512d b13 = _mm512_shuffle_f64x2(t[odd + 4], t[odd + 6], _MM_SHUFFLE(3, 1, 3, 1));
    _mm512_store_pd(rows + 8 * (0 + odd), _mm512_shuffle_f64x2(a02, b02, _MM_SHUFFLE(2, 0, 2, 0)));
    _mm512_store_pd(rows + 8 * (2 + odd), _mm512_shuffle_f64x2(a13, b13, _MM_SHUFFLE(2, 0, 2, 0)));
    _mm512_store_pd(rows + 8 * (4 + odd), _mm512_shuffle_f64x2(a02, b02, _MM_SHUFFLE(3, 1, 3, 1)));
    _mm512_store_pd(rows + 8 * (6 + odd), _mm512_shuffle_f64x2(a13, b13, _MM_SHUFFLE(3, 1, 3, 1)));
  }
#else
  for (std::size_t l = 0; l < kPackWidth; ++l)
    for (std::size_t k = 0; k < 8; ++k) rows[8 * l + k] = column[k][l];
#endif
}
#pragma GCC diagnostic pop

// Lane l holds bytes[l] as a double, for kPackWidth consecutive bytes (one
// conversion of the whole pack, not one per lane).
ROCKDEM_INLINE Pack bytes_to_pack(const std::uint8_t* bytes) {
  using Bytes = stdx::fixed_size_simd<std::uint8_t, kPackWidth>;
  return stdx::static_simd_cast<Pack>(Bytes(bytes, stdx::element_aligned));
}

// Lane l holds values[l] as a double, for kPackWidth consecutive unsigned
// 32-bit integers (exact: a double holds every one).
ROCKDEM_INLINE Pack uint32s_to_pack(const std::uint32_t* values) {
  using Words = stdx::fixed_size_simd<std::uint32_t, kPackWidth>;
  return stdx::static_simd_cast<Pack>(Words(values, stdx::element_aligned));
}

// where(mask, x) = v for plain doubles too, so templates read the same for
// both: x = cond ? v : x.
struct ScalarWhere {
  bool cond;
  double& target;
  void operator=(double v) const {
    if (cond) target = v;
  }
};
inline ScalarWhere where(bool cond, double& target) {
  return {cond, target};
}
// any_of(mask) for a plain bool too (a pack's is stdx::any_of).
inline bool any_of(bool cond) {
  return cond;
}

}  // namespace rockdem
