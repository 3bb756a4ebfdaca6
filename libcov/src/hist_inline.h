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

#endif /* LIBCOV_HIST_INLINE_H */
