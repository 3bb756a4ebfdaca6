/*
 * look.c — single-look miss probabilities from precomputed superlevel sets.
 */
#include "libcov/look.h"

#include "look_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

double cov_normal_cdf(double z) {
    return 0.5 * erfc(-z * COV_SQRT1_2);
}

static void fastcdf_build(cov_lookmodel_t *lm) {
    const double h = 1.0 / FC_INV_H;
    double p0 = cov_normal_cdf(-FC_ZMAX);
    double d0 = h * COV_INV_SQRT2PI * exp(-0.5 * FC_ZMAX * FC_ZMAX);
    for (int i = 0; i < FC_N; i++) {
        const double z1 = -FC_ZMAX + (double)(i + 1) * h; /* exact: h is a power of 2 */
        const double p1 = cov_normal_cdf(z1);
        const double d1 = h * COV_INV_SQRT2PI * exp(-0.5 * z1 * z1);
        /* H(t) = p0 h00 + d0 h10 + p1 h01 + d1 h11, expanded in powers of t */
        lm->fc[i][0] = p0;
        lm->fc[i][1] = d0;
        lm->fc[i][2] = 3.0 * (p1 - p0) - 2.0 * d0 - d1;
        lm->fc[i][3] = 2.0 * (p0 - p1) + d0 + d1;
        p0 = p1;
        d0 = d1;
    }
}

double cov_lookmodel_phi_fast(const cov_lookmodel_t *lm, double z) {
    if (!lm || isnan(z))
        return NAN;
    return fast_phi(lm, z);
}

/* P(Y in [a, b]) for Y ~ N(mu, sigma^2), sigma > 0. Uses the tail that keeps
 * precision: both ends above the mean -> upper tails. */
static double interval_prob(double a, double b, double mu, double sigma) {
    double za = (a - mu) / sigma, zb = (b - mu) / sigma;
    double p;
    if (za > 0.0)
        p = 0.5 * (erfc(za * COV_SQRT1_2) - erfc(zb * COV_SQRT1_2));
    else if (zb < 0.0)
        p = 0.5 * (erfc(-zb * COV_SQRT1_2) - erfc(-za * COV_SQRT1_2));
    else
        p = 1.0 - 0.5 * (erfc(-za * COV_SQRT1_2) + erfc(zb * COV_SQRT1_2));
    return p < 0.0 ? 0.0 : p;
}

cov_status_t cov_lookmodel_create(const cov_curve_t *curve, const cov_levels_t *levels,
                                  cov_lookmodel_t **out) {
    cov_status_t st = cov_lookmodel_create_untabled(curve, levels, out);
    if (st == COV_OK)
        (*out)->tabled = 1;
    return st;
}

cov_status_t cov_lookmodel_create_untabled(const cov_curve_t *curve, const cov_levels_t *levels,
                                           cov_lookmodel_t **out) {
    if (!curve || !levels || !out)
        return COV_EINVAL;
    cov_levels_t check;
    if (cov_levels_make(levels->k, levels->w, &check) != COV_OK)
        return COV_EINVAL;
    cov_lookmodel_t *lm = calloc(1, sizeof *lm);
    if (!lm)
        return COV_ENOMEM;
    cov_status_t st = cov_curve_clone(curve, &lm->curve);
    if (st != COV_OK) {
        free(lm);
        return st;
    }
    lm->levels = check;
    lm->reach_m = cov_curve_reach_m(curve);
    for (int k = 0; k < check.k; k++) {
        size_t n = cov_curve_superlevel(curve, check.w[k], lm->lo[k], lm->hi[k], MAX_IV);
        if (n > MAX_IV) {
            /* A curve this ragged cannot be represented: refuse rather than drop
             * intervals silently. */
            cov_lookmodel_destroy(lm);
            return COV_EINVAL;
        }
        lm->n_iv[k] = (int)n;
        lm->hull_lo[k] = n ? lm->lo[k][0] : 0.0;
        lm->hull_hi[k] = n ? lm->hi[k][0] : 0.0;
        for (size_t j = 1; j < n; j++) {
            if (lm->lo[k][j] < lm->hull_lo[k])
                lm->hull_lo[k] = lm->lo[k][j];
            if (lm->hi[k][j] > lm->hull_hi[k])
                lm->hull_hi[k] = lm->hi[k][j];
        }
    }
    /* Levels are increasing, so superlevel sets are nested: once one is empty,
     * all above are (k_active is only a shortcut: a level past it gets M = 1,
     * the conservative value, even if that ever failed numerically). */
    lm->k_active = 0;
    while (lm->k_active < check.k && lm->n_iv[lm->k_active] > 0)
        lm->k_active++;
    fastcdf_build(lm);
    for (int k = 0; k < COV_K_MAX; k++)
        lm->ones[k] = COV_Q16_ONE;
    for (int r = 0; r < LT_ROWS; r++)
        atomic_init(&lm->rows[r], NULL);
    *out = lm;
    return COV_OK;
}

void cov_lookmodel_destroy(cov_lookmodel_t *lm) {
    if (!lm)
        return;
    cov_look_table_free(lm);
    cov_curve_destroy(lm->curve);
    free(lm);
}

const cov_levels_t *cov_lookmodel_levels(const cov_lookmodel_t *lm) {
    return &lm->levels;
}
const cov_curve_t *cov_lookmodel_curve(const cov_lookmodel_t *lm) {
    return lm->curve;
}

double cov_lookmodel_extent_m(const cov_lookmodel_t *lm, double sigma_m) {
    return lm->reach_m + COV_LOOK_TAIL_SIGMAS * sigma_m;
}

static int bad_args(double mu, double sigma) {
    return !isfinite(mu) || !isfinite(sigma) || sigma < 0.0;
}

cov_status_t cov_look_miss_exact(const cov_lookmodel_t *lm, double mu_m, double sigma_m,
                                 double *miss) {
    if (!lm || !miss || bad_args(mu_m, sigma_m))
        return COV_EINVAL;
    const int K = lm->levels.k;
    if (sigma_m < COV_SIGMA_CERTAIN_M) {
        double w = cov_curve_eval(lm->curve, mu_m);
        for (int k = 0; k < K; k++)
            miss[k] = w >= lm->levels.w[k] ? 0.0 : 1.0;
        return COV_OK;
    }
    for (int k = 0; k < K; k++) {
        double hit = 0.0;
        for (int j = 0; j < lm->n_iv[k]; j++)
            hit += interval_prob(lm->lo[k][j], lm->hi[k][j], mu_m, sigma_m);
        double m = 1.0 - hit;
        miss[k] = m < 0.0 ? 0.0 : (m > 1.0 ? 1.0 : m);
    }
    /* M_k is a CDF in w: non-decreasing in k. Enforce against rounding by
     * taking the running maximum (raising M is the conservative direction). */
    for (int k = 1; k < K; k++)
        if (miss[k] < miss[k - 1])
            miss[k] = miss[k - 1];
    return COV_OK;
}

cov_status_t cov_look_miss_q16(const cov_lookmodel_t *lm, double mu_m, double sigma_m,
                               cov_q16_t *out) {
    if (!lm || !out || bad_args(mu_m, sigma_m))
        return COV_EINVAL;
    const int K = lm->levels.k;
    if (sigma_m < COV_SIGMA_CERTAIN_M) { /* certain pose: exact 0 / 1, as cov_look_miss_exact */
        const double w = cov_curve_eval(lm->curve, mu_m);
        for (int k = 0; k < K; k++)
            out[k] = w >= lm->levels.w[k] ? 0 : COV_Q16_ONE;
        return COV_OK;
    }
    /* Conservative fast path (look.h: COV_LOOK_FASTCDF_EPS). For every level
     *   hit_lo = sum_j max(0, Phi~(zb_j) - Phi~(za_j) - 2 eps) <= P(Y in S_k)
     * so M_hi = 1 - hit_lo >= the exact miss, then rounded up to q16. */
    const double inv_s = 1.0 / sigma_m;
    const double far = FAR_SIGMAS * sigma_m;
    double run = 0.0; /* running maximum of M over the levels so far */
    int k = 0;
    for (; k < lm->k_active; k++) {
        /* Far from the level's hull: P(Y in S_k) <= Phi(-4.5) < 2^-16, i.e.
         * M_k > 1 - 2^-16 rounds to COV_Q16_ONE (the exact path too); the sets
         * above are nested inside, so all remaining levels are ONE as well. */
        if (mu_m - lm->hull_hi[k] > far || lm->hull_lo[k] - mu_m > far)
            break;
        const double *lo = lm->lo[k], *hi = lm->hi[k];
        double hit = 0.0;
        for (int j = 0; j < lm->n_iv[k]; j++) {
            /* An interval wholly beyond +-8.5 sigma has both ends clamped to the
             * same node, so d = -2 eps < 0: it adds nothing; skip it unevaluated. */
            const double za = (lo[j] - mu_m) * inv_s;
            if (za >= FC_ZMAX)
                continue;
            const double zb = (hi[j] - mu_m) * inv_s;
            if (zb <= -FC_ZMAX)
                continue;
            hit += hit_lo(lm, za, zb);
        }
        out[k] = level_q16(hit, &run);
        /* q16 is monotone in M and M is a running maximum: once ONE, always ONE */
        if (out[k] == COV_Q16_ONE) {
            k++;
            break;
        }
    }
    for (; k < K; k++)
        out[k] = COV_Q16_ONE;
    return COV_OK;
}

double cov_look_miss_at(const cov_curve_t *curve, double w, double mu_m, double sigma_m) {
    if (!curve || !isfinite(w) || bad_args(mu_m, sigma_m))
        return NAN;
    if (w <= 0.5)
        return 0.0;
    if (w > 1.0)
        return 1.0;
    if (sigma_m < COV_SIGMA_CERTAIN_M)
        return cov_curve_eval(curve, mu_m) >= w ? 0.0 : 1.0;
    double lo[COV_CURVE_MAX_POINTS], hi[COV_CURVE_MAX_POINTS];
    size_t n = cov_curve_superlevel(curve, w, lo, hi, COV_CURVE_MAX_POINTS);
    double hit = 0.0;
    for (size_t j = 0; j < n && j < COV_CURVE_MAX_POINTS; j++)
        hit += interval_prob(lo[j], hi[j], mu_m, sigma_m);
    double m = 1.0 - hit;
    return m < 0.0 ? 0.0 : (m > 1.0 ? 1.0 : m);
}
