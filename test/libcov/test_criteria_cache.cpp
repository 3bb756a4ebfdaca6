// test_criteria_cache.cpp — libcov/src/criteria_cache.c through
// libcov/criteria_cache.h: the incremental criteria are the full evaluation's
// doubles after seeded passes, folds (tiles put back as they were, dropped,
// shared), and the cases where equal stamps no longer mean equal tiles.
#include <cstdio>
#include <cstring>

#include "support.hpp"

using namespace covtest;

namespace {

using CachePtr = cov::CriteriaCachePtr;

constexpr double kAlpha = 0.05;

CachePtr make_cache() {
    cov_criteria_cache_t *c = nullptr;
    EXPECT_EQ(cov_criteria_cache_create(&c), COV_OK);
    return CachePtr(c);
}

Region rect_with_hole(const cov_grid_config_t &cfg, double x0, double y0, double x1, double y1) {
    const double xy[] = {x0, y0, x1, y0, x1, y1, x0, y1};
    const double hole[] = {40.0, 30.0, 55.0, 30.0, 47.0, 52.0};
    cov_workspace_t *w = nullptr;
    EXPECT_EQ(cov_workspace_create(xy, 4, &w), COV_OK);
    Workspace ws(w);
    EXPECT_EQ(cov_workspace_add_hole(w, hole, 3), COV_OK);
    cov_region_t *r = nullptr;
    EXPECT_EQ(cov_region_create(&cfg, w, &r), COV_OK);
    return Region(r);
}

struct Eval {
    cov_criteria_t crit{};
    double conf = 0.0;
};

bool same_bits(double a, double b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

// The cache's answer is the full evaluation's, bit for bit.
::testing::AssertionResult SameAsFull(cov_criteria_cache_t *cache, const cov_grid_t *g,
                                      const cov_region_t *r, const cov_objective_t &o,
                                      Eval *got_out = nullptr) {
    Eval got, full;
    if (cov_criteria_cache_eval(cache, g, r, &o, kAlpha, &got.crit, &got.conf) != COV_OK)
        return ::testing::AssertionFailure() << "cov_criteria_cache_eval failed";
    if (cov_criteria_eval(g, r, &o, &full.crit) != COV_OK ||
        cov_criteria_confident_mean(g, r, kAlpha, &full.conf) != COV_OK)
        return ::testing::AssertionFailure() << "the full evaluation failed";
    if (got_out)
        *got_out = got;
    const cov_criteria_t &a = got.crit, &b = full.crit;
    if (a.cells != b.cells || a.cells_seen != b.cells_seen || !same_bits(a.mean, b.mean) ||
        !same_bits(a.frac16, b.frac16) || a.met16 != b.met16 || a.met17 != b.met17 ||
        !same_bits(got.conf, full.conf))
        return ::testing::AssertionFailure()
               << "incremental != full: mean " << a.mean << " vs " << b.mean << " (diff "
               << a.mean - b.mean << "), seen " << a.cells_seen << " vs " << b.cells_seen
               << ", frac16 " << a.frac16 << " vs " << b.frac16 << ", confident " << got.conf
               << " vs " << full.conf << " (diff " << got.conf - full.conf << ")";
    return ::testing::AssertionSuccess();
}

// A seeded straight pass: random start, heading, length and pose uncertainty.
void random_pass(std::mt19937_64 &rng, cov_grid_t *g, const cov_lookmodel_t *lm, double w_m,
                 double h_m) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Leg L;
    L.x0_m = u(rng) * w_m;
    L.y0_m = u(rng) * h_m;
    L.heading0_rad = u(rng) * 2.0 * M_PI;
    L.duration_s = 10.0 + 5.0 * std::floor(8.0 * u(rng)); // a whole number of samples at 5 Hz
    const double s0 = 0.25 + 9.0 * u(rng);                // m^2
    L.cov.s0_xx = L.cov.s0_yy = s0;
    const auto s = sample_leg(L, 5.0);
    ASSERT_EQ(cov_pass_apply(g, lm, s.data(), s.size(), nullptr), COV_OK);
}

struct World {
    Curve curve = preset("cobble-10m");
    cov_levels_t lv = default_levels(16, {0.9, 0.985});
    LookModel lm = make_lookmodel(curve.get(), lv);
    cov_grid_config_t cfg =
        grid_config(0.0, 0.0, 0.5, 8 * COV_TILE_SIDE, 6 * COV_TILE_SIDE - 7, lv);
    Region region = rect_with_hole(cfg, 10.0, 5.0, 120.0, 90.0);
    cov_objective_t obj{0.9, 0.9, 0.5, 0.7};
    size_t slots() const { return static_cast<size_t>(8) * static_cast<size_t>(6); }
    /// A grid after `passes` seeded random passes.
    Grid flown(uint64_t seed, int passes) const {
        Grid g = make_grid(cfg);
        std::mt19937_64 rng(seed);
        for (int i = 0; i < passes; i++)
            random_pass(rng, g.get(), lm.get(), 128.0, 92.0);
        return g;
    }
};

} // namespace

// GIVEN a 128 m x 92.5 m grid (8 x 6 tiles, K = 16), a workspace with a hole
//       and a seeded sequence of 60 steps: random passes, and folds of the
//       kinds covmap and the mirror make (a tile put back as it was before
//       the last pass, a tile dropped, a tile shared from another grid)
// WHEN the cache evaluates after every step
// THEN (16), (17) and the confident mean are the full evaluation's doubles at
//      every step, although the cache recomputed only the changed tiles (a
//      pass a few, a fold one; never all 48 after the first step);
// AND the results move from step to step (a part left stale would show).
TEST(CriteriaCache, IncrementalEqualsFullAfterSeededPassesAndFolds) {
    World w;
    Grid g = make_grid(w.cfg), other = make_grid(w.cfg);
    CachePtr cache = make_cache();
    std::mt19937_64 rng(16);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int i = 0; i < 6; i++)
        random_pass(rng, other.get(), w.lm.get(), 128.0, 92.0);
    Eval prev;
    ASSERT_TRUE(SameAsFull(cache.get(), g.get(), w.region.get(), w.obj, &prev));
    EXPECT_EQ(cov_criteria_cache_recomputed(cache.get()), w.slots()); // first: in full
    size_t recomputed = 0, changed = 0;
    for (int step = 0; step < 60; step++) {
        const double kind = u(rng);
        const int32_t tx = static_cast<int32_t>(u(rng) * 8), ty = static_cast<int32_t>(u(rng) * 6);
        if (kind < 0.5) {
            random_pass(rng, g.get(), w.lm.get(), 128.0, 92.0);
        } else if (kind < 0.7) { // fold: the tile as it was before (here: as in a copy)
            Grid before = clone(g.get());
            random_pass(rng, g.get(), w.lm.get(), 128.0, 92.0);
            const cov_q16_t *t = cov_grid_tile(before.get(), tx, ty);
            if (t) {
                ASSERT_EQ(cov_grid_tile_set(g.get(), tx, ty, t), COV_OK);
            } else {
                ASSERT_EQ(cov_grid_tile_drop(g.get(), tx, ty), COV_OK);
            }
        } else if (kind < 0.85) {
            ASSERT_EQ(cov_grid_tile_drop(g.get(), tx, ty), COV_OK);
        } else {
            ASSERT_EQ(cov_grid_tile_share(g.get(), other.get(), tx, ty), COV_OK);
        }
        Eval now;
        ASSERT_TRUE(SameAsFull(cache.get(), g.get(), w.region.get(), w.obj, &now))
            << "step " << step;
        const size_t n = cov_criteria_cache_recomputed(cache.get());
        EXPECT_LT(n, w.slots()) << "step " << step << ": not incremental";
        recomputed += n;
        changed += !same_bits(now.crit.mean, prev.crit.mean) || !same_bits(now.conf, prev.conf);
        prev = now;
    }
    EXPECT_GT(changed, 30u) << "the steps must change the criteria";
    EXPECT_GT(prev.crit.cells_seen, 0u);
    std::printf("60 steps: %zu tile parts recomputed (a full evaluation each time: %zu); "
                "the result changed at %zu steps; final mean %.9f, confident %.9f\n",
                recomputed, 60 * w.slots(), changed, prev.crit.mean, prev.conf);
}

// GIVEN an evaluated map
// WHEN one cell of one tile changes
// THEN the cache recomputes exactly that tile and its answer is the full
//      evaluation's, which moved (so re-summing the tile was needed);
// AND with nothing changed it recomputes nothing and answers the same.
TEST(CriteriaCache, OneChangedCellRecomputesItsTileOnly) {
    World w;
    Grid g = w.flown(3, 8);
    CachePtr cache = make_cache();
    Eval before, after;
    ASSERT_TRUE(SameAsFull(cache.get(), g.get(), w.region.get(), w.obj, &before));
    ASSERT_TRUE(SameAsFull(cache.get(), g.get(), w.region.get(), w.obj, &after));
    EXPECT_EQ(cov_criteria_cache_recomputed(cache.get()), 0u);
    cov_q16_t *c = cov_grid_cell_mut(g.get(), 60, 40); // tile (1, 1), in the region
    ASSERT_NE(c, nullptr);
    ASSERT_TRUE(cov_region_contains_cell(w.region.get(), 60, 40));
    for (int k = 0; k < w.lv.k; k++)
        c[k] = 0; // certain at every level
    ASSERT_TRUE(SameAsFull(cache.get(), g.get(), w.region.get(), w.obj, &after));
    EXPECT_EQ(cov_criteria_cache_recomputed(cache.get()), 1u);
    EXPECT_FALSE(same_bits(after.crit.mean, before.crit.mean));
    EXPECT_FALSE(same_bits(after.conf, before.conf));
}

// GIVEN two grids whose tile (0, 0) holds different values under the same
//       stamp (each written once), and a cache that evaluated the first
// WHEN the first is assigned the second's content (stamps copied), or one of
//      its tiles is restored with its old stamp and other data, or the cache
//      is asked about the second grid, or a new grid takes the place of a
//      destroyed one (glibc tends to hand back the same address)
// THEN the cache gives the full evaluation's answer every time: equal stamps
//      of another grid, or of a rebased one, are not taken for unchanged;
// AND with the token forged after such a change the cache is stale (the
//      check is what it relies on, and SameAsFull sees a stale part).
TEST(CriteriaCache, EqualStampsOfAnotherOrRebasedGridAreNotTrusted) {
    World w;
    Grid a = make_grid(w.cfg), b = make_grid(w.cfg);
    std::vector<cov_q16_t> va(static_cast<size_t>(COV_TILE_CELLS) * 16, 20000),
        vb(va.size(), 60000);
    ASSERT_EQ(cov_grid_tile_set(a.get(), 1, 1, va.data()), COV_OK);
    ASSERT_EQ(cov_grid_tile_set(b.get(), 1, 1, vb.data()), COV_OK);
    ASSERT_EQ(cov_grid_tile_generation(a.get(), 1, 1), cov_grid_tile_generation(b.get(), 1, 1));
    CachePtr cache = make_cache();
    ASSERT_TRUE(SameAsFull(cache.get(), a.get(), w.region.get(), w.obj));
    ASSERT_TRUE(SameAsFull(cache.get(), b.get(), w.region.get(), w.obj)) << "another grid";
    ASSERT_TRUE(SameAsFull(cache.get(), a.get(), w.region.get(), w.obj)) << "back to the first";
    ASSERT_EQ(cov_grid_assign(a.get(), b.get()), COV_OK);
    EXPECT_TRUE(SameAsFull(cache.get(), a.get(), w.region.get(), w.obj)) << "after assign";
    const uint64_t stamp = cov_grid_tile_generation(a.get(), 1, 1);
    ASSERT_EQ(cov_grid_tile_restore(a.get(), 1, 1, va.data(), stamp), COV_OK);
    EXPECT_TRUE(SameAsFull(cache.get(), a.get(), w.region.get(), w.obj)) << "after restore";
    // negative control: the same change under the same stamp with the token
    // forged back (what trusting the address alone would do) goes unnoticed
    ASSERT_EQ(cov_grid_tile_restore(a.get(), 1, 1, vb.data(), stamp), COV_OK);
    cov_grid_add_reader(a.get(), cache.get());
    EXPECT_FALSE(SameAsFull(cache.get(), a.get(), w.region.get(), w.obj))
        << "a stale part must show as a difference";
    cov_criteria_cache_reset(cache.get());
    ASSERT_TRUE(SameAsFull(cache.get(), a.get(), w.region.get(), w.obj));
    const cov_grid_t *old_address = a.get();
    a.reset();
    a = make_grid(w.cfg);
    ASSERT_EQ(cov_grid_tile_set(a.get(), 1, 1, vb.data()), COV_OK); // stamp 1, as before
    EXPECT_TRUE(SameAsFull(cache.get(), a.get(), w.region.get(), w.obj)) << "a new grid";
    std::printf("the new grid is at the destroyed one's address: %s\n",
                a.get() == old_address ? "yes" : "no");
}

// GIVEN an evaluated map
// WHEN the objective, alpha or the region change, or the cache is reset
// THEN the cache evaluates every tile again and answers as the full evaluation.
TEST(CriteriaCache, OtherObjectiveAlphaOrRegionIsAFullEvaluation) {
    World w;
    Grid g = w.flown(5, 5);
    CachePtr cache = make_cache();
    ASSERT_TRUE(SameAsFull(cache.get(), g.get(), w.region.get(), w.obj));
    cov_objective_t o2 = w.obj;
    o2.p2 = 0.5;
    ASSERT_TRUE(SameAsFull(cache.get(), g.get(), w.region.get(), o2));
    EXPECT_EQ(cov_criteria_cache_recomputed(cache.get()), w.slots());
    Region all = rect_with_hole(w.cfg, 0.0, 0.0, 128.0, 92.0);
    ASSERT_TRUE(SameAsFull(cache.get(), g.get(), all.get(), o2));
    EXPECT_EQ(cov_criteria_cache_recomputed(cache.get()), w.slots());
    cov_criteria_t c{};
    double q = 0, full = 0;
    ASSERT_EQ(cov_criteria_cache_eval(cache.get(), g.get(), all.get(), &o2, 0.5, &c, &q), COV_OK);
    EXPECT_EQ(cov_criteria_cache_recomputed(cache.get()), w.slots());
    ASSERT_EQ(cov_criteria_confident_mean(g.get(), all.get(), 0.5, &full), COV_OK);
    EXPECT_TRUE(same_bits(q, full));
    cov_criteria_cache_reset(cache.get());
    ASSERT_TRUE(SameAsFull(cache.get(), g.get(), all.get(), o2));
    EXPECT_EQ(cov_criteria_cache_recomputed(cache.get()), w.slots());
}

// GIVEN bad arguments
// THEN COV_EINVAL, and the outputs are not written.
TEST(CriteriaCache, BadArguments) {
    World w;
    Grid g = make_grid(w.cfg);
    CachePtr cache = make_cache();
    cov_criteria_t c{};
    c.cells = 7;
    double q = -1;
    cov_objective_t bad = w.obj;
    bad.w_thresh = 0.4;
    EXPECT_EQ(cov_criteria_cache_create(nullptr), COV_EINVAL);
    EXPECT_EQ(cov_criteria_cache_eval(nullptr, g.get(), w.region.get(), &w.obj, kAlpha, &c, &q),
              COV_EINVAL);
    EXPECT_EQ(cov_criteria_cache_eval(cache.get(), nullptr, w.region.get(), &w.obj, kAlpha, &c, &q),
              COV_EINVAL);
    EXPECT_EQ(cov_criteria_cache_eval(cache.get(), g.get(), nullptr, &w.obj, kAlpha, &c, &q),
              COV_EINVAL);
    EXPECT_EQ(cov_criteria_cache_eval(cache.get(), g.get(), w.region.get(), &bad, kAlpha, &c, &q),
              COV_EINVAL);
    EXPECT_EQ(cov_criteria_cache_eval(cache.get(), g.get(), w.region.get(), &w.obj, 0.0, &c, &q),
              COV_EINVAL);
    EXPECT_EQ(
        cov_criteria_cache_eval(cache.get(), g.get(), w.region.get(), &w.obj, kAlpha, nullptr, &q),
        COV_EINVAL);
    EXPECT_EQ(c.cells, 7u);
    EXPECT_EQ(q, -1);
    // alpha is not read without a confident mean to compute
    EXPECT_EQ(
        cov_criteria_cache_eval(cache.get(), g.get(), w.region.get(), &w.obj, 0.0, &c, nullptr),
        COV_OK);
    cov_criteria_cache_destroy(nullptr);
    cov_criteria_cache_reset(nullptr);
    EXPECT_EQ(cov_criteria_cache_recomputed(nullptr), 0u);
}
