// AVX-512 (F + BW) row primitives. Everything here is compiled for that
// target only (the pragma below) and uses plain pointers, nothing templated
// from the standard library.
#include <immintrin.h>

#include "bfar/cpu/row_ops.hpp"

#pragma GCC push_options
#pragma GCC target("avx512f,avx512bw,avx2,bmi2")
// GCC 12's AVX-512 headers trip -W(maybe-)uninitialized on their own
// _mm512_undefined_*() placeholders (GCC bug 105593).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

namespace bfar::cpu {
namespace {

// Inclusive scan of 32 uint16 lanes: log-step shifts across the register.
inline __m512i scan_u16(__m512i v) {
  const __m512i lane = _mm512_set_epi16(31, 30, 29, 28, 27, 26, 25, 24, 23, 22, 21, 20, 19, 18,
                                        17, 16, 15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0);
  for (int s = 1; s < 32; s *= 2) {
    const __mmask32 keep = ~((1u << s) - 1u);
    const __m512i shifted =
        _mm512_maskz_permutexvar_epi16(keep, _mm512_sub_epi16(lane, _mm512_set1_epi16(static_cast<short>(s))), v);
    v = _mm512_add_epi16(v, shifted);
  }
  return v;
}

void prefix_u16(const std::uint8_t* x, std::size_t n, std::uint16_t* p) {
  p[0] = 0;
  const __m512i last = _mm512_set1_epi16(31);
  __m512i carry = _mm512_setzero_si512();
  std::size_t i = 0;
  for (; i + 32 <= n; i += 32) {
    const __m512i v = _mm512_cvtepu8_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(x + i)));
    const __m512i s = _mm512_add_epi16(scan_u16(v), carry);
    _mm512_storeu_si512(p + i + 1, s);
    carry = _mm512_permutexvar_epi16(last, s);
  }
  for (; i < n; ++i) p[i + 1] = static_cast<std::uint16_t>(p[i] + x[i]);
}

// limit[x] for 32 lanes of x (as words): four 64-entry permutes, selected by bits 6 and 7.
struct Limit256 {
  __m512i t[8];
  explicit Limit256(const std::uint16_t* limit) {
    for (int k = 0; k < 8; ++k) t[k] = _mm512_loadu_si512(limit + 32 * k);
  }
  __m512i operator()(__m512i xw) const {
    const __m512i r0 = _mm512_permutex2var_epi16(t[0], xw, t[1]);
    const __m512i r1 = _mm512_permutex2var_epi16(t[2], xw, t[3]);
    const __m512i r2 = _mm512_permutex2var_epi16(t[4], xw, t[5]);
    const __m512i r3 = _mm512_permutex2var_epi16(t[6], xw, t[7]);
    const __mmask32 b6 = _mm512_test_epi16_mask(xw, _mm512_set1_epi16(64));
    const __mmask32 b7 = _mm512_test_epi16_mask(xw, _mm512_set1_epi16(128));
    return _mm512_mask_blend_epi16(b7, _mm512_mask_blend_epi16(b6, r0, r1),
                                   _mm512_mask_blend_epi16(b6, r2, r3));
  }
};

template <WindowStat Stat>
std::size_t limit_test(const std::uint8_t* x, const std::uint16_t* p, std::size_t lo,
                       std::size_t hi, int train, int guard, const LimitTest& test,
                       std::uint8_t* mask) {
  const Limit256 limit(test.limit);
  const std::size_t t = static_cast<std::size_t>(train), g = static_cast<std::size_t>(guard);
  const __m512i one = _mm512_set1_epi16(1);
  std::size_t i = lo;
  for (; i + 32 <= hi; i += 32) {
    const __m512i left = _mm512_sub_epi16(_mm512_loadu_si512(p + i - g), _mm512_loadu_si512(p + i - g - t));
    const __m512i right = _mm512_sub_epi16(_mm512_loadu_si512(p + i + g + t + 1), _mm512_loadu_si512(p + i + g + 1));
    __m512i u;
    if constexpr (Stat == WindowStat::sum) u = _mm512_add_epi16(left, right);
    else if constexpr (Stat == WindowStat::max_side) u = _mm512_max_epu16(left, right);
    else u = _mm512_min_epu16(left, right);
    const __m512i xw = _mm512_cvtepu8_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(x + i)));
    const __mmask32 hit = _mm512_cmplt_epu16_mask(u, limit(xw));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(mask + i),
                        _mm512_cvtepi16_epi8(_mm512_maskz_mov_epi16(hit, one)));
  }
  return i;
}

std::size_t limit_test_u16(const std::uint8_t* x, const std::uint16_t* p, std::size_t lo,
                           std::size_t hi, int train, int guard, WindowStat stat,
                           const LimitTest& test, std::uint8_t* mask) {
  switch (stat) {
    case WindowStat::max_side:
      return limit_test<WindowStat::max_side>(x, p, lo, hi, train, guard, test, mask);
    case WindowStat::min_side:
      return limit_test<WindowStat::min_side>(x, p, lo, hi, train, guard, test, mask);
    case WindowStat::sum: break;
  }
  return limit_test<WindowStat::sum>(x, p, lo, hi, train, guard, test, mask);
}

// q[x] for 64 byte lanes: sixteen in-lane 16-entry shuffles, one per high nibble.
struct Q256 {
  __m512i t[16];
  explicit Q256(const std::uint8_t* q) {
    for (int h = 0; h < 16; ++h)
      t[h] = _mm512_broadcast_i32x4(_mm_loadu_si128(reinterpret_cast<const __m128i*>(q + 16 * h)));
  }
  __m512i operator()(__m512i x) const {
    const __m512i nibble = _mm512_set1_epi8(0x0F);
    const __m512i low = _mm512_and_si512(x, nibble);
    const __m512i high = _mm512_and_si512(_mm512_srli_epi16(x, 4), nibble);
    __m512i r = _mm512_setzero_si512();
    for (int h = 0; h < 16; ++h)
      r = _mm512_mask_mov_epi8(r, _mm512_cmpeq_epi8_mask(high, _mm512_set1_epi8(static_cast<char>(h))),
                               _mm512_shuffle_epi8(t[h], low));
    return r;
  }
};

std::size_t rank_test_u8(const std::uint8_t* x, std::size_t lo, std::size_t hi, int train,
                         int guard, int rank, const std::uint8_t* q, int never_max,
                         std::uint8_t* mask) {
  const Q256 lookup(q);
  const std::size_t t = static_cast<std::size_t>(train), g = static_cast<std::size_t>(guard);
  const __m512i one = _mm512_set1_epi8(1);
  const __m512i need = _mm512_set1_epi8(static_cast<char>(rank));
  const __m512i floor = _mm512_set1_epi8(static_cast<char>(never_max < 0 ? 0 : never_max));
  std::size_t i = lo;
  for (; i + 64 <= hi; i += 64) {
    const __m512i cut = _mm512_loadu_si512(x + i);
    const __m512i level = lookup(cut);
    __m512i count = _mm512_setzero_si512();
    for (std::size_t j = i - g - t; j < i - g; ++j)
      count = _mm512_mask_add_epi8(count, _mm512_cmple_epu8_mask(_mm512_loadu_si512(x + j), level), count, one);
    for (std::size_t j = i + g + 1; j <= i + g + t; ++j)
      count = _mm512_mask_add_epi8(count, _mm512_cmple_epu8_mask(_mm512_loadu_si512(x + j), level), count, one);
    __mmask64 hit = _mm512_cmpge_epu8_mask(count, need);
    if (never_max >= 0) hit &= _mm512_cmpgt_epu8_mask(cut, floor);
    _mm512_storeu_si512(mask + i, _mm512_maskz_mov_epi8(hit, one));
  }
  return i;
}

template <WindowStat Stat>
std::size_t direct_test(const double* v, std::size_t lo, std::size_t hi, int train, int guard,
                        double inv_cells, double a, double b, std::uint8_t* mask) {
  const std::size_t t = static_cast<std::size_t>(train), g = static_cast<std::size_t>(guard);
  const __m512d inv = _mm512_set1_pd(inv_cells), va = _mm512_set1_pd(a), vb = _mm512_set1_pd(b);
  const __m512i one = _mm512_set1_epi64(1);
  std::size_t i = lo;
  for (; i + 8 <= hi; i += 8) {
    __m512d left = _mm512_setzero_pd();
    __m512d right = _mm512_setzero_pd();
    for (std::size_t j = i - g - t; j < i - g; ++j) left = _mm512_add_pd(left, _mm512_loadu_pd(v + j));
    // CA keeps one accumulator running through both sides, as the reference does.
    if constexpr (Stat == WindowStat::sum) right = left;
    for (std::size_t j = i + g + 1; j <= i + g + t; ++j)
      right = _mm512_add_pd(right, _mm512_loadu_pd(v + j));
    __m512d z;
    if constexpr (Stat == WindowStat::sum) z = _mm512_mul_pd(right, inv);
    else if constexpr (Stat == WindowStat::max_side)
      z = _mm512_max_pd(_mm512_mul_pd(left, inv), _mm512_mul_pd(right, inv));
    else z = _mm512_min_pd(_mm512_mul_pd(left, inv), _mm512_mul_pd(right, inv));
    const __m512d threshold = _mm512_add_pd(_mm512_mul_pd(va, z), vb);
    const __mmask8 hit = _mm512_cmp_pd_mask(_mm512_loadu_pd(v + i), threshold, _CMP_GT_OQ);
    _mm_storel_epi64(reinterpret_cast<__m128i*>(mask + i),
                     _mm512_cvtepi64_epi8(_mm512_maskz_mov_epi64(hit, one)));
  }
  return i;
}

std::size_t direct_test_f64(const double* v, std::size_t lo, std::size_t hi, int train, int guard,
                            WindowStat stat, double inv_cells, double a, double b,
                            std::uint8_t* mask) {
  switch (stat) {
    case WindowStat::max_side:
      return direct_test<WindowStat::max_side>(v, lo, hi, train, guard, inv_cells, a, b, mask);
    case WindowStat::min_side:
      return direct_test<WindowStat::min_side>(v, lo, hi, train, guard, inv_cells, a, b, mask);
    case WindowStat::sum: break;
  }
  return direct_test<WindowStat::sum>(v, lo, hi, train, guard, inv_cells, a, b, mask);
}

}  // namespace

const RowOps& avx512_row_ops() {
  static const RowOps ops{prefix_u16, limit_test_u16, rank_test_u8, direct_test_f64};
  return ops;
}

}  // namespace bfar::cpu

#pragma GCC diagnostic pop
#pragma GCC pop_options
