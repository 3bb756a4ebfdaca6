/*
 * hist.c — level sets and the fixed-point histogram (format in hist.h).
 */
#include "libcov/hist.h"

#include <math.h>
#include <string.h>

#include "hist_inline.h"

cov_status_t cov_levels_make(int k, const double *w, cov_levels_t *out) {
    if (!w || !out || k < COV_K_MIN || k > COV_K_MAX)
        return COV_EINVAL;
    for (int i = 0; i < k; i++) {
        if (!isfinite(w[i]) || !(w[i] > 0.5) || w[i] > 1.0)
            return COV_EINVAL;
        if (i > 0 && !(w[i] > w[i - 1]))
            return COV_EINVAL;
    }
    if (w[k - 1] != 1.0)
        return COV_EINVAL;
    cov_levels_t lv;
    memset(&lv, 0, sizeof lv);
    lv.k = k;
    memcpy(lv.w, w, (size_t)k * sizeof w[0]);
    *out = lv;
    return COV_OK;
}

cov_status_t cov_levels_default(int k, const double *must, size_t n_must, cov_levels_t *out) {
    if (!out || k < COV_K_MIN || k > COV_K_MAX || (n_must > 0 && !must))
        return COV_EINVAL;
    double w[COV_K_MAX];
    int pinned[COV_K_MAX] = {0};
    /* u_i = 1 - w_i for i = 0..k-2, geometric from 0.5 * r to 1e-4; w_{k-1} = 1. */
    double u_last = 1e-4;
    if (k == 2) {
        w[0] = 0.75;
    } else {
        double r = pow(u_last / 0.25, 1.0 / (double)(k - 2));
        double u = 0.25;
        for (int i = 0; i < k - 1; i++) {
            w[i] = 1.0 - u;
            u *= r;
        }
    }
    w[k - 1] = 1.0;
    pinned[k - 1] = 1;
    for (size_t j = 0; j < n_must; j++) {
        double v = must[j];
        if (!isfinite(v) || !(v > 0.5) || !(v < 1.0))
            continue;
        int already = 0;
        for (int i = 0; i < k; i++)
            if (w[i] == v && pinned[i])
                already = 1;
        if (already)
            continue;
        int best = -1;
        double best_d = INFINITY;
        for (int i = 0; i < k - 1; i++) {
            if (pinned[i])
                continue;
            double d = fabs(log(1.0 - w[i]) - log(1.0 - v));
            if (d < best_d) {
                best_d = d;
                best = i;
            }
        }
        if (best < 0)
            break; /* every level pinned */
        w[best] = v;
        pinned[best] = 1;
        /* keep the set sorted (pinned flags travel with their values) */
        for (int a = 1; a < k; a++)
            for (int b = a; b > 0 && w[b] < w[b - 1]; b--) {
                double tw = w[b];
                w[b] = w[b - 1];
                w[b - 1] = tw;
                int tp = pinned[b];
                pinned[b] = pinned[b - 1];
                pinned[b - 1] = tp;
            }
    }
    /* Pinning can create duplicates only if two musts are equal (skipped above)
     * or a must equals a free level; nudge free duplicates apart. */
    for (int i = 1; i < k; i++)
        if (!(w[i] > w[i - 1])) {
            int free_i = pinned[i] ? i - 1 : i;
            double other = free_i == i ? w[i - 1] : w[i];
            double nb = free_i == i ? (i + 1 < k ? w[i + 1] : 1.0) : (i >= 2 ? w[i - 2] : 0.5);
            w[free_i] = 0.5 * (other + nb);
        }
    return cov_levels_make(k, w, out);
}

int cov_levels_index_at_or_above(const cov_levels_t *levels, double w) {
    for (int i = 0; i < levels->k; i++)
        if (levels->w[i] >= w)
            return i;
    return -1;
}

cov_q16_t cov_q16_from_miss(double m) {
    if (!(m >= 0.0) || !(m <= 1.0))
        return COV_Q16_ONE;
    /* smallest q with (q + 1) / 2^16 >= m, with a 1e-9 margin against the
     * rounding error of the double that produced m */
    double q = ceil(m * COV_Q16_SCALE + 1e-9) - 1.0;
    if (q < 0.0)
        q = 0.0;
    if (q > 65535.0)
        q = 65535.0;
    return (cov_q16_t)q;
}

double cov_q16_to_miss(cov_q16_t q) {
    return hist_q16_to_miss(q);
}

void cov_hist_fuse(int k, cov_q16_t *cell, const cov_q16_t *look) {
    for (int i = 0; i < k; i++)
        cell[i] = cov_q16_fuse(cell[i], look[i]);
}

void cov_hist_clear(int k, cov_q16_t *cell) {
    for (int i = 0; i < k; i++)
        cell[i] = COV_Q16_ONE;
}

double cov_hist_mean(const cov_levels_t *levels, const cov_q16_t *cell) {
    return hist_mean(levels, cell);
}

double cov_hist_p_ge(const cov_levels_t *levels, const cov_q16_t *cell, double w) {
    if (w <= 0.5)
        return 1.0;
    int j = cov_levels_index_at_or_above(levels, w);
    if (j < 0)
        return 0.0;
    return 1.0 - cov_q16_to_miss(cell[j]);
}

double cov_histd_mean(const cov_levels_t *levels, const double *miss) {
    double sum = 0.5, prev = 0.5;
    for (int i = 0; i < levels->k; i++) {
        sum += (levels->w[i] - prev) * (1.0 - miss[i]);
        prev = levels->w[i];
    }
    return sum;
}

double cov_histd_p_ge(const cov_levels_t *levels, const double *miss, double w) {
    if (w <= 0.5)
        return 1.0;
    int j = cov_levels_index_at_or_above(levels, w);
    if (j < 0)
        return 0.0;
    return 1.0 - miss[j];
}

float cov_float_at_or_below(double v) {
    float f = (float)v;
    if ((double)f > v)
        f = nextafterf(f, -INFINITY);
    return f;
}
