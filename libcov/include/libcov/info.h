/*
 * info.h — confidence, entropy and expected entropy reduction (eqs. 22-30).
 *
 * The confidence of a cell is p = E[W] (eq. 27-28), here the conservative
 * lower Riemann sum of hist.h. Its entropy is the binary entropy h(p) in bits.
 *
 * Expected entropy reduction of a prospective look from an uncertain pose
 * (eq. 29):  EER = h(p) - E_Y[ h( E[max(P(Y), W)] ) ],  Y ~ N(mu, sigma^2).
 * libcov evaluates the expectation on the map's own level discretisation: the
 * look's coverage is taken at the level just below it (bin k with probability
 * M_{k+1}(look) - M_k(look)), and E[max(w_k, W)] is the lower Riemann sum of
 * the fused histogram. This is exactly consistent with what cov_pass_apply
 * would write, EER >= 0 always, and EER = 0 where a look can add nothing
 * (a look that cannot reach w_1, or a cell already certain).
 */
#ifndef LIBCOV_INFO_H
#define LIBCOV_INFO_H

#include <stddef.h>

#include "libcov/grid.h"
#include "libcov/hist.h"
#include "libcov/look.h"
#include "libcov/pass.h"
#include "libcov/polygon.h"
#include "libcov/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Binary entropy h(p) = -p log2 p - (1-p) log2 (1-p), bits; 0 at p in {0, 1};
 * p clamped to [0, 1]; NaN gives NaN. Cannot fail. */
double cov_entropy_bits(double p);

/* Lower bound of E[max(v, W)] for a certain look of level index k_look (v =
 * w_{k_look}; -1 means no look, giving cov_hist_mean), computed on the Q16
 * histogram the map would hold after fusing that look (so levels at or below
 * v count 1 - 2^-16, the most the format stores). cell NULL = nothing seen. */
double cov_hist_mean_max(const cov_levels_t *levels, const cov_q16_t *cell, int k_look);

/* EER (bits) of one prospective look at a cell (cell NULL = nothing seen).
 * COV_OK, COV_EINVAL (non-finite mu, sigma < 0 or non-finite). */
cov_status_t cov_eer_cell(const cov_lookmodel_t *lm, const cov_q16_t *cell, double mu_m,
                          double sigma_m, double *eer_bits);

/* EER (bits) of a look given its exact miss probabilities look_miss[k] (from
 * cov_look_miss_exact), for callers that reuse one look on many cells (the
 * planner). cell NULL = nothing seen. Cannot fail; >= 0. */
double cov_eer_from_look(const cov_levels_t *levels, const cov_q16_t *cell,
                         const double *look_miss);

/* Total EER (eq. 30, summed along the pass as in eq. 32 with one look per
 * cell) of a prospective pass, over the cells of region (NULL: every cell).
 * Same sample contract as cov_pass_apply; the grid is not changed.
 * COV_OK, COV_EINVAL, COV_ENOMEM. */
cov_status_t cov_eer_pass(const cov_grid_t *g, const cov_lookmodel_t *lm,
                          const cov_pose_sample_t *s, size_t n, const cov_region_t *region,
                          double *total_bits);

#ifdef __cplusplus
}
#endif
#endif /* LIBCOV_INFO_H */
