/*
 * pass_look.h — the pass kernel's look at one cell without a sincos or a sqrt
 * per cell, bit for bit the map of the exact computation (internal to libcov,
 * C only; pass.c is its one user).
 *
 * The traversal (pass.c) computes, per cell, the same doubles as ever: the
 * interpolated heading psi = psi_p + d (d = t dpsi), covariance (sxx, sxy,
 * syy) and A = xc - px, B = yc - py. The exact look then takes
 *     n = (cos psi, -sin psi),  mu = nx A + ny B,
 *     var = nx nx sxx + 2 nx ny sxy + ny ny syy,  sigma = sqrt(var),
 * and the table entry of the bin (floor(16 mu), floor(16 sigma)), or the
 * fast-CDF look out of the table (look_internal.h).
 *
 * The fast look replaces the per-cell sincos by a degree-8/9 polynomial of
 * the heading change d within the segment, rotating the normal at the
 * segment's first heading, and the sqrt by comparing var with the squared bin
 * edges. Neither gives the exact doubles, so each carries a bound of its
 * distance to them, and the fast look DECIDES only when every value within
 * that bound falls in one bin (and, for a look that can change the cell, on
 * the same side of the reach cut |mu| <= reach + 6 sigma); otherwise the
 * caller computes the exact look. So the entry used is always the exact
 * look's: the map is byte-identical, and every conservative proof of look.h
 * holds as it is. The bounds (all generous; a wider bound only sends more
 * cells to the exact look, about 1e-10 of them):
 *  (1) normal: |n~ - n| <= eps_n, the sum of: psi's rounding (2^-53 |psi|),
 *      cos/sin of the segment's heading and of psi (libm, 4 ulp each), the
 *      polynomials' remainders (the first omitted terms of two alternating
 *      series, |d| <= |dpsi| <= FAST_DPSI_MAX < 1) and their rounding (<= 2^-49);
 *      doubled (seg_t.eps_n).
 *  (2) mu: the same A, B; |mu~ - mu| <= eps_n (|A| + |B|) + 6 roundings of
 *      size <= 2^-53 (|A| + |B|) >= 2^-53 |mu|: bound (|A| + |B|)(eps_n + 2^-46).
 *  (3) var: |nx~^2 - nx^2| <= eps_n (2 + eps_n), |2 nx~ ny~ - 2 nx ny| <=
 *      2 eps_n (2 + eps_n), 8 roundings <= 2^-53 S each, with S a bound of
 *      |sxx| + 2 |sxy| + |syy| on the segment: bound S (2.5 eps_n + 2^-44).
 *  (4) sigma bin k: sqrt is correctly rounded and k/16 is exact, so
 *      var >= (k/16)^2 (1 + 2^-48) gives sigma >= k/16 and var <=
 *      ((k+1)/16)^2 (1 - 2^-48) gives sigma < (k+1)/16.
 *  (5) reach: sigma >= k/16 gives fl(6 sigma) >= 6k/16 (exact) and so
 *      fl(reach + fl(6 sigma)) >= fl(reach + 6k/16) = r_k: |mu~| + 2 bound
 *      <= r_k means the exact traversal visits the cell. A look whose entry
 *      is all COV_Q16_ONE changes nothing whether visited or not.
 */
#ifndef LIBCOV_PASS_LOOK_H
#define LIBCOV_PASS_LOOK_H

#include <math.h>
#include <stddef.h>

#include "libcov/frames.h"
#include "look_internal.h"

/* Largest heading change on a segment for the polynomial normal (rad); a
 * segment turning more takes the exact look at every cell. */
#define FAST_DPSI_MAX 0.5

/* A looked cell's pose, all but the normal: the traversal's doubles. */
typedef struct {
    double a_m, b_m;               /* A = xc - px, B = yc - py (m) */
    double sxx_m2, sxy_m2, syy_m2; /* interpolated covariance (m^2) */
    double psi_rad;                /* interpolated heading */
    double d_rad;                  /* t dpsi: psi = the segment's first heading + d */
} cell_pose_t;

/* What is constant along one segment of the samples. */
typedef struct {
    size_t j;         /* segment index; (size_t)-1 before the first */
    double dpsi, inv; /* heading change, 1 / along-track length */
    double nx0, ny0;  /* starboard normal at the segment's first heading */
    int fast;         /* 1: the polynomial normal may be used */
    int exact;        /* 1: dpsi = 0, the normal is the exact look's (bounds 0) */
    double eps_n;     /* bound (1) */
    double s_abs;     /* S of bound (3) */
} seg_t;

/* Fill the fast-look constants of segment (p, q) once dpsi is set. The normal
 * is taken at psi_p + 0.0, the exact look's psi when d = 0 (-0.0 becomes
 * +0.0 there): a segment without a heading change has the exact normal at
 * every cell, so its bounds (2), (3) are 0 (seg_t.exact). */
static inline void seg_fast_init(seg_t *sg, double psi_p, double sxx_p, double sxy_p, double syy_p,
                                 double sxx_q, double sxy_q, double syy_q) {
    cov_frames_starboard(psi_p + 0.0, &sg->nx0, &sg->ny0);
    const double D = 1.01 * fabs(sg->dpsi);
    sg->fast = D <= FAST_DPSI_MAX && isfinite(psi_p);
    sg->exact = sg->dpsi == 0.0;
    const double d10 = (D * D) * (D * D) * (D * D) * (D * D) * (D * D);
    const double rem = d10 / 3628800.0 + d10 * D / 39916800.0;
    sg->eps_n = 2.0 * (ldexp(fabs(psi_p) + D + 1.0, -53) + rem + ldexp(1.0, -48));
    const double sxx = fmax(sxx_p, sxx_q), syy = fmax(syy_p, syy_q);
    const double sxy = fmax(fabs(sxy_p), fabs(sxy_q));
    sg->s_abs = (fabs(sxx) + 2.0 * sxy + fabs(syy)) * (1.0 + 0x1p-40);
}

/* n~: the segment's normal rotated by d (cos, sin by their Taylor series to
 * d^8 and d^9; remainders below the first omitted terms, d^10/10!, d^11/11!). */
static inline void fast_normal(const seg_t *sg, double d, double *nx, double *ny) {
    const double d2 = d * d;
    const double cd =
        1.0 - d2 * (1.0 / 2.0 - d2 * (1.0 / 24.0 - d2 * (1.0 / 720.0 - d2 * (1.0 / 40320.0))));
    const double sd =
        d * (1.0 - d2 * (1.0 / 6.0 - d2 * (1.0 / 120.0 - d2 * (1.0 / 5040.0 - d2 / 362880.0))));
    *nx = sg->nx0 * cd + sg->ny0 * sd; /* cos(psi + d) */
    *ny = sg->ny0 * cd - sg->nx0 * sd; /* -sin(psi + d) */
}

/* The fast look's approximation of (mu, var) and their bounds (2), (3). */
typedef struct {
    double mu, e_mu, var, e_v;
} fast_mv_t;

static inline fast_mv_t fast_mu_var(const seg_t *sg, const cell_pose_t *c) {
    double nx = sg->nx0, ny = sg->ny0; /* d = 0: cd = 1, sd = 0, n~ = n, the same doubles */
    if (!sg->exact)
        fast_normal(sg, c->d_rad, &nx, &ny);
    fast_mv_t r;
    r.mu = nx * c->a_m + ny * c->b_m;
    r.var = nx * nx * c->sxx_m2 + 2.0 * nx * ny * c->sxy_m2 + ny * ny * c->syy_m2;
    r.e_mu = r.e_v = 0.0;
    if (!sg->exact) {
        r.e_mu = (fabs(c->a_m) + fabs(c->b_m)) * (sg->eps_n + 0x1p-46);
        r.e_v = sg->s_abs * (2.5 * sg->eps_n + 0x1p-44);
    }
    return r;
}

/* The exact look's (mu, sigma): the traversal's arithmetic, unchanged. The
 * normal is reused while psi repeats (the same function of psi), and on a
 * segment without a heading change it is the segment's (the same doubles:
 * seg_fast_init). */
typedef struct {
    double last_psi, nx, ny;
} normal_cache_t;

static inline void exact_mu_sigma(normal_cache_t *nc, const seg_t *sg, const cell_pose_t *c,
                                  double *mu, double *sigma) {
    double nx = sg->nx0, ny = sg->ny0;
    if (!sg->exact) {
        if (!(c->psi_rad == nc->last_psi)) {
            nc->last_psi = c->psi_rad;
            cov_frames_starboard(c->psi_rad, &nc->nx, &nc->ny);
        }
        nx = nc->nx;
        ny = nc->ny;
    }
    *mu = nx * c->a_m + ny * c->b_m;
    const double var = nx * nx * c->sxx_m2 + 2.0 * nx * ny * c->sxy_m2 + ny * ny * c->syy_m2;
    *sigma = var > 0.0 ? sqrt(var) : 0.0;
}

/* The sigma bin the fast look is in, with its edges (4) and reach cut (5). */
typedef struct {
    int k;             /* sigma in [k/16, (k+1)/16); -1 none yet */
    double v_lo, v_hi; /* var thresholds of (4) */
    double r_k;        /* fl(reach + 6k/16) */
    const lt_row_t *row;
} sigma_bin_t;

/* Move *sb to the bin of var (approximate); 0 if it is outside the table's
 * rows or the row cannot be had. */
static inline int sigma_bin_set(sigma_bin_t *sb, const cov_lookmodel_t *lm, double reach_m,
                                double var) {
    const double sr = sqrt(var) * (double)COV_LOOK_TABLE_SIGMA_BINS_PER_M;
    if (!(sr >= (double)LT_ROW0 && sr < (double)(LT_ROW0 + LT_ROWS)))
        return 0;
    const int k = (int)sr;
    if (k != sb->k) {
        const double ds = 1.0 / COV_LOOK_TABLE_SIGMA_BINS_PER_M; /* a power of 2 */
        const double s0 = (double)k * ds, s1 = s0 + ds;
        sb->row = cov_look_table_row(lm, k - LT_ROW0);
        sb->k = sb->row ? k : -1;
        sb->v_lo = s0 * s0 * (1.0 + 0x1p-48);
        sb->v_hi = s1 * s1 * (1.0 - 0x1p-48);
        sb->r_k = reach_m + COV_LOOK_TAIL_SIGMAS * s0;
    }
    return sb->row != NULL;
}

/* The fast look's entry: the exact look's table entry (lm->ones or a row's
 * bin), or NULL when the bounds do not decide (take the exact look then). */
static inline const cov_q16_t *fast_entry(sigma_bin_t *sb, const cov_lookmodel_t *lm,
                                          double reach_m, const seg_t *sg, const cell_pose_t *c) {
    if (!sg->fast || !lm->tabled)
        return NULL;
    const fast_mv_t f = fast_mu_var(sg, c);
    if (!(sb->k >= 0 && f.var - f.e_v >= sb->v_lo && f.var + f.e_v <= sb->v_hi)) {
        if (!sigma_bin_set(sb, lm, reach_m, f.var) || !(f.var - f.e_v >= sb->v_lo) ||
            !(f.var + f.e_v <= sb->v_hi))
            return NULL;
    }
    const double x = f.mu * (double)COV_LOOK_TABLE_MU_BINS_PER_M;
    const double ex = f.e_mu * (double)COV_LOOK_TABLE_MU_BINS_PER_M;
    if (!(fabs(x) < 0x1p40))
        return NULL;
    long b = (long)(x - ex); /* floor, as lt_row_entry */
    b -= (double)b > x - ex;
    if (!((double)b + 1.0 > x + ex))
        return NULL; /* the bound straddles a bin edge */
    const lt_row_t *row = sb->row;
    if (b < row->j0 || b >= (long)row->j0 + row->n)
        return lm->ones;
    const cov_q16_t *e = &row->q[(b - row->j0) * lm->levels.k];
    if (e[0] == COV_Q16_ONE || fabs(f.mu) + 2.0 * f.e_mu <= sb->r_k)
        return e;
    return NULL; /* near the reach cut (never for a table row's bins in practice) */
}

/* The exact traversal's reach decision from the fast values: 1 visit, 0 skip,
 * -1 undecided (the reservation pass: whether the cell's tile is needed). */
static inline int fast_reach(double reach_m, const seg_t *sg, const cell_pose_t *c) {
    if (!sg->fast)
        return -1;
    const fast_mv_t f = fast_mu_var(sg, c);
    const double vl = f.var - f.e_v, vh = f.var + f.e_v;
    const double am = fabs(f.mu);
    if (vl >= 0.0 &&
        am + 2.0 * f.e_mu <= (reach_m + COV_LOOK_TAIL_SIGMAS * sqrt(vl)) * (1.0 - 0x1p-40))
        return 1;
    if (vh >= 0.0 &&
        am - 2.0 * f.e_mu > (reach_m + COV_LOOK_TAIL_SIGMAS * sqrt(vh)) * (1.0 + 0x1p-40))
        return 0;
    return -1;
}

#endif /* LIBCOV_PASS_LOOK_H */
