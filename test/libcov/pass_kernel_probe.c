/*
 * pass_kernel_probe.c — the pass kernel's internal pieces (libcov/src
 * pass_look.h, hist_inline.h) behind plain functions, for test_pass.cpp only.
 */
#include "pass_kernel_probe.h"

#include "hist_inline.h"
#include "pass_look.h"

int cov_probe_fast_look(const cov_probe_cell_t *in, cov_probe_look_t *out) {
    seg_t sg = {.j = 0, .dpsi = in->dpsi_rad};
    seg_fast_init(&sg, in->psi_p_rad, in->sxx_m2, in->sxy_m2, in->syy_m2, in->sxx_m2, in->sxy_m2,
                  in->syy_m2);
    cell_pose_t c;
    c.d_rad = in->t * sg.dpsi; /* as the traversal: psi = psi_p + t dpsi */
    c.psi_rad = in->psi_p_rad + c.d_rad;
    c.sxx_m2 = in->sxx_m2;
    c.sxy_m2 = in->sxy_m2;
    c.syy_m2 = in->syy_m2;
    c.a_m = in->a_m;
    c.b_m = in->b_m;
    const fast_mv_t f = fast_mu_var(&sg, &c);
    /* the exact look, as the kernel had it before pass_look.h: the normal of
     * psi itself (exact_mu_sigma must give the same doubles) */
    double nx, ny;
    cov_frames_starboard(c.psi_rad, &nx, &ny);
    out->mu_exact = nx * c.a_m + ny * c.b_m;
    out->var_exact = nx * nx * c.sxx_m2 + 2.0 * nx * ny * c.sxy_m2 + ny * ny * c.syy_m2;
    normal_cache_t nc = {NAN, 0.0, 0.0};
    double mu, sigma;
    exact_mu_sigma(&nc, &sg, &c, &mu, &sigma);
    const double sigma_exact = out->var_exact > 0.0 ? sqrt(out->var_exact) : 0.0;
    out->exact_same = mu == out->mu_exact && sigma == sigma_exact;
    out->mu_fast = f.mu;
    out->e_mu = f.e_mu;
    out->var_fast = f.var;
    out->e_v = f.e_v;
    return sg.fast;
}

void cov_probe_fuse(int k, cov_q16_t *cell, const cov_q16_t *look, int plain_c) {
    if (plain_c)
        hist_fuse_c(k, cell, look);
    else
        hist_fuse(k, cell, look);
}
