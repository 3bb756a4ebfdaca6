/*
 * look.c — single-look miss probabilities from precomputed superlevel sets.
 */
#include "libcov/look.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAX_IV 64 /* intervals per level kept in a look model */
#define COV_SQRT1_2 0.70710678118654752440 /* 1/sqrt(2) */

struct cov_lookmodel {
    cov_levels_t levels;
    cov_curve_t *curve;
    double reach_m;
    int n_iv[COV_K_MAX];
    double lo[COV_K_MAX][MAX_IV];
    double hi[COV_K_MAX][MAX_IV];
};

double cov_normal_cdf(double z) { return 0.5 * erfc(-z * COV_SQRT1_2); }

/* P(Y in [a, b]) for Y ~ N(mu, sigma^2), sigma > 0. Uses the tail that keeps
 * precision: both ends above the mean -> upper tails. */
static double interval_prob(double a, double b, double mu, double sigma)
{
    double za = (a - mu) / sigma, zb = (b - mu) / sigma;
    double p;
    if (za > 0.0) p = 0.5 * (erfc(za * COV_SQRT1_2) - erfc(zb * COV_SQRT1_2));
    else if (zb < 0.0) p = 0.5 * (erfc(-zb * COV_SQRT1_2) - erfc(-za * COV_SQRT1_2));
    else p = 1.0 - 0.5 * (erfc(-za * COV_SQRT1_2) + erfc(zb * COV_SQRT1_2));
    return p < 0.0 ? 0.0 : p;
}

cov_status_t cov_lookmodel_create(const cov_curve_t *curve, const cov_levels_t *levels,
                                  cov_lookmodel_t **out)
{
    if (!curve || !levels || !out) return COV_EINVAL;
    cov_levels_t check;
    if (cov_levels_make(levels->k, levels->w, &check) != COV_OK) return COV_EINVAL;
    cov_lookmodel_t *lm = calloc(1, sizeof *lm);
    if (!lm) return COV_ENOMEM;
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
    }
    *out = lm;
    return COV_OK;
}

void cov_lookmodel_destroy(cov_lookmodel_t *lm)
{
    if (!lm) return;
    cov_curve_destroy(lm->curve);
    free(lm);
}

const cov_levels_t *cov_lookmodel_levels(const cov_lookmodel_t *lm) { return &lm->levels; }
const cov_curve_t *cov_lookmodel_curve(const cov_lookmodel_t *lm) { return lm->curve; }

double cov_lookmodel_extent_m(const cov_lookmodel_t *lm, double sigma_m)
{
    return lm->reach_m + COV_LOOK_TAIL_SIGMAS * sigma_m;
}

static int bad_args(double mu, double sigma)
{
    return !isfinite(mu) || !isfinite(sigma) || sigma < 0.0;
}

cov_status_t cov_look_miss_exact(const cov_lookmodel_t *lm, double mu_m, double sigma_m,
                                 double *miss)
{
    if (!lm || !miss || bad_args(mu_m, sigma_m)) return COV_EINVAL;
    const int K = lm->levels.k;
    if (sigma_m < COV_SIGMA_CERTAIN_M) {
        double w = cov_curve_eval(lm->curve, mu_m);
        for (int k = 0; k < K; k++) miss[k] = w >= lm->levels.w[k] ? 0.0 : 1.0;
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
        if (miss[k] < miss[k - 1]) miss[k] = miss[k - 1];
    return COV_OK;
}

cov_status_t cov_look_miss_q16(const cov_lookmodel_t *lm, double mu_m, double sigma_m,
                               cov_q16_t *out)
{
    double miss[COV_K_MAX];
    if (!out) return COV_EINVAL;
    cov_status_t st = cov_look_miss_exact(lm, mu_m, sigma_m, miss);
    if (st != COV_OK) return st;
    for (int k = 0; k < lm->levels.k; k++) out[k] = cov_q16_from_miss(miss[k]);
    return COV_OK;
}

double cov_look_miss_at(const cov_curve_t *curve, double w, double mu_m, double sigma_m)
{
    if (!curve || !isfinite(w) || bad_args(mu_m, sigma_m)) return NAN;
    if (w <= 0.5) return 0.0;
    if (w > 1.0) return 1.0;
    if (sigma_m < COV_SIGMA_CERTAIN_M) return cov_curve_eval(curve, mu_m) >= w ? 0.0 : 1.0;
    double lo[COV_CURVE_MAX_POINTS], hi[COV_CURVE_MAX_POINTS];
    size_t n = cov_curve_superlevel(curve, w, lo, hi, COV_CURVE_MAX_POINTS);
    double hit = 0.0;
    for (size_t j = 0; j < n && j < COV_CURVE_MAX_POINTS; j++)
        hit += interval_prob(lo[j], hi[j], mu_m, sigma_m);
    double m = 1.0 - hit;
    return m < 0.0 ? 0.0 : (m > 1.0 ? 1.0 : m);
}
