/*
 * pass_kernel_probe.h — test-only access to the pass kernel's fast look and
 * fuse (pass_kernel_probe.c), so that their bounds are tested directly.
 */
#ifndef COV_TEST_PASS_KERNEL_PROBE_H
#define COV_TEST_PASS_KERNEL_PROBE_H

#include "libcov/hist.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One cell on a segment whose first heading is psi_p and whose heading
 * changes by dpsi, at fraction t; A = xc - px, B = yc - py; the covariance. */
typedef struct {
    double psi_p_rad, dpsi_rad, t;
    double a_m, b_m;
    double sxx_m2, sxy_m2, syy_m2;
} cov_probe_cell_t;

/* The fast look's (mu, var) with their bounds, and the exact look's. */
typedef struct {
    double mu_fast, e_mu, mu_exact;
    double var_fast, e_v, var_exact;
    int exact_same; /* 1: the kernel's exact look gave the same (mu, sigma) */
} cov_probe_look_t;

/* 1 if the segment may use the fast look (|dpsi| small enough). */
int cov_probe_fast_look(const cov_probe_cell_t *in, cov_probe_look_t *out);

/* The kernel's fuse (SSE2 where built with it) or the plain C loop. */
void cov_probe_fuse(int k, cov_q16_t *cell, const cov_q16_t *look, int plain_c);

#ifdef __cplusplus
}
#endif
#endif
