// test_pass.cpp — libcov/src/pass.c (and the reference grid of ref.c)
// through libcov/pass.h: one look per cell per pass, ping-rate independence,
// fixed point never above the double reference, sparse allocation, and the
// rejection of bad pose samples with the map left byte-identical.
#include "support.hpp"

#include "pass_kernel_probe.h"

using namespace covtest;

namespace {

// Without look tables: the pass kernel looks with cov_look_miss_q16 (look.h),
// a continuous function of (mu, sigma), so that the geometry tests (ping-rate
// independence) see the traversal alone, not the table's bin steps.
LookModel make_untabled(const cov_curve_t *c, const cov_levels_t &lv) {
    cov_lookmodel_t *m = nullptr;
    EXPECT_EQ(cov_lookmodel_create_untabled(c, &lv, &m), COV_OK);
    return LookModel(m);
}

struct Fixture {
    Curve curve = preset("sand-10m");
    cov_levels_t lv = default_levels(16, {0.95, 0.985});
    LookModel lm = make_lookmodel(curve.get(), lv);
    LookModel untabled = make_untabled(curve.get(), lv);
    // 200 m x 200 m at 0.5 m
    cov_grid_config_t cfg = grid_config(0.0, 0.0, 0.5, 400, 400, lv);
};

// The straight leg of the ping-rate test: 1.5 m/s due east for 100 s with a
// covariance growing linearly in time (a dead-reckoning random walk).
Leg straight_leg() {
    Leg L;
    L.x0_m = 20.0;
    L.y0_m = 100.0;
    L.heading0_rad = M_PI / 2;
    L.speed_mps = 1.5;
    L.duration_s = 100.0;
    L.cov = CovProfile{0.04, 0.0, 0.04, 0.03, 0.004, 0.02, false}; // sigma ~ 1.7 m at the end
    return L;
}

// The curving leg: heading 60 deg turning at 0.2 deg/s (radius ~430 m),
// covariance growing quadratically (an unobserved velocity bias).
Leg curving_leg() {
    Leg L;
    L.x0_m = 30.0;
    L.y0_m = 40.0;
    L.heading0_rad = M_PI / 3;
    L.speed_mps = 1.5;
    L.turn_rate_radps = 0.2 * M_PI / 180.0;
    L.duration_s = 100.0;
    L.cov = CovProfile{0.09, 0.01, 0.05, 4e-4, 1e-4, 2e-4, true}; // sigma ~ 2 m at the end
    return L;
}

Grid apply_pass(const Fixture &f, const std::vector<cov_pose_sample_t> &s,
                cov_pass_stats_t *stats = nullptr, bool tabled = true) {
    Grid g = make_grid(f.cfg);
    const cov_lookmodel_t *lm = tabled ? f.lm.get() : f.untabled.get();
    EXPECT_EQ(cov_pass_apply(g.get(), lm, s.data(), s.size(), stats), COV_OK);
    return g;
}

struct MapDiff {
    double max_abs = 0.0, max_excess = -1.0; // max |a-b|, max (a - b)
    size_t cells_seen = 0;
};

MapDiff compare_means(const cov_grid_t *a, const cov_grid_t *b) {
    MapDiff d;
    const cov_grid_config_t *c = cov_grid_config(a);
    for (int32_t iy = 0; iy < c->height_cells; iy++)
        for (int32_t ix = 0; ix < c->width_cells; ix++) {
            const double ma = cell_mean(a, ix, iy), mb = cell_mean(b, ix, iy);
            d.max_abs = std::max(d.max_abs, std::fabs(ma - mb));
            d.max_excess = std::max(d.max_excess, ma - mb);
            if (ma > 0.5)
                d.cells_seen++;
        }
    return d;
}

// GIVEN the straight leg at 1.5 m/s with linearly growing covariance
// WHEN it is sampled at 1, 10 and 50 Hz and applied to fresh grids (untabled
//      looks: the table's bins would add steps of up to ~0.02 where a cell's
//      sigma sits on a bin edge; this test is about the pass geometry)
// THEN every cell's E[W] agrees within 1e-3 across rates, and the 50 Hz map is
//      never above the 1 Hz map (+1e-12): a faster ping rate cannot add coverage.
TEST(PassPingRate, StraightLegLinearCovarianceIsRateIndependent) {
    Fixture f;
    const Leg L = straight_leg();
    Grid g1 = apply_pass(f, sample_leg(L, 1.0), nullptr, false);
    Grid g10 = apply_pass(f, sample_leg(L, 10.0), nullptr, false);
    Grid g50 = apply_pass(f, sample_leg(L, 50.0), nullptr, false);
    const MapDiff d10 = compare_means(g10.get(), g1.get());
    const MapDiff d50 = compare_means(g50.get(), g1.get());
    EXPECT_GT(d50.cells_seen, 10000u) << "the pass must actually cover a swath";
    EXPECT_LE(d10.max_abs, 1e-3);
    EXPECT_LE(d50.max_abs, 1e-3);
    EXPECT_LE(d50.max_excess, 1e-12) << "50 Hz gave more coverage than 1 Hz";
    EXPECT_LE(d10.max_excess, 1e-12) << "10 Hz gave more coverage than 1 Hz";
    std::printf("[ MEASURE  ] straight leg: max |E50-E1| = %.3g, max |E10-E1| = %.3g, max (E50-E1) "
                "= %.3g over %zu cells\n",
                d50.max_abs, d10.max_abs, d50.max_excess, d50.cells_seen);
}

// GIVEN a gently curving leg with quadratically growing covariance
// WHEN sampled at 1, 10 and 50 Hz (untabled looks, as above) THEN the maps
//      agree within 1e-3 per cell.
TEST(PassPingRate, CurvingLegQuadraticCovarianceIsRateIndependent) {
    Fixture f;
    const Leg L = curving_leg();
    Grid g1 = apply_pass(f, sample_leg(L, 1.0), nullptr, false);
    Grid g10 = apply_pass(f, sample_leg(L, 10.0), nullptr, false);
    Grid g50 = apply_pass(f, sample_leg(L, 50.0), nullptr, false);
    const MapDiff d10 = compare_means(g10.get(), g50.get());
    const MapDiff d1 = compare_means(g1.get(), g50.get());
    EXPECT_GT(d1.cells_seen, 10000u);
    EXPECT_LE(d1.max_abs, 1e-3);
    EXPECT_LE(d10.max_abs, 1e-3);
    std::printf("[ MEASURE  ] curving leg: max |E1-E50| = %.3g, max |E10-E50| = %.3g\n", d1.max_abs,
                d10.max_abs);
}

// GIVEN the two legs, each with a second overlapping pass 25 m away
// WHEN applied to the fixed-point grid (with and without look tables) and to
//      the double-precision reference grid
// THEN every cell's q16 miss >= the reference miss at every level, both looked
//      at the same cells; untabled, the E[W] loss is at most 1 q16 step per
//      look; tabled, the loss integrated over the map is at most look.h's
//      estimate of (dmu / 2 + 0.4 ds) of E[W] x metre of leg per pass.
TEST(PassReference, FixedPointNeverAboveReferenceGrid) {
    Fixture f;
    for (const Leg &L : {straight_leg(), curving_leg()})
        for (const bool tabled : {false, true}) {
            const cov_lookmodel_t *lm = tabled ? f.lm.get() : f.untabled.get();
            const auto s = sample_leg(L, 10.0);
            cov_pass_stats_t st{}, rst{};
            Grid g = apply_pass(f, s, &st, tabled);
            cov_refgrid_t *r = nullptr;
            ASSERT_EQ(cov_refgrid_create(&f.cfg, &r), COV_OK);
            RefGrid ref(r);
            ASSERT_EQ(cov_refgrid_pass_apply(ref.get(), lm, s.data(), s.size(), &rst), COV_OK);
            // and a second, overlapping pass on both
            Leg L2 = L;
            L2.y0_m += 25.0;
            const auto s2 = sample_leg(L2, 10.0);
            ASSERT_EQ(cov_pass_apply(g.get(), lm, s2.data(), s2.size(), nullptr), COV_OK);
            ASSERT_EQ(cov_refgrid_pass_apply(ref.get(), lm, s2.data(), s2.size(), nullptr), COV_OK);
            EXPECT_TRUE(GridNotAboveRef(g.get(), ref.get())) << (tabled ? "tabled" : "untabled");
            // the reference counts every look with any miss below 1; the fixed-point
            // grid skips looks whose every level rounds up to M = 1 (tail looks)
            EXPECT_LE(st.cells_looked, rst.cells_looked);
            EXPECT_GT(st.cells_looked, rst.cells_looked * 8 / 10);
            double worst = 0.0, sum = 0.0;
            for (int32_t iy = 0; iy < 400; iy++)
                for (int32_t ix = 0; ix < 400; ix++) {
                    const double *m = cov_refgrid_cell(ref.get(), ix, iy);
                    const double loss = cov_histd_mean(&f.lv, m) - cell_mean(g.get(), ix, iy);
                    worst = std::max(worst, loss);
                    sum += loss;
                }
            const double area = f.cfg.cell_m * f.cfg.cell_m, leg_m = L.speed_mps * L.duration_s;
            const double estimate =
                2.0 * leg_m *
                (0.5 / COV_LOOK_TABLE_MU_BINS_PER_M + 0.4 / COV_LOOK_TABLE_SIGMA_BINS_PER_M);
            if (tabled)
                EXPECT_LE(sum * area, estimate) << "table loss beyond its estimate";
            else
                EXPECT_LE(worst, 2.0 * 0.5 / 65536.0 * 1.01)
                    << "q16 loss vs reference beyond 1 step per look";
            std::printf("[ MEASURE  ] %s, 2 passes: E[W] loss vs reference grid max %.3g, "
                        "integrated %.3g m^2 (estimate %.3g)\n",
                        tabled ? "tabled" : "untabled", worst, sum * area, estimate);
        }
}

// A visitor counting looks per cell.
struct CountCtx {
    std::vector<int> n;
    int32_t w = 0;
    size_t total = 0;
};
int count_visit(void *vctx, int32_t ix, int32_t iy, double mu, double sigma) {
    auto *c = static_cast<CountCtx *>(vctx);
    if (!std::isfinite(mu) || !(sigma >= 0.0))
        return 1;
    c->n[(size_t)iy * (size_t)c->w + (size_t)ix]++;
    c->total++;
    return 0;
}

// GIVEN a pass sampled at 50 Hz WHEN traversed THEN no cell is visited twice
// (one look per cell per pass), and apply's stats match the traversal.
TEST(PassTraverse, OneLookPerCellPerPass) {
    Fixture f;
    for (const Leg &L : {straight_leg(), curving_leg()}) {
        const auto s = sample_leg(L, 50.0);
        CountCtx c;
        c.w = f.cfg.width_cells;
        c.n.assign((size_t)f.cfg.width_cells * (size_t)f.cfg.height_cells, 0);
        ASSERT_EQ(cov_pass_traverse(&f.cfg, cov_curve_reach_m(f.curve.get()), s.data(), s.size(),
                                    count_visit, &c),
                  COV_OK);
        EXPECT_EQ(*std::max_element(c.n.begin(), c.n.end()), 1);
        cov_pass_stats_t st{};
        Grid g = apply_pass(f, s, &st);
        EXPECT_LE(st.cells_looked, c.total);
        EXPECT_GT(st.cells_looked, c.total / 2);
        size_t stamped = 0;
        for (int32_t ty = 0; ty < cov_grid_tiles_y(g.get()); ty++)
            for (int32_t tx = 0; tx < cov_grid_tiles_x(g.get()); tx++)
                stamped += cov_grid_tile_generation(g.get(), tx, ty) > 0;
        EXPECT_EQ(st.tiles_touched, stamped);
        EXPECT_LE(stamped, cov_grid_tiles_allocated(g.get()));
        // a visitor that stops makes traverse report COV_ENOMEM
        auto stop = [](void *, int32_t, int32_t, double, double) -> int { return 1; };
        EXPECT_EQ(cov_pass_traverse(&f.cfg, 50.0, s.data(), s.size(), stop, nullptr), COV_ENOMEM);
    }
}

// GIVEN a big grid and one pass in its south-west corner
// WHEN applied THEN only tiles within the swath (reach + 6 sigma + slack of
//      the leg) are allocated, a far tile stays NULL, and memory grows by
//      exactly the allocated tiles.
TEST(PassSparse, UntouchedTilesAreNotAllocated) {
    Fixture f;
    f.cfg = grid_config(0.0, 0.0, 0.5, 4000, 4000, f.lv); // 2 km x 2 km, 125 x 125 tiles
    Grid g = make_grid(f.cfg);
    const size_t empty = cov_grid_memory_bytes(g.get());
    const Leg L = straight_leg(); // y = 100, x in [20, 170]
    const auto s = sample_leg(L, 10.0);
    ASSERT_EQ(cov_pass_apply(g.get(), f.lm.get(), s.data(), s.size(), nullptr), COV_OK);
    double smax = 0.0;
    for (const auto &p : s)
        smax =
            std::max(smax, std::sqrt(std::max(p.cov_xx_m2, p.cov_yy_m2) + std::fabs(p.cov_xy_m2)));
    const double half = cov_curve_reach_m(f.curve.get()) + COV_LOOK_TAIL_SIGMAS * smax + 1.0;
    const double tile_m = COV_TILE_SIDE * 0.5;
    size_t cur = 0, n = 0;
    int32_t tx, ty;
    while (cov_grid_next_tile(g.get(), &cur, &tx, &ty)) {
        n++;
        // distance from the tile's rectangle to the leg's segment (axis-aligned here)
        const double x0 = tx * tile_m, x1 = x0 + tile_m, y0 = ty * tile_m, y1 = y0 + tile_m;
        const double dy = std::max({0.0, y0 - L.y0_m, L.y0_m - y1});
        const double dx = std::max({0.0, x0 - (L.x0_m + 150.0), L.x0_m - x1});
        EXPECT_LE(dy, half) << "tile (" << tx << "," << ty << ") allocated outside the swath";
        EXPECT_LE(dx, 0.5) << "tile (" << tx << "," << ty << ") allocated beyond the leg's ends";
    }
    EXPECT_EQ(n, cov_grid_tiles_allocated(g.get()));
    EXPECT_GT(n, 0u);
    EXPECT_LE(n, 12u * 10u)
        << "a 150 m leg with a ~130 m swath touches at most ~ (150/16+2) x (130/16+2) tiles";
    EXPECT_EQ(cov_grid_tile(g.get(), 100, 100), nullptr);
    EXPECT_EQ(cov_grid_tile(g.get(), 124, 124), nullptr);
    EXPECT_EQ(cov_grid_memory_bytes(g.get()), empty + n * cov_grid_tile_bytes(g.get()));
}

// GIVEN a pass far outside the grid (1e10 m away, finite coordinates)
// WHEN applied THEN it returns promptly, COV_OK, and nothing changes.
TEST(PassSparse, FarAwayPassTouchesNothing) {
    Fixture f;
    Grid g = make_grid(f.cfg);
    for (double off : {1e10, -1e10}) {
        Leg L = straight_leg();
        L.x0_m += off;
        auto s = sample_leg(L, 1.0);
        ASSERT_EQ(cov_pass_apply(g.get(), f.lm.get(), s.data(), s.size(), nullptr), COV_OK);
        L = straight_leg();
        L.y0_m += off;
        s = sample_leg(L, 1.0);
        ASSERT_EQ(cov_pass_apply(g.get(), f.lm.get(), s.data(), s.size(), nullptr), COV_OK);
    }
    EXPECT_EQ(cov_grid_tiles_allocated(g.get()), 0u);
    EXPECT_EQ(cov_grid_generation(g.get()), 0u);
}

// GIVEN a map with one pass on it and each kind of bad pose sample (NaN/inf in
// every field, negative variance, covariance not PSD, time going backwards),
// and a look model with other levels
// WHEN the next pass is applied THEN COV_EINVAL, validate names the sample,
//      and the grid is byte-identical (equal to a clone, same generation, no
//      new tile).
TEST(PassBadInput, RejectedAndMapUnchanged) {
    Fixture f;
    Grid g = make_grid(f.cfg);
    const auto good = sample_leg(straight_leg(), 2.0);
    ASSERT_EQ(cov_pass_apply(g.get(), f.lm.get(), good.data(), good.size(), nullptr), COV_OK);
    Grid before = clone(g.get());
    const uint64_t gen = cov_grid_generation(g.get());
    const size_t tiles = cov_grid_tiles_allocated(g.get());
    Leg L2 = straight_leg();
    L2.y0_m = 160.0; // would touch new tiles
    const auto base = sample_leg(L2, 2.0);
    const size_t bad_i = 57;
    struct Mut {
        const char *what;
        void (*fn)(cov_pose_sample_t &);
    };
    const Mut muts[] = {
        {"NaN x", [](cov_pose_sample_t &p) { p.x_m = NAN; }},
        {"inf x", [](cov_pose_sample_t &p) { p.x_m = INFINITY; }},
        {"NaN y", [](cov_pose_sample_t &p) { p.y_m = NAN; }},
        {"-inf y", [](cov_pose_sample_t &p) { p.y_m = -INFINITY; }},
        {"NaN heading", [](cov_pose_sample_t &p) { p.heading_rad = NAN; }},
        {"inf heading", [](cov_pose_sample_t &p) { p.heading_rad = INFINITY; }},
        {"NaN xx", [](cov_pose_sample_t &p) { p.cov_xx_m2 = NAN; }},
        {"inf xx", [](cov_pose_sample_t &p) { p.cov_xx_m2 = INFINITY; }},
        {"NaN xy", [](cov_pose_sample_t &p) { p.cov_xy_m2 = NAN; }},
        {"inf xy", [](cov_pose_sample_t &p) { p.cov_xy_m2 = INFINITY; }},
        {"NaN yy", [](cov_pose_sample_t &p) { p.cov_yy_m2 = NAN; }},
        {"inf yy", [](cov_pose_sample_t &p) { p.cov_yy_m2 = INFINITY; }},
        {"negative xx", [](cov_pose_sample_t &p) { p.cov_xx_m2 = -0.01; }},
        {"negative yy", [](cov_pose_sample_t &p) { p.cov_yy_m2 = -1e-6; }},
        {"not PSD (xy^2 > xx*yy)",
         [](cov_pose_sample_t &p) {
             p.cov_xx_m2 = 1.0;
             p.cov_yy_m2 = 1.0;
             p.cov_xy_m2 = 1.01;
         }},
        {"not PSD, negative xy",
         [](cov_pose_sample_t &p) {
             p.cov_xx_m2 = 0.5;
             p.cov_yy_m2 = 2.0;
             p.cov_xy_m2 = -1.001;
         }},
        {"not PSD, zero diagonal",
         [](cov_pose_sample_t &p) {
             p.cov_xx_m2 = 0.0;
             p.cov_yy_m2 = 1.0;
             p.cov_xy_m2 = 0.1;
         }},
        {"time backwards", [](cov_pose_sample_t &p) { p.utime -= 600000; }},
    };
    for (const Mut &m : muts) {
        auto s = base;
        m.fn(s[bad_i]);
        size_t idx = 9999;
        EXPECT_EQ(cov_pass_validate(s.data(), s.size(), &idx), COV_EINVAL) << m.what;
        EXPECT_EQ(idx, bad_i) << m.what;
        cov_pass_stats_t st{};
        EXPECT_EQ(cov_pass_apply(g.get(), f.lm.get(), s.data(), s.size(), &st), COV_EINVAL)
            << m.what;
        EXPECT_TRUE(GridUnchanged(g.get(), before.get(), gen, tiles,
                                  std::string("cov_pass_apply with ") + m.what));
        double eer = -1.0;
        EXPECT_EQ(cov_eer_pass(g.get(), f.lm.get(), s.data(), s.size(), nullptr, &eer), COV_EINVAL)
            << m.what;
        EXPECT_EQ(eer, -1.0);
        cov_refgrid_t *r = nullptr;
        ASSERT_EQ(cov_refgrid_create(&f.cfg, &r), COV_OK);
        RefGrid ref(r);
        EXPECT_EQ(cov_refgrid_pass_apply(ref.get(), f.lm.get(), s.data(), s.size(), nullptr),
                  COV_EINVAL)
            << m.what;
        auto visit = [](void *, int32_t, int32_t, double, double) -> int { return 0; };
        EXPECT_EQ(cov_pass_traverse(&f.cfg, 50.0, s.data(), s.size(), visit, nullptr), COV_EINVAL)
            << m.what;
    }
    // PSD on the boundary (singular) and equal times are fine
    auto s = base;
    s[bad_i].cov_xx_m2 = 1.0;
    s[bad_i].cov_yy_m2 = 4.0;
    s[bad_i].cov_xy_m2 = 2.0;
    s[bad_i + 1].utime = s[bad_i].utime;
    EXPECT_EQ(cov_pass_validate(s.data(), s.size(), nullptr), COV_OK);
    // level mismatch
    LookModel other = make_lookmodel(f.curve.get(), default_levels(16));
    EXPECT_EQ(cov_pass_apply(g.get(), other.get(), base.data(), base.size(), nullptr), COV_EINVAL);
    EXPECT_TRUE(
        GridUnchanged(g.get(), before.get(), gen, tiles, "cov_pass_apply with other levels"));
    EXPECT_EQ(cov_pass_apply(nullptr, f.lm.get(), base.data(), base.size(), nullptr), COV_EINVAL);
    EXPECT_EQ(cov_pass_apply(g.get(), nullptr, base.data(), base.size(), nullptr), COV_EINVAL);
    EXPECT_EQ(cov_pass_apply(g.get(), f.lm.get(), nullptr, 5, nullptr), COV_EINVAL);
    EXPECT_TRUE(GridUnchanged(g.get(), before.get(), gen, tiles, "cov_pass_apply with NULLs"));
    // fewer than 2 samples: nothing happens, not an error
    EXPECT_EQ(cov_pass_apply(g.get(), f.lm.get(), base.data(), 1, nullptr), COV_OK);
    EXPECT_TRUE(GridUnchanged(g.get(), before.get(), gen, tiles, "cov_pass_apply with 1 sample"));
}

// GIVEN the same pass applied twice WHEN compared with one application THEN
// the second application fuses a second look (more coverage, never less), and
// the map still never exceeds the reference that also saw two looks.
TEST(PassFusion, SecondPassAddsCoverage) {
    Fixture f;
    const auto s = sample_leg(straight_leg(), 5.0);
    Grid once = apply_pass(f, s);
    Grid twice = apply_pass(f, s);
    ASSERT_EQ(cov_pass_apply(twice.get(), f.lm.get(), s.data(), s.size(), nullptr), COV_OK);
    const MapDiff d = compare_means(twice.get(), once.get());
    EXPECT_GT(d.max_abs, 1e-3) << "a second look must add coverage somewhere";
    const MapDiff back = compare_means(once.get(), twice.get());
    EXPECT_LE(back.max_excess, 0.0) << "a second look removed coverage";
}

// The exact kernel, from pass.h's definition and nothing of pass.c's
// traversal: every cell of the grid, row-major, looked at a(c) = u . (c - p0)
// with the pose interpolated between the kept samples bracketing it, visited
// when |mu| <= reach + 6 sigma, given the table-read look of its exact
// (mu, sigma) (cov_look_miss_q16_table) through cov_grid_cell_mut, after every
// visited cell's tile is reserved. The doubles are computed in pass.c's order,
// so that the comparison can be bit for bit. (For legs whose headings stay
// within 75 deg of their axis, where the kernel's bands leave nothing out.)
struct ExactKernel {
    cov_grid_t *g;
    const cov_lookmodel_t *lm;
    size_t looked = 0;
};

double wrap_pi_ref(double a) {
    a = std::fmod(a + M_PI, 2.0 * M_PI);
    if (a < 0.0)
        a += 2.0 * M_PI;
    return a - M_PI;
}

// Visit every looked cell: fn(ix, iy, mu, sigma) in row-major order.
template <class Fn>
void exact_looks(const cov_grid_config_t &cfg, double reach,
                 const std::vector<cov_pose_sample_t> &s, Fn fn) {
    cov_pass_axis_t ax{};
    ASSERT_EQ(cov_pass_axis_from_samples(s.data(), s.size(), &ax), COV_OK);
    std::vector<size_t> keep;
    std::vector<double> a;
    for (size_t i = 0; i < s.size(); i++) {
        const double ai = cov_pass_along_m(&ax, s[i].x_m, s[i].y_m);
        if (!a.empty() && !(ai > a.back()))
            continue;
        keep.push_back(i);
        a.push_back(ai);
    }
    for (int32_t iy = 0; iy < cfg.height_cells; iy++)
        for (int32_t ix = 0; ix < cfg.width_cells; ix++) {
            const double xc = cfg.origin_x_m + (ix + 0.5) * cfg.cell_m;
            const double yc = cfg.origin_y_m + (iy + 0.5) * cfg.cell_m;
            const double ac = ax.ux * (xc - ax.x0_m) + ax.uy * (yc - ax.y0_m);
            if (ac < a.front() || !(ac < a.back()))
                continue;
            const size_t j = std::upper_bound(a.begin(), a.end(), ac) - a.begin() - 1;
            const cov_pose_sample_t &p = s[keep[j]], &q = s[keep[j + 1]];
            const double t = (ac - a[j]) * (1.0 / (a[j + 1] - a[j]));
            const double px = p.x_m + t * (q.x_m - p.x_m), py = p.y_m + t * (q.y_m - p.y_m);
            const double psi = p.heading_rad + t * wrap_pi_ref(q.heading_rad - p.heading_rad);
            const double sxx = p.cov_xx_m2 + t * (q.cov_xx_m2 - p.cov_xx_m2);
            const double sxy = p.cov_xy_m2 + t * (q.cov_xy_m2 - p.cov_xy_m2);
            const double syy = p.cov_yy_m2 + t * (q.cov_yy_m2 - p.cov_yy_m2);
            const double nx = std::cos(psi), ny = -std::sin(psi);
            const double mu = nx * (xc - px) + ny * (yc - py);
            const double var = nx * nx * sxx + 2.0 * nx * ny * sxy + ny * ny * syy;
            const double sigma = var > 0.0 ? std::sqrt(var) : 0.0;
            if (std::fabs(mu) > reach + COV_LOOK_TAIL_SIGMAS * sigma)
                continue;
            fn(ix, iy, mu, sigma);
        }
}

void exact_kernel_apply(ExactKernel &k, double reach, const std::vector<cov_pose_sample_t> &s) {
    const cov_grid_config_t &cfg = *cov_grid_config(k.g);
    exact_looks(cfg, reach, s, [&](int32_t ix, int32_t iy, double, double) {
        cov_grid_tile_reserve(k.g, ix / COV_TILE_SIDE, iy / COV_TILE_SIDE);
    });
    exact_looks(cfg, reach, s, [&](int32_t ix, int32_t iy, double mu, double sigma) {
        cov_q16_t look[COV_K_MAX];
        ASSERT_EQ(cov_look_miss_q16_table(k.lm, mu, sigma, look), COV_OK);
        if (look[0] == COV_Q16_ONE)
            return;
        cov_hist_fuse(cfg.levels.k, cov_grid_cell_mut(k.g, ix, iy), look);
        k.looked++;
    });
}

// Byte-identical grids: the same tiles, values, tile stamps and generation.
::testing::AssertionResult same_grid(const cov_grid_t *a, const cov_grid_t *b) {
    if (cov_grid_generation(a) != cov_grid_generation(b))
        return ::testing::AssertionFailure()
               << "generation " << cov_grid_generation(a) << " != " << cov_grid_generation(b);
    if (cov_grid_tiles_allocated(a) != cov_grid_tiles_allocated(b))
        return ::testing::AssertionFailure() << "tiles allocated differ";
    const size_t bytes = COV_TILE_SIDE * COV_TILE_SIDE * cov_grid_config(a)->levels.k * 2;
    size_t cur = 0;
    int32_t tx, ty;
    while (cov_grid_next_tile(a, &cur, &tx, &ty)) {
        const cov_q16_t *ta = cov_grid_tile(a, tx, ty), *tb = cov_grid_tile(b, tx, ty);
        if (!tb || std::memcmp(ta, tb, bytes) != 0)
            return ::testing::AssertionFailure() << "tile (" << tx << ", " << ty << ") differs";
        if (cov_grid_tile_generation(a, tx, ty) != cov_grid_tile_generation(b, tx, ty))
            return ::testing::AssertionFailure() << "tile (" << tx << ", " << ty << ") stamp";
    }
    return ::testing::AssertionSuccess();
}

// A random leg for the kernel test: headings with per-sample noise (as an
// EKF's), a turn or none, positions on the 1/16 m lattice of the table's mu
// bins or anywhere, and sigmas from below the table's rows to above them.
std::vector<cov_pose_sample_t> kernel_leg(std::mt19937_64 &rng, int i) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Leg L;
    L.x0_m = 40.0 + 120.0 * u(rng);
    L.y0_m = 40.0 + 120.0 * u(rng);
    if (i % 2 == 0) { // on the lattice: mu often exactly on a bin edge
        L.x0_m = std::round(L.x0_m * 16.0) / 16.0;
        L.y0_m = std::round(L.y0_m * 16.0) / 16.0;
    }
    L.heading0_rad = (i / 24 == 1) ? 2.0 * M_PI * u(rng) : (M_PI / 2) * (i % 4);
    const double turns[] = {0.0, 1e-9, 0.2 * M_PI / 180.0, 1.0 * M_PI / 180.0}; // <= 60 deg
    L.turn_rate_radps = turns[(i / 2) % 4];
    L.duration_s = 60.0;
    const double s0 = (i % 5 == 0) ? 0.01 : 0.05 + 2.0 * u(rng);
    const double q = (i % 5 == 4) ? 30.0 : 0.05 * u(rng);
    L.cov = CovProfile{s0, 0.3 * s0 * (u(rng) - 0.5), s0, q, 0.2 * q * (u(rng) - 0.5), q, false};
    // a sample every 30 s: up to 30 deg a segment, beyond the polynomial normal
    auto s = sample_leg(L, (i % 7 == 3) ? 1.0 / 30.0 : 2.0);
    // heading noise: none, an EKF's, or a few ulps (mu a hair off a bin edge)
    const double noises[] = {0.0, 1e-3, 1e-14};
    const double noise = noises[(i / 8) % 3];
    for (auto &p : s)
        p.heading_rad += noise * (u(rng) - 0.5);
    return s;
}

// GIVEN 48 seeded random legs (lattice-aligned and free positions, straight,
//       turning and noisy headings, segments of up to 30 deg, sigma from
//       0.1 m to beyond the table's 32 m), each applied on top of the
//       previous one's map
// WHEN the pass kernel (cov_pass_apply: local bands, the fast look with its
//      bounds, pass_look.h; tile runs; the SSE2 fuse) and the exact kernel
//      above (every cell of the grid) apply them to two grids
// THEN the grids are byte-identical after every leg: values, tile stamps and
//      generation, and the kernel's cells_looked equals the exact count.
TEST(PassKernel, FastLookIsTheExactLookBitForBit) {
    Fixture f;
    std::mt19937_64 rng(20261224);
    Grid fast = make_grid(f.cfg), exact = make_grid(f.cfg);
    size_t looked = 0;
    for (int i = 0; i < 48; i++) {
        const auto s = kernel_leg(rng, i);
        cov_pass_stats_t st{};
        ASSERT_EQ(cov_pass_apply(fast.get(), f.lm.get(), s.data(), s.size(), &st), COV_OK);
        ExactKernel k{exact.get(), f.lm.get()};
        exact_kernel_apply(k, cov_curve_reach_m(f.curve.get()), s);
        EXPECT_EQ(st.cells_looked, k.looked) << "leg " << i;
        ASSERT_TRUE(same_grid(fast.get(), exact.get())) << "leg " << i;
        looked += k.looked;
    }
    EXPECT_GT(looked, 500000u) << "the legs must look at many cells";
}

// GIVEN 10^6 seeded random cells (a quarter under the sanitizers) (headings up to +-20 rad, on
// multiples of
//       pi/2 or anywhere; heading changes from 0 to the polynomial's 0.5 rad;
//       offsets up to 150 m; covariances from 1e-4 to 1600 m^2)
// WHEN the fast look (pass_look.h) and the exact look compute (mu, var)
// THEN the fast values are within their bounds of the exact ones at every
//      cell, exactly equal with the bounds 0 when the heading does not change,
//      the bounds are tight enough to decide nearly every cell (e_mu <= 1e-9
//      (|A| + |B|), 1e-13 for heading changes up to 0.05 rad), and they are
//      exercised: the values differ at many cells.
TEST(PassKernel, FastLookBoundsHold) {
    std::mt19937_64 rng(16);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    size_t differ = 0, fast = 0;
    double worst_mu = 0.0, worst_var = 0.0, loosest = 0.0, loosest_small = 0.0;
    const int n = static_cast<int>(1000000 * kHeavyScale);
    for (int i = 0; i < n; i++) {
        cov_probe_cell_t c{};
        c.psi_p_rad = (i % 3 == 0) ? (M_PI / 2) * (i % 13 - 6) : 40.0 * (u(rng) - 0.5);
        c.dpsi_rad = (i % 5 == 0) ? 0.0 : (u(rng) - 0.5) * std::pow(10.0, -10.0 * u(rng));
        c.t = u(rng);
        c.a_m = 300.0 * (u(rng) - 0.5);
        c.b_m = 300.0 * (u(rng) - 0.5);
        const double sx = std::pow(10.0, 2.0 - 4.0 * u(rng)),
                     sy = std::pow(10.0, 2.0 - 4.0 * u(rng));
        const double rho = 1.8 * (u(rng) - 0.5);
        c.sxx_m2 = sx * sx;
        c.syy_m2 = sy * sy;
        c.sxy_m2 = rho * sx * sy;
        cov_probe_look_t r{};
        if (!cov_probe_fast_look(&c, &r))
            continue;
        fast++;
        ASSERT_TRUE(r.exact_same) << "the kernel's exact look changed at case " << i;
        const double dmu = std::fabs(r.mu_fast - r.mu_exact),
                     dv = std::fabs(r.var_fast - r.var_exact);
        ASSERT_LE(dmu, r.e_mu) << "mu bound broken at case " << i;
        ASSERT_LE(dv, r.e_v) << "var bound broken at case " << i;
        if (c.dpsi_rad == 0.0) {
            ASSERT_EQ(r.e_mu, 0.0);
            ASSERT_EQ(r.mu_fast, r.mu_exact) << "case " << i;
            ASSERT_EQ(r.var_fast, r.var_exact) << "case " << i;
        }
        differ += (dmu > 0.0 || dv > 0.0);
        const double ab = std::fabs(c.a_m) + std::fabs(c.b_m);
        worst_mu = std::max(worst_mu, dmu / ab);
        worst_var = std::max(worst_var, dv / (c.sxx_m2 + 2 * std::fabs(c.sxy_m2) + c.syy_m2));
        loosest = std::max(loosest, r.e_mu / ab);
        if (std::fabs(c.dpsi_rad) <= 0.05) // an EKF's heading change between samples
            loosest_small = std::max(loosest_small, r.e_mu / ab);
    }
    std::printf("fast looks %zu, differing %zu; worst |dmu|/(|A|+|B|) %.3g, |dvar|/S %.3g; "
                "largest e_mu/(|A|+|B|) %.3g (%.3g for |dpsi| <= 0.05)\n",
                fast, differ, worst_mu, worst_var, loosest, loosest_small);
    EXPECT_GT(fast, 0.99 * n) << "every heading change here is within the polynomial's range";
    EXPECT_GT(differ, 0.1 * n) << "the bounds must be exercised";
    EXPECT_LE(loosest, 1e-9) << "bounds this loose would send many cells to the exact look";
    EXPECT_LE(loosest_small, 1e-13) << "small heading changes must have bounds near rounding";
}

// GIVEN every q16 value a against 1028 values b (the four extremes and 1024
//       seeded random ones), packed 16 levels to a cell as the kernel fuses them
// WHEN fused by the kernel's fuse (SSE2 on x86-64) and the plain C loop
// THEN they agree bit for bit (2^26 pairs), for K = 16 and for K = 13 (a tail).
TEST(PassKernel, FuseSse2IsPlainC) {
    std::mt19937_64 rng(7);
    std::vector<cov_q16_t> bs = {0, 1, 65534, 65535};
    for (int i = 0; i < 1024; i++)
        bs.push_back(static_cast<cov_q16_t>(rng() & 0xFFFFu));
    size_t pairs = 0;
    for (int K : {16, 13}) {
        for (size_t bi = 0; bi < bs.size(); bi++) {
            for (uint32_t a0 = 0; a0 < 65536u; a0 += 16) {
                cov_q16_t cell[16], ref[16], look[16];
                for (int k = 0; k < 16; k++) {
                    cell[k] = ref[k] = static_cast<cov_q16_t>(a0 + k);
                    look[k] = bs[(bi + k) % bs.size()];
                }
                cov_probe_fuse(K, cell, look, 0);
                cov_probe_fuse(K, ref, look, 1);
                ASSERT_EQ(std::memcmp(cell, ref, sizeof cell), 0) << "a0 " << a0 << " b " << bs[bi];
                pairs += static_cast<size_t>(K);
            }
        }
    }
    EXPECT_GT(pairs, size_t{1} << 26);
}

} // namespace
