/*
 * look_internal.h — the look model's layout, shared by look.c (the superlevel
 * sets and the fast normal CDF) and look_table.c (the conservative look
 * tables). Private to libcov; C only.
 */
#ifndef LIBCOV_LOOK_INTERNAL_H
#define LIBCOV_LOOK_INTERNAL_H

#include <stdatomic.h>
#include <stdint.h>

#include "libcov/look.h"

#define MAX_IV 64                              /* intervals per level kept in a look model */
#define COV_SQRT1_2 0.70710678118654752440     /* 1/sqrt(2) */
#define COV_INV_SQRT2PI 0.39894228040143267794 /* 1/sqrt(2 pi) */

/* ---- fast normal CDF of the fixed-point path ---------------------------------
 * Phi on [-FC_ZMAX, FC_ZMAX] as FC_N cubic Hermite pieces of width
 * FC_H = 1/FC_INV_H (nodes z_i = -FC_ZMAX + i FC_H, values and slopes exact to
 * double rounding); outside, Phi is clamped to the end node. Error bound
 * COV_LOOK_FASTCDF_EPS: see look.h for the derivation. */
#define FC_ZMAX 8.5
#define FC_INV_H 128.0
#define FC_N 2176 /* 2 * FC_ZMAX * FC_INV_H pieces */
/* Beyond this many sigmas from every point of a level's superlevel set, the
 * level's hit probability is below Phi(-4.5) = 3.40e-6 < 2^-16, so its miss
 * rounds to COV_Q16_ONE whatever the rounding (see cov_look_miss_q16). */
#define FAR_SIGMAS 4.5

/* Look-table rows: row r holds sigma in [s_r, s_r + ds], s_r = LT_ROW0 ds + r ds. */
#define LT_ROW0 COV_LOOK_TABLE_SIGMA_MIN_BIN
#define LT_ROWS (COV_LOOK_TABLE_SIGMA_END_BIN - COV_LOOK_TABLE_SIGMA_MIN_BIN)

/* One row of a look table: bins j = 0 .. n-1 hold mu in [(j0 + j) dmu,
 * (j0 + j + 1) dmu]; bin j's K bounds are q[j K .. j K + K - 1]. */
typedef struct lt_row {
    int32_t j0;
    int32_t n;
    cov_q16_t q[];
} lt_row_t;

struct cov_lookmodel {
    cov_levels_t levels;
    cov_curve_t *curve;
    double reach_m;
    int n_iv[COV_K_MAX];
    double lo[COV_K_MAX][MAX_IV];
    double hi[COV_K_MAX][MAX_IV];
    double hull_lo[COV_K_MAX], hull_hi[COV_K_MAX]; /* hull of each level's set */
    int k_active;       /* levels 0 .. k_active-1 have a non-empty superlevel set */
    double fc[FC_N][4]; /* Horner coefficients of each piece, t in [0, 1] */
    /* Look-table rows, built on first use (look_table.c) and published with
     * one compare-and-swap, so that a shared model stays thread-safe. */
    _Atomic(lt_row_t *) rows[LT_ROWS];
    int tabled;                /* 0: cov_lookmodel_create_untabled, no table is ever built */
    cov_q16_t ones[COV_K_MAX]; /* COV_Q16_ONE at every level: "a look that tells nothing" */
};

/* The tabulated Phi: |fast_phi(z) - Phi(z)| <= COV_LOOK_FASTCDF_EPS for every
 * finite z (and for +-inf). z must not be NaN. */
static inline double fast_phi(const cov_lookmodel_t *lm, double z) {
    if (z < -FC_ZMAX)
        z = -FC_ZMAX;
    if (z > FC_ZMAX)
        z = FC_ZMAX;
    /* z * 128 is exact; s in [0, FC_N] exactly at the ends (monotone rounding) */
    const double s = z * FC_INV_H + FC_ZMAX * FC_INV_H;
    int i = (int)s; /* s >= 0: truncation = floor */
    if (i > FC_N - 1)
        i = FC_N - 1;
    const double t = s - (double)i; /* exact (Sterbenz), in [0, 1] */
    const double *c = lm->fc[i];
    return c[0] + t * (c[1] + t * (c[2] + t * c[3]));
}

/* cov_q16_from_miss (hist.c) for m in [0, 1], bit for bit, without calling
 * ceil (not an instruction on baseline x86-64): x > 0, so ceil(x) is the
 * truncation plus one when x is not an integer. */
static inline cov_q16_t q16_up(double m) {
    const double x = m * COV_Q16_SCALE + 1e-9;
    long c = (long)x;
    c += (double)c < x; /* branch-free: the comparison is unpredictable */
    c -= 1;
    if (c < 0)
        c = 0;
    if (c > 65535)
        c = 65535;
    return (cov_q16_t)c;
}

/* One interval's hit probability, bounded below from its two ends' z values:
 * max(0, Phi~(zb) - Phi~(za) - 2 eps) <= Phi(zb) - Phi(za) (look.h). */
static inline double hit_lo(const cov_lookmodel_t *lm, double za, double zb) {
    const double d = (fast_phi(lm, zb) - fast_phi(lm, za)) - 2.0 * COV_LOOK_FASTCDF_EPS;
    return d > 0.0 ? d : 0.0;
}

/* A level's q16 from the lower bound of its hit probability: M = 1 - hit,
 * raised to the running maximum *run of the levels below (M_k is
 * non-decreasing in k; raising M is conservative), rounded up. Once it is
 * COV_Q16_ONE, every level above is too. */
static inline cov_q16_t level_q16(double hit, double *run) {
    double m = 1.0 - hit;
    if (m < 0.0)
        m = 0.0;
    if (m > *run)
        *run = m;
    return q16_up(*run); /* == cov_q16_from_miss(*run) */
}

/* Free every built table row (cov_lookmodel_destroy). */
void cov_look_table_free(cov_lookmodel_t *lm);

/* Table row r in [0, LT_ROWS), built on first use; NULL if it cannot be
 * allocated (look_table.c). */
const lt_row_t *cov_look_table_row(const cov_lookmodel_t *lm, int r);

/* The entry of (mu, sigma) given its row: the row's bin, or lm->ones beyond
 * the row's mu range (look.h). mu finite. */
static inline const cov_q16_t *lt_row_entry(const cov_lookmodel_t *lm, const lt_row_t *row,
                                            double mu_m) {
    const double x = mu_m * (double)COV_LOOK_TABLE_MU_BINS_PER_M; /* exact: a power of 2 */
    /* range first, in double: a huge mu is never cast to an integer */
    if (!(x >= (double)row->j0) || !(x < (double)row->j0 + (double)row->n))
        return lm->ones;
    long c = (long)x; /* floor without floor(): x >= j0, so c - j0 is in [0, n) */
    c -= (double)c > x;
    return &row->q[(c - row->j0) * lm->levels.k];
}

#endif /* LIBCOV_LOOK_INTERNAL_H */
