// The gap search's column sums kept across decisions (gap_columns.hpp): every
// sum equals a row-major loop over the map (the search before the cache), bit
// for bit, and only the columns under changed tiles are summed again.
#include <gtest/gtest.h>

#include <vector>

#include "gap_columns.hpp"
#include "leg_geometry.hpp"
#include "pass_scorer.hpp"
#include "plan_fixture.hpp"

using plan_test::config;
using plan_test::fly;
using plan_test::make_maps;
using plan_test::Maps;

namespace {

// The reference: rows outside, the columns inside, as find_gap summed before.
void reference(const cov_grid_t *map, const cov::PassScorer &sc, int row_step,
               const std::vector<int32_t> &cols, std::vector<double> *sum,
               std::vector<double> *cnt) {
    const cov_grid_config_t &g = sc.grid();
    sum->assign(static_cast<size_t>(g.width_cells), 0.0);
    cnt->assign(static_cast<size_t>(g.width_cells), 0.0);
    for (int32_t iy = 0; iy < g.height_cells; iy += row_step)
        for (int32_t ix : cols) {
            const cov_q16_t *c = nullptr;
            if (!sc.survey_cell(map, ix, iy, &c))
                continue;
            (*sum)[static_cast<size_t>(ix)] += c ? cov_hist_mean(&sc.levels(), c) : 0.5;
            (*cnt)[static_cast<size_t>(ix)] += 1;
        }
}

std::vector<int32_t> every_column(const cov::PassScorer &sc) {
    std::vector<int32_t> cols;
    for (int32_t ix = 0; ix < sc.grid().width_cells; ix++)
        cols.push_back(ix);
    return cols;
}

void expect_reference(cov::GapColumns *gc, const cov_grid_t *map, const cov::PassScorer &sc) {
    const std::vector<int32_t> cols = every_column(sc);
    std::vector<double> sum, cnt, rsum, rcnt;
    gc->sums(map, sc, 2, cols, &sum, &cnt);
    reference(map, sc, 2, cols, &rsum, &rcnt);
    ASSERT_EQ(sum.size(), rsum.size());
    for (size_t i = 0; i < sum.size(); i++) {
        EXPECT_EQ(sum[i], rsum[i]) << i;
        EXPECT_EQ(cnt[i], rcnt[i]) << i;
    }
}

} // namespace

TEST(GapColumns, KeptAcrossDecisionsTheySumAsTheMapAndOnlyChangedColumnsAgain) {
    // GIVEN a map with a pass at x = 20 m and the sums of every column on it
    const cov::PlanConfig p = config();
    Maps m;
    make_maps(&m, p);
    fly(&m, 20, true, -10, 90, 1.5);
    const plan_test::Box box(p);
    cov::PassScorer sc(p, m.c, box.ws.get(), box.legs);
    ASSERT_TRUE(sc.prepare(m.g));
    cov::GapColumns gc;
    expect_reference(&gc, m.g, sc);
    const size_t first = gc.columns_summed();
    EXPECT_EQ(first, static_cast<size_t>(sc.grid().width_cells));
    // WHEN a second pass is flown at x = 90 m and the next decision asks again
    fly(&m, 90, false, -10, 90, 1.5);
    expect_reference(&gc, m.g, sc);
    const size_t second = gc.columns_summed() - first;
    // THEN every sum is the map's (above), and only the columns over the
    // tiles the pass wrote were summed again (its swath and the 16 m tiles)
    EXPECT_GT(second, 100u);
    EXPECT_LT(second, first * 3 / 4);
    // AND asked again on the unchanged map it sums none
    expect_reference(&gc, m.g, sc);
    EXPECT_EQ(gc.columns_summed(), first + second);
    // AND when the grid is overwritten from another (its stamps lower: the
    // reader token is gone) every column is summed again, as the new map
    Maps o;
    make_maps(&o, p);
    fly(&o, 60, true, -10, 90, 1.5);
    ASSERT_EQ(cov_grid_assign(m.g, o.g), COV_OK);
    expect_reference(&gc, m.g, sc);
    EXPECT_EQ(gc.columns_summed(), 2 * first + second);
}
