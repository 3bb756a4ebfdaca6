// covplan core: B(d) vs brute force, the no-gap constraint (33), gap
// revisits, the stopping rules, the baselines.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <vector>

#include "cov/common/core_status.hpp"

#include "plan_fixture.hpp"

using plan_test::config;
using plan_test::fly;
using plan_test::make_maps;
using plan_test::Maps;

namespace {
// the workspace of p rasterised on g's geometry
cov::RegionPtr workspace_region(const cov::PlanConfig &p, const cov_grid_t *g) {
    cov_workspace_t *ws = nullptr;
    EXPECT_EQ(cov_workspace_create(p.workspace_xy_m.data(), 4, &ws), COV_OK);
    cov::WorkspacePtr wsp(ws);
    cov_region_t *reg = nullptr;
    EXPECT_EQ(cov_region_create(cov_grid_config(g), ws, &reg), COV_OK);
    return cov::RegionPtr(reg);
}
} // namespace

TEST(PlanCore, BenefitMatchesBruteForce) {
    // GIVEN a map with one earlier pass and a planner evaluating every row
    cov::PlanConfig p = config();
    Maps m;
    make_maps(&m, p);
    fly(&m, 20, true, -10, 90, 1.5);
    auto plan = cov::PlanCore::create(p);
    ASSERT_TRUE(plan);
    for (double d : {10.25, 37.75, 60.25}) {
        double B = 0, area = 0, n = 0;
        ASSERT_TRUE(plan->evaluate(m.g, d, true, &B, &area, &n));
        // WHEN B(d) is computed cell by cell with cov_eer_cell
        cov::RegionPtr region = workspace_region(p, m.g);
        const cov_region_t *reg = region.get();
        const cov_grid_config_t *gc = cov_grid_config(m.g);
        const double ys = -p.run_in_m, ye = 80 + p.run_in_m, L = ye - ys;
        double brute = 0;
        for (int iy = 0; iy < gc->height_cells; iy++)
            for (int ix = 0; ix < gc->width_cells; ix++) {
                if (!cov_region_contains_cell(reg, ix, iy))
                    continue;
                double x, y;
                cov_grid_cell_center(m.g, ix, iy, &x, &y);
                if (y < ys || y >= ye)
                    continue;
                const int band = std::min(7, std::max(0, static_cast<int>((y - ys) / L * 8)));
                const double sigma = plan->sigma_at((band + 0.5) * L / 8);
                const double mu = x - d;
                if (std::fabs(mu) > cov_curve_reach_m(m.c) + 3 * plan->sigma_at(L) + 0.5)
                    continue;
                double e = 0;
                ASSERT_EQ(cov_eer_cell(m.lm, cov_grid_cell(m.g, ix, iy), mu, sigma, &e), COV_OK);
                brute += e;
            }
        // THEN both agree (summation order only)
        EXPECT_NEAR(B, brute, 1e-6 * brute + 1e-9) << "d = " << d;
        EXPECT_GT(B, 100.0);
    }
}

TEST(PlanCore, CriteriaRefreshedBetweenDecisionsChangeNoDecision) {
    // GIVEN two equal maps and two planners; one map's criteria are refreshed
    // after every track (as a shell does at each status when its mirror keeps
    // tiles compressed), the other's only at the decisions
    cov::PlanConfig p = config();
    Maps a, b;
    make_maps(&a, p);
    make_maps(&b, p);
    auto pa = cov::PlanCore::create(p), pb = cov::PlanCore::create(p);
    ASSERT_TRUE(pa && pb);
    pb->refresh(b.g);
    double vy = -p.run_in_m;
    int decisions = 0;
    for (int k = 0; k < 12; k++) {
        // WHEN both decide after the same tracks
        const cov::PlanDecision da = pa->decide(a.g, 0, vy), db = pb->decide(b.g, 0, vy);
        decisions++;
        // THEN the decisions are the same, the criteria bit for bit
        EXPECT_EQ(da.offset_m, db.offset_m);
        EXPECT_EQ(da.start_y_m, db.start_y_m);
        EXPECT_EQ(da.end_y_m, db.end_y_m);
        EXPECT_EQ(da.reason, db.reason);
        EXPECT_EQ(da.criteria.mean, db.criteria.mean);
        EXPECT_EQ(da.criteria.frac16, db.criteria.frac16);
        EXPECT_EQ(da.confident_mean, db.confident_mean);
        ASSERT_EQ(da.done, db.done);
        // AND the refreshed planner's decision evaluated no tile again
        EXPECT_EQ(pb->criteria_tiles_recomputed(), 0u) << "decision " << k;
        if (k > 0) {
            EXPECT_GT(pa->criteria_tiles_recomputed(), 0u) << "decision " << k;
        }
        if (da.done)
            break;
        const bool north = da.end_y_m > da.start_y_m;
        const double y0 = std::min(da.start_y_m, da.end_y_m),
                     y1 = std::max(da.start_y_m, da.end_y_m);
        fly(&a, da.offset_m, north, y0, y1, p.sigma0_m);
        fly(&b, da.offset_m, north, y0, y1, p.sigma0_m);
        pb->refresh(b.g);
        vy = da.end_y_m;
    }
    EXPECT_GE(decisions, 4);
}

TEST(PlanCore, EverySweepTrackMeetsTheNoGapConstraint) {
    // GIVEN an empty map and the adaptive planner; each chosen track is flown exactly
    cov::PlanConfig p = config();
    Maps m;
    make_maps(&m, p);
    auto plan = cov::PlanCore::create(p);
    ASSERT_TRUE(plan);
    double vy = -p.run_in_m;
    int sweeps = 0;
    for (int k = 0; k < 12; k++) {
        cov::PlanDecision d = plan->decide(m.g, 0, vy);
        if (d.done)
            break;
        // THEN a sweep track's predicted strip behind it meets w_avg (eq. 33)
        if (d.reason.rfind("sweep:", 0) == 0) {
            EXPECT_GE(d.predicted_area_mean, p.objective.w_avg) << d.reason;
            sweeps++;
        }
        fly(&m, d.offset_m, d.end_y_m > d.start_y_m,
            d.start_y_m < d.end_y_m ? d.start_y_m : d.end_y_m,
            d.start_y_m < d.end_y_m ? d.end_y_m : d.start_y_m, p.sigma0_m);
        vy = d.end_y_m;
    }
    EXPECT_GE(sweeps, 3);
    // AND flying them exactly reaches the objective
    cov::PlanDecision last = plan->decide(m.g, 0, vy);
    EXPECT_TRUE(last.done) << last.reason;
    EXPECT_TRUE(last.objective_met);
    EXPECT_GT(last.criteria.mean, p.objective.w_avg);
}

TEST(PlanCore, AGapLeftByDriftIsRevisited) {
    // GIVEN the first two tracks, the second of which drifted 14 m east of its line
    cov::PlanConfig p = config();
    Maps m;
    make_maps(&m, p);
    auto plan = cov::PlanCore::create(p);
    ASSERT_TRUE(plan);
    cov::PlanDecision d0 = plan->decide(m.g, 0, -p.run_in_m);
    ASSERT_FALSE(d0.done);
    fly(&m, d0.offset_m, true, -10, 90, 1.5);
    cov::PlanDecision d1 = plan->decide(m.g, 0, 90);
    ASSERT_FALSE(d1.done);
    fly(&m, d1.offset_m + 14.0, false, -10, 90, 1.5);
    cov::PlanDecision d2 = plan->decide(m.g, 0, -10);
    if (d2.reason.rfind("gap revisit", 0) != 0) { // the gap may be found one track later
        fly(&m, d2.offset_m, true, -10, 90, 1.5);
        d2 = plan->decide(m.g, 0, 90);
    }
    // THEN the planner goes back to the gap between the two
    ASSERT_EQ(d2.reason.rfind("gap revisit", 0), 0u) << d2.reason;
    EXPECT_GT(d2.predicted_area_mean, p.objective.w_avg - 0.05);
}

TEST(PlanCore, StopsExactlyWhenCriterion17Holds) {
    // GIVEN a map whose workspace mean is set cell by cell just below, then just above w_avg
    cov::PlanConfig p = config();
    p.workspace_xy_m = {0, 0, 10, 0, 10, 10, 0, 10}; // 400 cells
    Maps m;
    make_maps(&m, p);
    auto plan = cov::PlanCore::create(p);
    ASSERT_TRUE(plan);
    const cov_grid_config_t *gc = cov_grid_config(m.g);
    const int K = gc->levels.k;
    std::vector<cov_q16_t> certain(static_cast<size_t>(K), 0); // every level reached
    int32_t ix0, iy0;
    ASSERT_EQ(cov_grid_locate(m.g, 0.25, 0.25, &ix0, &iy0), COV_OK);
    const double full = cov_hist_mean(&gc->levels, certain.data());
    // n certain cells of 400: mean = (n full + (400 - n) 0.5) / 400
    const int n_below =
        static_cast<int>(std::floor((p.objective.w_avg - 0.5) / (full - 0.5) * 400));
    int set = 0;
    for (int j = 0; j < 20 && set < n_below; j++)
        for (int i = 0; i < 20 && set < n_below; i++, set++)
            std::copy(certain.begin(), certain.end(), cov_grid_cell_mut(m.g, ix0 + i, iy0 + j));
    cov::PlanDecision below = plan->decide(m.g, 0, 0);
    EXPECT_LE(below.criteria.mean, p.objective.w_avg);
    EXPECT_FALSE(below.criteria.met17);
    EXPECT_FALSE(below.done) << below.reason;
    // WHEN one more cell is certain
    std::copy(certain.begin(), certain.end(),
              cov_grid_cell_mut(m.g, ix0 + set % 20, iy0 + set / 20));
    cov::PlanDecision above = plan->decide(m.g, 0, 0);
    // THEN (17) holds and the planner stops
    EXPECT_GT(above.criteria.mean, p.objective.w_avg);
    EXPECT_TRUE(above.done);
    EXPECT_TRUE(above.objective_met);
    // AND the confident bound is never above the expectation
    EXPECT_LE(above.confident_mean, above.criteria.mean + 1e-12);
}

TEST(PlanCore, LawnmowerSpacingMeetsTheObjectiveWhenFollowedExactly) {
    // GIVEN the lawnmower baseline flown exactly (no drift)
    cov::PlanConfig p = config();
    p.planner = cov::PlannerKind::kLawnmower;
    Maps m;
    make_maps(&m, p);
    auto plan = cov::PlanCore::create(p);
    ASSERT_TRUE(plan);
    EXPECT_GT(plan->lawnmower_spacing_m(), plan->overlap_spacing_m());
    int n = 0;
    for (; n < 50; n++) {
        cov::PlanDecision d = plan->decide(m.g, 0, -10);
        if (d.done)
            break;
        fly(&m, d.offset_m, true, -10, 90, 0.0);
    }
    EXPECT_EQ(n, static_cast<int>(std::ceil(120.0 / plan->lawnmower_spacing_m() - 1e-9)) + 1);
    // THEN the desired coverage reaches w_avg
    cov::PlanDecision end = plan->decide(m.g, 0, -10);
    EXPECT_TRUE(end.done);
    EXPECT_GT(end.criteria.mean, p.objective.w_avg);
}

TEST(PlanCore, BadConfigIsRefusedWithTheKeyNamed) {
    cov::PlanConfig p = config();
    p.confidence = 1.5;
    // THEN construction throws ConfigError naming the key, then the curve
    auto message_of = [](const cov::PlanConfig &c) {
        try {
            cov::PlanCore::create(c);
        } catch (const cov::ConfigError &e) {
            return std::string(e.what());
        }
        return std::string("(accepted)");
    };
    EXPECT_NE(message_of(p).find("confidence"), std::string::npos) << message_of(p);
    p = config();
    p.curve = "no-such-seabed";
    EXPECT_NE(message_of(p).find("no-such-seabed"), std::string::npos) << message_of(p);
}

namespace {
bool same_bits(double a, double b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}
} // namespace

TEST(PlanCore, DecisionCriteriaAreTheFullEvaluationsBitForBit) {
    // GIVEN the adaptive planner deciding on a map that its tracks, flown
    //       exactly, change; between decisions a tile is sometimes dropped (a
    //       fold), and every third decision is asked about a copy of the map
    //       (another grid: the per-tile cache must not reuse its parts)
    cov::PlanConfig p = config();
    Maps m;
    make_maps(&m, p);
    auto plan = cov::PlanCore::create(p);
    ASSERT_TRUE(plan);
    cov::RegionPtr region = workspace_region(p, m.g);
    ASSERT_TRUE(region);
    double vy = -p.run_in_m;
    int decisions = 0;
    for (int k = 0; k < 10; k++) {
        cov_grid_t *copy = nullptr;
        ASSERT_EQ(cov_grid_clone(m.g, &copy), COV_OK);
        cov::GridPtr other(copy);
        const cov_grid_t *map = k % 3 == 2 ? other.get() : m.g;
        // WHEN the planner decides
        const cov::PlanDecision d = plan->decide(map, 0, vy);
        // THEN its criteria and confident mean are the full evaluation's doubles
        cov_criteria_t full{};
        double conf = 0;
        ASSERT_EQ(cov_criteria_eval(map, region.get(), &p.objective, &full), COV_OK);
        ASSERT_EQ(cov_criteria_confident_mean(map, region.get(), 1.0 - p.confidence, &conf),
                  COV_OK);
        EXPECT_TRUE(same_bits(d.criteria.mean, full.mean)) << "decision " << k;
        EXPECT_TRUE(same_bits(d.criteria.frac16, full.frac16)) << "decision " << k;
        EXPECT_EQ(d.criteria.cells_seen, full.cells_seen) << "decision " << k;
        EXPECT_TRUE(same_bits(d.confident_mean, conf)) << "decision " << k;
        decisions++;
        if (d.done)
            break;
        fly(&m, d.offset_m, d.end_y_m > d.start_y_m, std::min(d.start_y_m, d.end_y_m),
            std::max(d.start_y_m, d.end_y_m), p.sigma0_m);
        if (k % 2 == 1) {
            ASSERT_EQ(cov_grid_tile_drop(m.g, 3 + k, 4), COV_OK); // a fold took a tile back
        }
        vy = d.end_y_m;
    }
    EXPECT_GE(decisions, 5);
}
