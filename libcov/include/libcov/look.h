/*
 * look.h — one sonar look at a cell from an uncertain pose (eqs. 10-12, 19-21).
 *
 * The cell's signed cross-track offset is Y ~ N(mu, sigma^2) (frames.h gives
 * mu and sigma from the pose mean and 2x2 covariance). The look's coverage is
 * P(Y), P the lateral range curve, so for each level
 *     M_k(look) = P(P(Y) < w_k) = 1 - P(Y in S_k),   S_k = {y : P(y) >= w_k},
 * and S_k is a union of intervals [a_j, b_j] that depends only on the curve:
 *     P(Y in S_k) = sum_j  Phi((b_j - mu)/sigma) - Phi((a_j - mu)/sigma).
 * A look model precomputes the S_k of one curve for one level set.
 *
 * sigma = 0 is a certain pose: M_k = 0 if P(mu) >= w_k else 1.
 *
 * A look model is immutable after creation and may be shared between threads.
 */
#ifndef LIBCOV_LOOK_H
#define LIBCOV_LOOK_H

#include <stddef.h>

#include "libcov/curve.h"
#include "libcov/hist.h"
#include "libcov/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Below this standard deviation (metres) a pose is treated as certain. */
#define COV_SIGMA_CERTAIN_M 1e-9
/* Looks are computed for |mu| <= reach + COV_LOOK_TAIL_SIGMAS * sigma; beyond,
 * the look is dropped (treated as M = 1: never more coverage than exact). */
#define COV_LOOK_TAIL_SIGMAS 6.0

typedef struct cov_lookmodel cov_lookmodel_t;

/* Build the look model of a curve for a level set. The curve is copied (the
 * caller keeps ownership of its curve). COV_OK, COV_EINVAL, COV_ENOMEM. */
cov_status_t cov_lookmodel_create(const cov_curve_t *curve, const cov_levels_t *levels,
                                  cov_lookmodel_t **out);
/* The same model without look tables (below): the pass kernel then uses
 * cov_look_miss_q16 at every look, the tightest bound and ~10x slower. For
 * tests that check the pass geometry and for references. Same contract. */
cov_status_t cov_lookmodel_create_untabled(const cov_curve_t *curve, const cov_levels_t *levels,
                                           cov_lookmodel_t **out);
void cov_lookmodel_destroy(cov_lookmodel_t *lm); /* NULL is a no-op */

const cov_levels_t *cov_lookmodel_levels(const cov_lookmodel_t *lm);
const cov_curve_t *cov_lookmodel_curve(const cov_lookmodel_t *lm);
/* Cross-track distance beyond which a look can change nothing, for a given
 * sigma (m): reach + COV_LOOK_TAIL_SIGMAS * sigma. */
double cov_lookmodel_extent_m(const cov_lookmodel_t *lm, double sigma_m);

/* Exact (double) miss probabilities of one look, miss[k] for every level.
 * mu_m finite, sigma_m finite and >= 0, else COV_EINVAL (miss untouched). */
cov_status_t cov_look_miss_exact(const cov_lookmodel_t *lm, double mu_m, double sigma_m,
                                 double *miss);

/* Fixed-point miss probabilities of one look, each rounded up (conservative):
 * cov_q16_to_miss(out[k]) >= the exact value. Same contract as above.
 *
 * It does not call erfc: Phi comes from the model's table (fast normal CDF
 * below) with a proven error bound eps = COV_LOOK_FASTCDF_EPS, and every
 * interval's probability is taken at its lower bound,
 *     hit_lo = max(0, Phi~(zb) - Phi~(za) - 2 eps) <= Phi(zb) - Phi(za),
 *     M_hi   = 1 - sum_j hit_lo  >=  M_exact,
 * then out[k] = cov_q16_from_miss(running max of M_hi over levels <= k).
 * Loss: to_miss(out[k]) - M_exact_k <= 2^-16 + 4 n eps + 1e-13 (n the largest
 * interval count of the levels <= k); out[k] equals the q16 of the exact miss
 * unless M is within that slack of a q16 step. Shortcuts, all exact in q16:
 * sigma < COV_SIGMA_CERTAIN_M as cov_look_miss_exact (0 / ONE); a level whose
 * superlevel hull is more than 4.5 sigma from mu has P(Y in S_k) <=
 * Phi(-4.5) = 3.4e-6 < 2^-16, so it and every level above (nested sets) is
 * COV_Q16_ONE; an empty superlevel set gives COV_Q16_ONE. */
cov_status_t cov_look_miss_q16(const cov_lookmodel_t *lm, double mu_m, double sigma_m,
                               cov_q16_t *out);

/* ---- conservative look tables (the pass kernel) ------------------------------
 * cov_look_miss_q16 evaluates about 32 normal CDFs per look. The pass kernel
 * instead reads a table of K q16 values per (mu, sigma) bin, each an UPPER
 * bound of M_k over the whole bin, so a cell-look is a table read plus K fused
 * multiplies. Bins: mu in [i dmu, (i + 1) dmu], sigma in [j ds, (j + 1) ds],
 * dmu = 1/COV_LOOK_TABLE_MU_BINS_PER_M, ds = 1/COV_LOOK_TABLE_SIGMA_BINS_PER_M
 * (powers of 2, so that mu / dmu and the bin edges are exact in double and
 * the bin found for a (mu, sigma) contains it exactly). Rows cover sigma in
 * [COV_LOOK_TABLE_SIGMA_MIN_M, COV_LOOK_TABLE_SIGMA_MAX_M); a sigma outside
 * falls back to cov_look_miss_q16. A row covers the mu within FAR_SIGMAS =
 * 4.5 of its sigmas of the hull H = [h_lo, h_hi] of the lowest level's set
 * (which contains every level's set: they are nested); outside it every
 * level is COV_Q16_ONE, exactly as cov_look_miss_q16 gives: P(Y in S_k) <=
 * P(Y in H) <= Phi(-4.5) = 3.4e-6 < 2^-16.
 *
 * Proof that a bin's entry is >= M_k(mu, sigma) at every point of its bin
 * B = [m0, m1] x [s0, s1] (s0 >= COV_LOOK_TABLE_SIGMA_MIN_M > 0):
 *  (1) M_k is NOT monotone in sigma, but each CDF term is monotone in each
 *      variable on B. For an interval [a, b] of S_k,
 *          P(Y in [a, b]) = Phi((b - mu)/sigma) - Phi((a - mu)/sigma),
 *      Phi is increasing, so P(Y in [a, b]) >= Phi(zb*) - Phi(za*) with
 *          zb* = min_B (b - mu)/sigma,   za* = max_B (a - mu)/sigma.
 *  (2) The extremes are at corners: (b - mu)/sigma decreases in mu, so its
 *      minimum has mu = m1; then (b - m1)/sigma decreases in sigma when
 *      b - m1 >= 0 (minimum at s1) and increases when b - m1 < 0 (at s0):
 *          zb* = (b - m1) / (b >= m1 ? s1 : s0),
 *      and likewise za* = (a - m0) / (a >= m0 ? s0 : s1).
 *  (3) With the fast CDF (error <= eps = COV_LOOK_FASTCDF_EPS, below, whose
 *      rounding allowance covers the two roundings of each z*):
 *          hit_lo = sum_j max(0, Phi~(zb*_j) - Phi~(za*_j) - 2 eps)
 *                <= sum_j P(Y in [a_j, b_j]) = P(Y in S_k)   on all of B
 *      (the intervals of S_k are disjoint; a term dropped, e.g. one wholly
 *      beyond 8.5 sigma, only lowers hit_lo, which stays a lower bound).
 *      So M_hi,k = 1 - hit_lo >= M_k on all of B.
 *  (4) M_k is non-decreasing in k (nested sets), so the running maximum
 *      max_{i <= k} M_hi,i >= max_{i <= k} M_i = M_k; q16 rounds it up
 *      (cov_q16_from_miss), so to_miss(entry_k) >= M_k on all of B, and the
 *      entries are non-decreasing in k (entry_0 = ONE means "all ONE").
 * The bound loses about phi(z) dmu / sigma per CDF term in mu and
 * phi(z) |z| ds / sigma in sigma; integrated across a swath that is about
 * (dmu / 2 + 0.4 ds) of E[W] per pass (docs/benchmarks.md gives the mission
 * cost). Rows are built on first use, once, and published atomically: a
 * shared model stays thread-safe; a row that cannot be allocated falls back
 * to cov_look_miss_q16 (never less conservative). */
#define COV_LOOK_TABLE_MU_BINS_PER_M 16    /* dmu = 1/16 m */
#define COV_LOOK_TABLE_SIGMA_BINS_PER_M 16 /* ds = 1/16 m */
#define COV_LOOK_TABLE_SIGMA_MIN_BIN 4     /* rows from sigma = 4 ds = 0.25 m */
#define COV_LOOK_TABLE_SIGMA_END_BIN 512   /*   up to (not including) 512 ds = 32 m */
#define COV_LOOK_TABLE_SIGMA_MIN_M                                                                 \
    ((double)COV_LOOK_TABLE_SIGMA_MIN_BIN / COV_LOOK_TABLE_SIGMA_BINS_PER_M)
#define COV_LOOK_TABLE_SIGMA_MAX_M                                                                 \
    ((double)COV_LOOK_TABLE_SIGMA_END_BIN / COV_LOOK_TABLE_SIGMA_BINS_PER_M)

/* Table-read look, same contract as cov_look_miss_q16 (out[k] >= the exact
 * miss, non-decreasing in k): the bound of the (mu, sigma) bin above, or
 * cov_look_miss_q16 itself when sigma is outside the table's rows, the row
 * cannot be allocated or the model is untabled. Thread-safe on a shared model. */
cov_status_t cov_look_miss_q16_table(const cov_lookmodel_t *lm, double mu_m, double sigma_m,
                                     cov_q16_t *out);

/* The table entry of (mu, sigma): K values, read-only, owned by the model.
 * NULL when sigma is outside the table's rows, a row cannot be allocated or
 * the model is untabled (use cov_look_miss_q16 then). mu, sigma must be finite (unchecked: the
 * pass kernel's inner loop). */
const cov_q16_t *cov_look_table_entry(const cov_lookmodel_t *lm, double mu_m, double sigma_m);

/* ---- fast normal CDF (tabulated; used by cov_look_miss_q16 only) -------------
 * Table, per look model (built by cov_lookmodel_create, no globals): cubic
 * Hermite interpolation of Phi on [-8.5, 8.5] with step h = 1/128 (2176
 * pieces, 70 KB; node values Phi(z_i) from erfc, node slopes phi(z_i));
 * outside, z is clamped to +-8.5.
 *
 * Proof of |Phi~(z) - Phi(z)| <= eps for every z:
 *  (1) interpolation: for f in C^4 the cubic Hermite interpolant on [z0, z0+h]
 *      satisfies f - H = f''''(xi)/4! (z - z0)^2 (z - z0 - h)^2, and
 *      max (z - z0)^2 (z - z0 - h)^2 = (h/2)^4, so |f - H| <= h^4/384 max|f''''|.
 *      Here f'''' = phi''' = (3z - z^3) phi(z), whose maximum modulus is at
 *      z^2 = 3 - sqrt(6) (roots of phi'''' = (z^4 - 6z^2 + 3) phi): 0.55059.
 *      h = 2^-7: h^4/384 * 0.5506 = 5.342e-12.
 *  (2) clamping: for |z| > 8.5 the error is at most Phi(-8.5) = 9.5e-18.
 *  (3) rounding: node values (glibc erfc, <= 5 ulp documented; 8 ulp allowed)
 *      perturb H by <= 9e-16 (h00 + h01 = 1, both >= 0 on [0, 1]); Horner with
 *      t in [0, 1], |c1| <= h/sqrt(2 pi), |c2|, |c3| < 1e-4: <= 3e-16; the
 *      index/t split s = 128 z + 1088 (z * 128 exact, one rounding of s <=
 *      2^-42, t = s - floor(s) exact) moves z by <= 1.8e-15, i.e. Phi by
 *      <= 7e-16; z = (a - mu) / sigma computed as (a - mu) * (1/sigma)
 *      (relative error <= 4 ulp, |z| <= 8.5) moves Phi by <= 1.5e-15.
 *      Total rounding < 4e-15; the sum of the <= 64 hit_lo terms and 1 - sum
 *      add <= 8e-15 per level. All of it, and the rounding error of the erfc
 *      reference itself (so that the q16 path is also >= cov_look_miss_exact
 *      as computed), is covered by an allowance of 1e-13 per evaluation.
 *  eps = 5.342e-12 + 1e-13 < 5.5e-12 = COV_LOOK_FASTCDF_EPS. */
#define COV_LOOK_FASTCDF_EPS 5.5e-12

/* The table's Phi~(z) (for tests): |Phi~(z) - Phi(z)| <= COV_LOOK_FASTCDF_EPS.
 * NAN if lm is NULL or z is NaN. */
double cov_lookmodel_phi_fast(const cov_lookmodel_t *lm, double z);

/* Exact P(P(Y) < w) for any w (not only a level), Y ~ N(mu, sigma^2), straight
 * from the curve. Returns NAN on a bad argument. Used by the references. */
double cov_look_miss_at(const cov_curve_t *curve, double w, double mu_m, double sigma_m);

/* Standard normal CDF, accurate in both tails (erfc-based). */
double cov_normal_cdf(double z);

#ifdef __cplusplus
}
#endif
#endif /* LIBCOV_LOOK_H */
