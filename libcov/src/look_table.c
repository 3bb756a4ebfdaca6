/*
 * look_table.c — conservative look tables: per (mu, sigma) bin, an upper
 * bound of every M_k over the whole bin (look.h gives the proof).
 */
#include <math.h>
#include <stdlib.h>

#include "look_internal.h"

#define DMU (1.0 / COV_LOOK_TABLE_MU_BINS_PER_M)
#define DS (1.0 / COV_LOOK_TABLE_SIGMA_BINS_PER_M)
#define MU_PER_M ((double)COV_LOOK_TABLE_MU_BINS_PER_M)
#define S_PER_M ((double)COV_LOOK_TABLE_SIGMA_BINS_PER_M)

/* Upper bounds of M_k over the box [m0, m1] x [s0, s1] (0 < s0 < s1), as
 * look.h steps (1)-(4): each interval's hit probability at its worst corner. */
static void box_bound(const cov_lookmodel_t *lm, double m0, double m1, double s0, double s1,
                      cov_q16_t *out) {
    double run = 0.0; /* running maximum of M over the levels so far */
    int k = 0;
    for (; k < lm->k_active; k++) {
        const double *lo = lm->lo[k], *hi = lm->hi[k];
        double hit = 0.0;
        for (int j = 0; j < lm->n_iv[k]; j++) {
            const double za = (lo[j] - m0) / (lo[j] >= m0 ? s0 : s1); /* max over the box */
            if (za >= FC_ZMAX)
                continue; /* the term is <= Phi(-8.5): dropping it keeps a lower bound */
            const double zb = (hi[j] - m1) / (hi[j] >= m1 ? s1 : s0); /* min over the box */
            if (zb <= -FC_ZMAX)
                continue;
            hit += hit_lo(lm, za, zb);
        }
        out[k] = level_q16(hit, &run);
        if (out[k] == COV_Q16_ONE) { /* non-decreasing: ONE from here on */
            k++;
            break;
        }
    }
    for (; k < lm->levels.k; k++)
        out[k] = COV_Q16_ONE;
}

/* floor(x) as a long, without calling floor (not an instruction on baseline
 * x86-64); |x| < 2^62. */
static inline long floor_l(double x) {
    long c = (long)x; /* truncation toward zero */
    c -= (double)c > x;
    return c;
}

/* Build row r: the mu bins within FAR_SIGMAS of the row's largest sigma of the
 * lowest level's hull (beyond, every level is ONE: look.h). NULL if out of
 * memory. */
static lt_row_t *row_build(const cov_lookmodel_t *lm, int r) {
    const int K = lm->levels.k;
    const double s0 = (double)(LT_ROW0 + r) * DS, s1 = s0 + DS;
    const double h_lo = lm->k_active > 0 ? lm->hull_lo[0] : 0.0;
    const double h_hi = lm->k_active > 0 ? lm->hull_hi[0] : 0.0;
    const long j0 = floor_l((h_lo - FAR_SIGMAS * s1) * MU_PER_M);
    const long j1 = floor_l((h_hi + FAR_SIGMAS * s1) * MU_PER_M) + 1;
    const long n = lm->k_active > 0 ? j1 - j0 : 0;
    lt_row_t *row = malloc(sizeof *row + (size_t)n * (size_t)K * sizeof(cov_q16_t));
    if (!row)
        return NULL;
    row->j0 = (int32_t)j0;
    row->n = (int32_t)n;
    for (long j = 0; j < n; j++) {
        const double m0 = (double)(j0 + j) * DMU; /* exact: DMU is a power of 2 */
        box_bound(lm, m0, m0 + DMU, s0, s1, &row->q[j * K]);
    }
    return row;
}

/* Row r, built on first use. Two threads may both build it; one publishes,
 * the other frees its copy (both are the same pure function of (lm, r)). */
const lt_row_t *cov_look_table_row(const cov_lookmodel_t *lm, int r) {
    /* The rows are a cache inside a model allocated mutable (calloc): writing
     * them through the caller's const pointer is defined behaviour. */
    cov_lookmodel_t *mlm = (cov_lookmodel_t *)(uintptr_t)lm;
    lt_row_t *row = atomic_load_explicit(&mlm->rows[r], memory_order_acquire);
    if (row)
        return row;
    lt_row_t *mine = row_build(lm, r);
    if (!mine)
        return NULL;
    lt_row_t *expected = NULL;
    if (atomic_compare_exchange_strong_explicit(&mlm->rows[r], &expected, mine,
                                                memory_order_acq_rel, memory_order_acquire))
        return mine;
    free(mine);
    return expected;
}

const cov_q16_t *cov_look_table_entry(const cov_lookmodel_t *lm, double mu_m, double sigma_m) {
    /* sigma * 16 and mu * 16 are exact, so the bin found contains (mu, sigma) */
    const double sr = sigma_m * S_PER_M;
    if (!lm->tabled || !(sr >= (double)LT_ROW0) || !(sr < (double)(LT_ROW0 + LT_ROWS)))
        return NULL;
    const lt_row_t *row = cov_look_table_row(lm, (int)sr - LT_ROW0); /* sr > 0: (int) = floor */
    return row ? lt_row_entry(lm, row, mu_m) : NULL;
}

cov_status_t cov_look_miss_q16_table(const cov_lookmodel_t *lm, double mu_m, double sigma_m,
                                     cov_q16_t *out) {
    if (!lm || !out || !isfinite(mu_m) || !isfinite(sigma_m) || sigma_m < 0.0)
        return COV_EINVAL;
    const cov_q16_t *e = cov_look_table_entry(lm, mu_m, sigma_m);
    if (!e)
        return cov_look_miss_q16(lm, mu_m, sigma_m, out);
    for (int k = 0; k < lm->levels.k; k++)
        out[k] = e[k];
    return COV_OK;
}

void cov_look_table_free(cov_lookmodel_t *lm) {
    for (int r = 0; r < LT_ROWS; r++)
        free(atomic_load_explicit(&lm->rows[r], memory_order_relaxed));
}
