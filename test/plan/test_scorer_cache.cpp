// The pass scorer's column cache across decisions: a column stays filled
// while the map tiles it read are unchanged, and every score equals a fresh
// scorer's on the same map, bit for bit; a cache held to a budget drops blocks
// of columns and scores the same.
#include <gtest/gtest.h>

#include <vector>

#include "leg_geometry.hpp"
#include "pass_scorer.hpp"
#include "plan_fixture.hpp"

using plan_test::config;
using plan_test::fly;
using plan_test::make_maps;
using plan_test::Maps;

namespace {

struct Scores {
    std::vector<cov::PassScore> s;
};

// Every candidate d = 10, 12, ..., 110 m heading north, strip x in (d - 30, d - 10].
Scores score_all(cov::PassScorer *sc, const cov_grid_t *g) {
    Scores out;
    for (double d = 10; d <= 110; d += 2) {
        cov::PassScore s;
        EXPECT_TRUE(sc->score(g, d, true, d - 30, d - 10, &s)) << d;
        out.s.push_back(s);
    }
    return out;
}

void expect_same(const Scores &a, const Scores &b) {
    ASSERT_EQ(a.s.size(), b.s.size());
    for (size_t i = 0; i < a.s.size(); i++) {
        EXPECT_EQ(a.s[i].benefit_bits, b.s[i].benefit_bits) << i;
        EXPECT_EQ(a.s[i].area_mean, b.s[i].area_mean) << i;
        EXPECT_EQ(a.s[i].area_cells, b.s[i].area_cells) << i;
    }
}

} // namespace

TEST(ScorerCache, ColumnsKeptAcrossDecisionsScoreAsAFreshScorer) {
    // GIVEN a map with a pass at x = 20 m and a scorer that has scored every
    // candidate on it (each column of the box filled once)
    cov::PlanConfig p = config();
    Maps m;
    make_maps(&m, p);
    fly(&m, 20, true, -10, 90, 1.5);
    const plan_test::Box box(p);
    const cov::LegGeometry &legs = box.legs;
    cov::PassScorer sc(p, m.c, box.ws.get(), legs);
    ASSERT_TRUE(sc.prepare(m.g));
    sc.begin_decision(m.g);
    (void)score_all(&sc, m.g);
    const size_t first = sc.columns_filled();
    // WHEN a second pass is flown at x = 90 m and the next decision scores them again
    fly(&m, 90, false, -10, 90, 1.5);
    sc.begin_decision(m.g);
    const Scores kept = score_all(&sc, m.g);
    const size_t second = sc.columns_filled() - first;
    // THEN every score is a fresh scorer's on the new map, bit for bit
    cov::PassScorer fresh(p, m.c, box.ws.get(), legs);
    ASSERT_TRUE(fresh.prepare(m.g));
    fresh.begin_decision(m.g);
    expect_same(kept, score_all(&fresh, m.g));
    // AND only the columns over the tiles the pass wrote were filled again
    // (its swath: 36 m of reach each side, rounded out to 16 m tiles)
    EXPECT_GT(second, 100u);
    EXPECT_LT(second, first * 3 / 4);
    // AND when the same grid is overwritten from another one (cov_grid_assign:
    // its content is a lone pass at x = 60 m, its stamps lower than any seen
    // here, so stamps alone would call every column unchanged) the reader
    // token is gone and every column is filled again, with a fresh scorer's scores
    Maps o;
    make_maps(&o, p);
    fly(&o, 60, true, -10, 90, 1.5);
    ASSERT_EQ(cov_grid_assign(m.g, o.g), COV_OK);
    const size_t before = sc.columns_filled();
    sc.begin_decision(m.g);
    const Scores other = score_all(&sc, m.g);
    EXPECT_EQ(sc.columns_filled() - before, first);
    cov::PassScorer fresh2(p, m.c, box.ws.get(), legs);
    ASSERT_TRUE(fresh2.prepare(m.g));
    fresh2.begin_decision(m.g);
    expect_same(other, score_all(&fresh2, m.g));
}

TEST(ScorerCache, ABudgetOfTwoBlocksDropsColumnsAndScoresAsAnUnlimitedCache) {
    // GIVEN a map with two passes and a scorer without a cache limit that has
    // scored every candidate (d = 10..110 m: the 240 columns of 120 m at 0.5 m)
    cov::PlanConfig p = config();
    Maps m;
    make_maps(&m, p);
    fly(&m, 20, true, -10, 90, 1.5);
    fly(&m, 60, false, -10, 90, 1.5);
    const plan_test::Box box(p);
    p.scorer_cache_mb = 0;
    cov::PassScorer all(p, m.c, box.ws.get(), box.legs);
    ASSERT_TRUE(all.prepare(m.g));
    all.begin_decision(m.g);
    const Scores want = score_all(&all, m.g);
    const size_t held_all = all.cache_blocks_held();
    ASSERT_GE(held_all, 4u); // the candidates read 4 or more blocks of 64 columns
    // WHEN a scorer whose cache may hold two blocks scores the same candidates twice
    p.scorer_cache_mb = 2.5 * static_cast<double>(all.cache_block_bytes()) / (1024.0 * 1024.0);
    cov::PassScorer two(p, m.c, box.ws.get(), box.legs);
    ASSERT_TRUE(two.prepare(m.g));
    two.begin_decision(m.g);
    const Scores first = score_all(&two, m.g);
    const size_t filled_first = two.columns_filled();
    two.begin_decision(m.g);
    const Scores again = score_all(&two, m.g);
    // THEN every score is the unlimited cache's, bit for bit
    expect_same(first, want);
    expect_same(again, want);
    // AND it held fewer blocks than the unlimited cache
    EXPECT_LT(two.cache_blocks_held(), held_all);
    // AND the first round filled each column once (the candidates move east,
    // a dropped block is not read again), the second filled the dropped
    // columns again, where an unlimited cache on the unchanged map fills none
    EXPECT_EQ(filled_first, all.columns_filled());
    EXPECT_GT(two.columns_filled() - filled_first, filled_first / 2);
    all.begin_decision(m.g);
    (void)score_all(&all, m.g);
    EXPECT_EQ(all.columns_filled(), filled_first);
}
