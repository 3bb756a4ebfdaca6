// covplan/cell_entropies: the scorer's one-pass entropies of a cell are the
// doubles of cov_hist_mean_max + cov_entropy_bits, bit for bit (the planner's
// decisions, and so the mission goldens, depend on it).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>
#include <vector>

#include "cell_entropies.hpp"

namespace {

// A seeded cell: nondecreasing M_k (a histogram's CDF), with runs of the
// extremes 0 and COV_Q16_ONE that a map holds (seen for sure, never seen).
std::vector<cov_q16_t> random_cell(std::mt19937_64 &rng, int K) {
    std::uniform_int_distribution<int> kind(0, 3), q(0, COV_Q16_ONE);
    std::vector<cov_q16_t> c(static_cast<size_t>(K));
    const int k = kind(rng);
    for (auto &v : c)
        v = static_cast<cov_q16_t>(k == 0 ? COV_Q16_ONE : k == 1 ? 0 : q(rng));
    std::sort(c.begin(), c.end());
    return c;
}

bool same_bits(double a, double b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

} // namespace

// GIVEN the default K = 16 levels and 20,000 seeded cells (and "no tile": nullptr)
// WHEN cell_entropies fills the K+1 entropies of each
// THEN each equals cov_entropy_bits(cov_hist_mean_max(levels, cell, k)), bit for bit.
TEST(CellEntropies, EqualTheReferenceBitForBit) {
    cov_levels_t lv{};
    ASSERT_EQ(cov_levels_default(16, nullptr, 0, &lv), COV_OK);
    std::mt19937_64 rng(16);
    double got[COV_K_MAX + 1];
    for (int i = 0; i <= 20000; i++) {
        const std::vector<cov_q16_t> cell = random_cell(rng, lv.k);
        const cov_q16_t *c = i == 0 ? nullptr : cell.data();
        cov::cell_entropies(lv, c, got);
        for (int k = -1; k < lv.k; k++) {
            const double want = cov_entropy_bits(cov_hist_mean_max(&lv, c, k));
            ASSERT_TRUE(same_bits(got[k + 1], want))
                << "cell " << i << " bin " << k << ": " << got[k + 1] << " vs " << want;
        }
    }
}

// GIVEN a cell whose K = 16 levels are all COV_Q16_ONE (never seen) and a seen one
// WHEN never_seen() classifies them
// THEN only the first is never seen, and it has the mean and the entropies of
//      "no tile" (what the scorer caches for it instead), bit for bit.
TEST(CellEntropies, ANeverSeenCellReadsAsNoTile) {
    cov_levels_t lv{};
    ASSERT_EQ(cov_levels_default(16, nullptr, 0, &lv), COV_OK);
    std::vector<cov_q16_t> unseen(16, COV_Q16_ONE), seen(16, COV_Q16_ONE);
    seen[15] = COV_Q16_ONE - 1;
    EXPECT_TRUE(cov::never_seen(unseen.data(), 16));
    EXPECT_FALSE(cov::never_seen(seen.data(), 16));
    EXPECT_TRUE(same_bits(cov_hist_mean(&lv, unseen.data()), 0.5));
    double a[COV_K_MAX + 1], b[COV_K_MAX + 1];
    cov::cell_entropies(lv, unseen.data(), a);
    cov::cell_entropies(lv, nullptr, b);
    for (int k = 0; k <= 16; k++)
        EXPECT_TRUE(same_bits(a[k], b[k])) << "bin " << k - 1;
}
