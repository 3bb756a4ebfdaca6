// The pass scorer's along-track sampling ([plan] max_scan_rows): a leg that
// fits reads every row (the scores of no limit, bit for bit); a longer one
// reads every n-th row, and its scores stay close to every row's.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "leg_geometry.hpp"
#include "pass_scorer.hpp"
#include "plan_fixture.hpp"

using plan_test::config;
using plan_test::fly;
using plan_test::make_maps;
using plan_test::Maps;

namespace {

// Every candidate d = 10, 12, ..., 110 m heading north, strip x in (d - 30, d - 10].
std::vector<cov::PassScore> score_all(cov::PassScorer *sc, const cov_grid_t *g) {
    std::vector<cov::PassScore> out;
    for (double d = 10; d <= 110; d += 2) {
        cov::PassScore s;
        EXPECT_TRUE(sc->score(g, d, true, d - 30, d - 10, &s)) << d;
        out.push_back(s);
    }
    return out;
}

struct Scored {
    int stride = 0;
    std::vector<cov::PassScore> s;
    bool low = false;
    double y_lo = 0, y_hi = 0;
};

// A scorer with max_scan_rows on the map: its stride, every candidate's
// score, and the low rows of the strip x in [10, 30] m.
Scored run(const Maps &m, int max_scan_rows) {
    cov::PlanConfig p = config();
    p.max_scan_rows = max_scan_rows;
    const plan_test::Box box(p);
    cov::PassScorer sc(p, m.c, box.ws.get(), box.legs);
    Scored r;
    EXPECT_TRUE(sc.prepare(m.g));
    sc.begin_decision(m.g);
    r.stride = sc.row_stride();
    r.s = score_all(&sc, m.g);
    r.low = sc.low_rows(m.g, 10, 30, p.objective.w_avg, &r.y_lo, &r.y_hi);
    return r;
}

// A map with a full pass at x = 20 m and a pass at x = 60 m over the
// southern half only: the candidates' strips vary along the leg.
void half_covered(Maps *m) {
    make_maps(m, config());
    fly(m, 20, true, -10, 90, 1.5);
    fly(m, 60, true, -10, 40, 1.5);
}

} // namespace

TEST(ScorerStride, ALegThatFitsReadsEveryRowAndScoresAsNoLimit) {
    // GIVEN the fixture's legs of 100 m (200 rows at 0.5 m) on a half-covered map
    Maps m;
    half_covered(&m);
    // WHEN one scorer has no row limit and one a limit of exactly 200 rows
    const Scored all = run(m, 0), fit = run(m, 200);
    // THEN both read every row and every score is the same, bit for bit
    EXPECT_EQ(all.stride, 1);
    EXPECT_EQ(fit.stride, 1);
    ASSERT_EQ(all.s.size(), fit.s.size());
    for (size_t i = 0; i < all.s.size(); i++) {
        EXPECT_EQ(all.s[i].benefit_bits, fit.s[i].benefit_bits) << i;
        EXPECT_EQ(all.s[i].area_mean, fit.s[i].area_mean) << i;
    }
    EXPECT_EQ(all.y_lo, fit.y_lo);
    EXPECT_EQ(all.y_hi, fit.y_hi);
}

TEST(ScorerStride, ALongerLegReadsEveryFourthRowAndScoresCloseToEveryRow) {
    // GIVEN the same map
    Maps m;
    half_covered(&m);
    // WHEN a scorer may read 50 rows of the 200
    const Scored all = run(m, 0), few = run(m, 50);
    // THEN it reads every 4th
    EXPECT_EQ(few.stride, 4);
    ASSERT_EQ(all.s.size(), few.s.size());
    double worst_area = 0, worst_b = 0;
    size_t best_all = 0, best_few = 0;
    for (size_t i = 0; i < all.s.size(); i++) {
        worst_area = std::max(worst_area, std::fabs(all.s[i].area_mean - few.s[i].area_mean));
        worst_b = std::max(worst_b, std::fabs(all.s[i].benefit_bits - few.s[i].benefit_bits) /
                                        std::max(all.s[i].benefit_bits, 1.0));
        if (all.s[i].benefit_bits > all.s[best_all].benefit_bits)
            best_all = i;
        if (few.s[i].benefit_bits > few.s[best_few].benefit_bits)
            best_few = i;
    }
    std::printf("stride 4: worst |area mean| difference %.5f, worst B difference %.4f of B, "
                "best candidate %zu vs %zu\n",
                worst_area, worst_b, best_few, best_all);
    // AND the strips' predicted means (the left side of (33)) differ by less
    // than 0.001, the benefits by less than 1 %, and the best candidate by
    // B is within one candidate step (2 m) of every row's
    EXPECT_LT(worst_area, 0.001);
    EXPECT_LT(worst_b, 0.01);
    EXPECT_LE(std::abs(static_cast<long>(best_few) - static_cast<long>(best_all)), 1);
    // AND the low rows it reports hold every row's low rows (a partial leg
    // over them flies no less of the gap)
    ASSERT_TRUE(all.low);
    ASSERT_TRUE(few.low);
    EXPECT_LE(few.y_lo, all.y_lo);
    EXPECT_GE(few.y_hi, all.y_hi);
}
