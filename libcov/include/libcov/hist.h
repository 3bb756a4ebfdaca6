/*
 * hist.h — the per-cell coverage histogram: K levels of miss probability in
 * 16-bit fixed point.
 *
 * A cell's coverage W is a random variable in [0.5, 1] (0.5 = not looked at,
 * 1 = certain classification). libcov stores, for K fixed levels
 *     0.5 < w_1 < w_2 < ... < w_K = 1,
 * the miss probabilities  M_k = P(W < w_k),  non-decreasing in k.
 *
 * Storage format (cov_q16_t), one uint16 per level:
 *
 *      15                              0
 *     +--------------------------------+
 *     |            q (uint16)          |     M = (q + 1) / 65536
 *     +--------------------------------+
 *
 *     q = 65535  ->  M = 1          (COV_Q16_ONE: nothing seen; a new map)
 *     q = 0      ->  M = 2^-16      (the smallest miss probability stored)
 *
 * The "+1" keeps M = 1 exactly representable in 16 bits and makes fusion a
 * multiply and a shift. M can never be stored below 2^-16, so no cell ever
 * claims P(W >= w) above 1 - 2^-16: that floor errs toward less coverage.
 *
 * A cell is K consecutive cov_q16_t, level 1 first ("cell-major"):
 *
 *     cell i:  [ q(w_1) | q(w_2) | ... | q(w_K) ]   2K bytes
 *
 * Rounding rule: every conversion and every product rounds q UP (toward a
 * larger miss probability = less coverage). Conversions go only through
 * cov_q16_from_miss() and cov_q16_to_miss().
 *
 * Mean coverage is the lower Riemann sum over the levels (w_0 = 0.5):
 *     E[W] >= 0.5 + sum_k (w_k - w_{k-1}) (1 - M_k)
 * because P(W >= w) >= P(W >= w_k) = 1 - M_k for w in (w_{k-1}, w_k].
 */
#ifndef LIBCOV_HIST_H
#define LIBCOV_HIST_H

#include <stddef.h>
#include <stdint.h>

#include "libcov/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef uint16_t cov_q16_t;

#define COV_Q16_BITS 16
#define COV_Q16_ONE ((cov_q16_t)0xFFFFu) /* raw value of M = 1 */
#define COV_Q16_SCALE 65536.0            /* M = (q + 1) / COV_Q16_SCALE */

#define COV_K_MIN 2
#define COV_K_MAX 32
#define COV_K_DEFAULT 16

/* A level set: k levels, w[0] < ... < w[k-1] = 1, all in (0.5, 1]. Plain data. */
typedef struct cov_levels {
    int k;
    double w[COV_K_MAX];
} cov_levels_t;

/* Validate and copy an explicit level set (strictly increasing, in (0.5, 1],
 * last exactly 1, COV_K_MIN <= k <= COV_K_MAX). COV_OK or COV_EINVAL. */
cov_status_t cov_levels_make(int k, const double *w, cov_levels_t *out);

/* The default level placement for k levels. Discretisation loss of the lower
 * Riemann sum is at most the width of the bin holding the cell's coverage, so
 * levels are dense where coverage matters: geometrically spaced in 1 - w
 * (halving toward 1 with ratio chosen so that w_{k-1} = 1 - 1e-4), with the
 * values in must[0..n_must) (mission thresholds such as w_thresh and w_avg,
 * and curve plateau confidences) placed exactly by moving the nearest free
 * level onto each. must may be NULL when n_must is 0; values outside (0.5, 1)
 * are ignored. COV_OK or COV_EINVAL (k out of range, NULL out). */
cov_status_t cov_levels_default(int k, const double *must, size_t n_must, cov_levels_t *out);

/* Index of the smallest level >= w, or -1 if w > 1. For w <= w_1 returns 0. */
int cov_levels_index_at_or_above(const cov_levels_t *levels, double w);

/* Fixed-point conversions. from_miss rounds UP: to_miss(from_miss(m)) >= m for
 * every m in [0, 1]; non-finite or out-of-range m gives COV_Q16_ONE (M = 1, the
 * conservative value). Cannot fail. */
cov_q16_t cov_q16_from_miss(double m);
double cov_q16_to_miss(cov_q16_t q);

/* Product of two miss probabilities, rounded up:
 *   to_miss(fuse(a, b)) >= to_miss(a) * to_miss(b), exact to within 2^-16.
 * This is max-fusion (eq. 13-14): P(max(W1, W2) < w) = P(W1 < w) P(W2 < w)
 * for independent looks. Cannot fail. */
static inline cov_q16_t cov_q16_fuse(cov_q16_t a, cov_q16_t b) {
    /* (a+1)(b+1) - 1 = ab + a + b <= 2^32 - 1; ceil((ab+a+b+1)/2^16) - 1 = (ab+a+b) >> 16 */
    uint32_t t = (uint32_t)a * (uint32_t)b + (uint32_t)a + (uint32_t)b;
    return (cov_q16_t)(t >> 16);
}

/* Fuse a look histogram into a cell, level by level. Cannot fail. */
void cov_hist_fuse(int k, cov_q16_t *cell, const cov_q16_t *look);

/* Set a cell to "nothing seen" (M_k = 1 for every level). */
void cov_hist_clear(int k, cov_q16_t *cell);

/* Lower bound of E[W] (the lower Riemann sum above), in [0.5, 1]. */
double cov_hist_mean(const cov_levels_t *levels, const cov_q16_t *cell);

/* Lower bound of P(W >= w): 1 - M_j at the smallest level w_j >= w; 1 for
 * w <= 0.5; 0 for w > 1. */
double cov_hist_p_ge(const cov_levels_t *levels, const cov_q16_t *cell, double w);

/* The same two functions on a double-precision histogram (miss[k] = M_k). */
double cov_histd_mean(const cov_levels_t *levels, const double *miss);
double cov_histd_p_ge(const cov_levels_t *levels, const double *miss, double w);

/* The largest float not above v: images and rasters store the lower bounds above
 * in single precision, and rounding to nearest could raise them. */
float cov_float_at_or_below(double v);

#ifdef __cplusplus
}
#endif
#endif /* LIBCOV_HIST_H */
