/*
 * hist_inline.h — the per-cell arithmetic of hist.h as static inline functions,
 * for libcov's own loops over many cells (internal to libcov).
 *
 * The exported cov_q16_to_miss and cov_hist_mean are these (hist.c), so the
 * values are the same doubles. In position-independent code the compiler does
 * not inline an exported function (it could be interposed), and a loop over a
 * tile would pay a call per level of every cell: the criteria's per-tile parts
 * spent a fifth of their time in such calls.
 */
#ifndef LIBCOV_HIST_INLINE_H
#define LIBCOV_HIST_INLINE_H

#include "libcov/hist.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

/* cov_q16_to_miss: exact ((q + 1) <= 2^16 and the division by 2^16 is exact). */
static inline double hist_q16_to_miss(cov_q16_t q) {
    return ((double)q + 1.0) / COV_Q16_SCALE;
}

/* cov_hist_mean: the lower Riemann sum, level by level in order. A level at
 * COV_Q16_ONE (M = 1 exactly) adds (w_i - w_{i-1}) * 0 = +0, which leaves the
 * sum (>= 0.5) as it is, bit for bit: no branch per level, whose outcome
 * changes within a cell and so was mispredicted about once per cell. */
static inline double hist_mean(const cov_levels_t *levels, const cov_q16_t *cell) {
    double sum = 0.5, prev = 0.5;
    for (int i = 0; i < levels->k; i++) {
        sum += (levels->w[i] - prev) * (1.0 - hist_q16_to_miss(cell[i]));
        prev = levels->w[i];
    }
    return sum;
}

/* ---- the fuse of the pass kernel --------------------------------------------
 * cov_q16_fuse on every level, (a b + a + b) >> 16 (hist.h: rounded up). The
 * plain C loop is the reference; the SSE2 one (every x86-64) does 8 levels per
 * step in 16-bit lanes, without widening: with hi:lo = a b (pmulhuw, pmullw),
 *     a b + a + b = hi 2^16 + lo + a + b,   lo + a + b = s2 + (c1 + c2) 2^16,
 * s1 = lo + a, s2 = s1 + b (mod 2^16) and c1, c2 their carries (s1 < a,
 * s2 < b), so the result is hi + c1 + c2, bit for bit the C value (the test
 * Hist.FuseSse2EqualsPlainC compares them on 2^26 pairs). */
static inline void hist_fuse_c(int k, cov_q16_t *cell, const cov_q16_t *look) {
    for (int i = 0; i < k; i++)
        cell[i] = cov_q16_fuse(cell[i], look[i]);
}

#if defined(__SSE2__)
static inline __m128i hist_fuse8_sse2(__m128i a, __m128i b) {
    const __m128i flip = _mm_set1_epi16((short)0x8000); /* unsigned compare via signed */
    const __m128i hi = _mm_mulhi_epu16(a, b), lo = _mm_mullo_epi16(a, b);
    const __m128i s1 = _mm_add_epi16(lo, a), s2 = _mm_add_epi16(s1, b);
    /* carry masks (-1 where set): x < y unsigned <=> (x ^ 8000h) < (y ^ 8000h) signed */
    const __m128i c1 = _mm_cmplt_epi16(_mm_xor_si128(s1, flip), _mm_xor_si128(a, flip));
    const __m128i c2 = _mm_cmplt_epi16(_mm_xor_si128(s2, flip), _mm_xor_si128(b, flip));
    return _mm_sub_epi16(_mm_sub_epi16(hi, c1), c2);
}

static inline void hist_fuse_sse2(int k, cov_q16_t *cell, const cov_q16_t *look) {
    int i = 0;
    for (; i + 8 <= k; i += 8) {
        const __m128i a = _mm_loadu_si128((const __m128i *)(const void *)(cell + i));
        const __m128i b = _mm_loadu_si128((const __m128i *)(const void *)(look + i));
        _mm_storeu_si128((__m128i *)(void *)(cell + i), hist_fuse8_sse2(a, b));
    }
    hist_fuse_c(k - i, cell + i, look + i);
}
#endif

/* The pass kernel's fuse: SSE2 where the target has it, else plain C. */
static inline void hist_fuse(int k, cov_q16_t *cell, const cov_q16_t *look) {
#if defined(__SSE2__)
    hist_fuse_sse2(k, cell, look);
#else
    hist_fuse_c(k, cell, look);
#endif
}

#endif /* LIBCOV_HIST_INLINE_H */
