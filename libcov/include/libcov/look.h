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
 * cov_q16_to_miss(out[k]) >= the exact value. Same contract as above. */
cov_status_t cov_look_miss_q16(const cov_lookmodel_t *lm, double mu_m, double sigma_m,
                               cov_q16_t *out);

/* Exact P(P(Y) < w) for any w (not only a level), Y ~ N(mu, sigma^2), straight
 * from the curve. Returns NAN on a bad argument. Used by the references. */
double cov_look_miss_at(const cov_curve_t *curve, double w, double mu_m, double sigma_m);

/* Standard normal CDF, accurate in both tails (erfc-based). */
double cov_normal_cdf(double z);

#ifdef __cplusplus
}
#endif
#endif /* LIBCOV_LOOK_H */
