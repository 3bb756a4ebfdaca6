// cell_entropies.hpp - the K+1 entropies of a cell's E[max(v, W)] that the
// pass scorer caches per map cell (pass_scorer.hpp), in one pass over the
// cell's levels instead of K+1 calls of cov_hist_mean_max.
#ifndef COV_COVPLAN_CELL_ENTROPIES_HPP
#define COV_COVPLAN_CELL_ENTROPIES_HPP

#include "libcov/cov.h"

namespace cov {

/// ent[k + 1] = cov_entropy_bits(cov_hist_mean_max(lv, c, k)) for k = -1..K-1,
/// the same doubles: each mean is 0.5 plus the same K terms in the same order
/// (a look in bin k certain up to level k, the cell's own M above), but the
/// terms are computed once each and the shared prefix of the sums once.
inline void cell_entropies(const cov_levels_t &lv, const cov_q16_t *c, double *ent) {
    const int K = lv.k;
    double looked[COV_K_MAX], unlooked[COV_K_MAX];
    double prev = 0.5;
    for (int k = 0; k < K; k++) {
        const cov_q16_t ck = c ? c[k] : COV_Q16_ONE;
        const double dw = lv.w[k] - prev;
        looked[k] = dw * (1.0 - cov_q16_to_miss(cov_q16_fuse(ck, 0)));
        unlooked[k] = dw * (1.0 - cov_q16_to_miss(ck));
        prev = lv.w[k];
    }
    double prefix = 0.5; // the sum's first terms, up to and including bin j
    for (int j = -1; j < K; j++) {
        if (j >= 0)
            prefix += looked[j];
        double sum = prefix;
        for (int k = j + 1; k < K; k++)
            sum += unlooked[k];
        ent[j + 1] = cov_entropy_bits(sum);
    }
}

/// Every level of the cell is COV_Q16_ONE (never seen): it reads as no tile
/// (cov_hist_mean 0.5, cell_entropies as for nullptr), bit for bit.
inline bool never_seen(const cov_q16_t *c, int k) {
    unsigned miss = 0;
    for (int i = 0; i < k; i++)
        miss |= static_cast<cov_q16_t>(~c[i]);
    return miss == 0;
}

} // namespace cov

#endif // COV_COVPLAN_CELL_ENTROPIES_HPP
