// covplan partial legs (issue 15 item 1) and the per-metre objective (item 4):
// a gap over part of a column is filled by a partial leg, a partial leg's
// strip A(d) of (33) is only its rows, per_metre prefers the nearer leg.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "dubins.hpp"
#include "leg_geometry.hpp"
#include "pass_scorer.hpp"
#include "plan_fixture.hpp"
#include "planner_adaptive.hpp"
#include "transit_cost.hpp"

using plan_test::config;
using plan_test::fly;
using plan_test::make_maps;
using plan_test::Maps;

namespace {

/// The lowest column mean (workspace rows y in [0, 80)) over columns with
/// centres in [x0, x1]: what the planner's gap search compares with
/// w_avg - gap_margin.
double lowest_column_mean(const Maps &m, double x0, double x1) {
    const cov_grid_config_t *g = cov_grid_config(m.g);
    double lowest = 1.0;
    for (int32_t ix = 0; ix < g->width_cells; ix++) {
        const double x = g->origin_x_m + (ix + 0.5) * g->cell_m;
        if (x < x0 || x > x1)
            continue;
        double sum = 0, n = 0;
        for (int32_t iy = 0; iy < g->height_cells; iy++) {
            const double y = g->origin_y_m + (iy + 0.5) * g->cell_m;
            if (y < 0 || y >= 80)
                continue;
            const cov_q16_t *c = cov_grid_cell(m.g, ix, iy);
            sum += c ? cov_hist_mean(&g->levels, c) : 0.5;
            n += 1;
        }
        lowest = std::min(lowest, sum / n);
    }
    return lowest;
}

/// The mean of the cells with centres in [x0, x1] x [y0, y1).
double strip_mean(const Maps &m, double x0, double x1, double y0, double y1) {
    const cov_grid_config_t *g = cov_grid_config(m.g);
    double sum = 0, n = 0;
    for (int32_t ix = 0; ix < g->width_cells; ix++)
        for (int32_t iy = 0; iy < g->height_cells; iy++) {
            const double x = g->origin_x_m + (ix + 0.5) * g->cell_m;
            const double y = g->origin_y_m + (iy + 0.5) * g->cell_m;
            if (x < x0 || x > x1 || y < y0 || y >= y1)
                continue;
            const cov_q16_t *c = cov_grid_cell(m.g, ix, iy);
            sum += c ? cov_hist_mean(&g->levels, c) : 0.5;
            n += 1;
        }
    return n > 0 ? sum / n : 1.0;
}

/// The x extent of a gap revisit's reason ("gap revisit: x a..b m, ...").
bool gap_x(const std::string &reason, double *x0, double *x1) {
    return std::sscanf(reason.c_str(), "gap revisit: x %lf..%lf", x0, x1) == 2;
}

void fly_leg(Maps *m, const cov::PlanDecision &d, double sigma_m) {
    fly(m, d.offset_m, d.end_y_m > d.start_y_m, std::min(d.start_y_m, d.end_y_m),
        std::max(d.start_y_m, d.end_y_m), sigma_m);
}

} // namespace

TEST(PlanPartial, SpanCoversTheExtentPlusRunInClippedToTheFullLeg) {
    // GIVEN legs over a 0..80 m box with 10 m run-in (full leg -10..90 m)
    const cov::LegGeometry legs(0, 0, 120, 80, 10);
    // WHEN a span is made over 40..60 m, and over more than the box
    const cov::LegSpan s = legs.span_over(40, 60);
    const cov::LegSpan clipped = legs.span_over(-50, 75);
    // THEN it has the run-in at both ends, and is clipped to the full leg
    EXPECT_DOUBLE_EQ(s.y0_m, 30);
    EXPECT_DOUBLE_EQ(s.y1_m, 70);
    EXPECT_DOUBLE_EQ(clipped.y0_m, -10);
    EXPECT_DOUBLE_EQ(clipped.y1_m, 85);
    // AND a leg over it starts at the end nearer the vehicle
    EXPECT_TRUE(cov::LegGeometry::heads_north(s, 0));
    EXPECT_FALSE(cov::LegGeometry::heads_north(s, 90));
    const cov::PlannedLeg l = cov::LegGeometry::leg_on(20, s, false);
    EXPECT_DOUBLE_EQ(l.start_y_m, 70);
    EXPECT_DOUBLE_EQ(l.end_y_m, 30);
}

TEST(PlanPartial, AGapOverPartOfAColumnIsFilledByAPartialLeg) {
    // GIVEN two sweep tracks, the second of which drifted 14 m east over its
    // northern half only (y 40..90): a gap between them north of y = 40
    cov::PlanConfig p = config();
    p.partial_legs = true;
    Maps m;
    make_maps(&m, p);
    auto plan = cov::PlanCore::create(p);
    ASSERT_TRUE(plan);
    const cov::PlanDecision d0 = plan->decide(m.g, 0, -p.run_in_m);
    ASSERT_FALSE(d0.done);
    fly_leg(&m, d0, 1.5);
    const cov::PlanDecision d1 = plan->decide(m.g, 0, 90);
    ASSERT_FALSE(d1.done);
    fly(&m, d1.offset_m, false, -10, 40, 1.5);
    fly(&m, d1.offset_m + 14.0, false, 40, 90, 1.5);
    ASSERT_LT(lowest_column_mean(m, d0.offset_m, d1.offset_m + 14),
              p.objective.w_avg - p.gap_margin); // the gap is there
    // WHEN the planner decides (the gap may be found one track later)
    double vy = -10;
    cov::PlanDecision d2 = plan->decide(m.g, 0, vy);
    if (d2.reason.rfind("gap revisit", 0) != 0) {
        fly_leg(&m, d2, 1.5);
        vy = d2.end_y_m;
        d2 = plan->decide(m.g, 0, vy);
    }
    // THEN it revisits the gap with a leg shorter than a full one that covers
    // the gap's rows (north of y = 40 up to the box's edge), predicted to fill it
    ASSERT_EQ(d2.reason.rfind("gap revisit", 0), 0u) << d2.reason;
    const double y_lo = std::min(d2.start_y_m, d2.end_y_m),
                 y_hi = std::max(d2.start_y_m, d2.end_y_m);
    EXPECT_LT(y_hi - y_lo, 100.0 - 10.0) << d2.reason;
    EXPECT_LE(y_lo, 45.0) << d2.reason;
    EXPECT_GE(y_hi, 80.0) << d2.reason;
    EXPECT_GE(d2.predicted_area_mean, p.objective.w_avg) << d2.reason;
    double gx0 = 0, gx1 = 0;
    ASSERT_TRUE(gap_x(d2.reason, &gx0, &gx1)) << d2.reason;
    ASSERT_LT(strip_mean(m, gx0, gx1, 45, 80), p.objective.w_avg - p.gap_margin);
    // AND flown exactly, it fills the gap's rows as predicted, and the planner
    // sees no gap there any more
    fly_leg(&m, d2, 1.5);
    EXPECT_GE(strip_mean(m, gx0, gx1, 45, 80), p.objective.w_avg);
    const cov::PlanDecision d3 = plan->decide(m.g, 0, d2.end_y_m);
    double hx0 = 0, hx1 = 0;
    if (gap_x(d3.reason, &hx0, &hx1)) {
        EXPECT_TRUE(hx1 <= gx0 || hx0 >= gx1) << d2.reason << " then " << d3.reason;
    }
}

TEST(PlanPartial, APartialLegsStripIsOnlyItsRows) {
    // GIVEN a map with passes at x = 20 and 50 m and a scorer for the
    // 120 x 80 m box (full legs -10..90 m)
    cov::PlanConfig p = config();
    Maps m;
    make_maps(&m, p);
    fly(&m, 20, true, -10, 90, 1.5);
    fly(&m, 50, false, -10, 90, 1.5);
    const plan_test::Box box(p);
    const cov::LegGeometry &legs = box.legs;
    cov::PassScorer sc(p, m.c, box.ws.get(), legs);
    ASSERT_TRUE(sc.prepare(m.g));
    sc.begin_decision(m.g);
    const double d = 35.25;
    auto strip = [](double y0, double y1) {
        cov::Strip a;
        a.x_from_m = 25;
        a.x_to_m = 45;
        a.y_from_m = y0;
        a.y_to_m = y1;
        return a;
    };
    const cov::LegSpan full = legs.full_span(), south{-10, 40}, none{-10, -5};
    // WHEN the strip x in (25, 45] is scored for the full leg, for a partial
    // leg over y -10..40 and for a leg over no workspace row
    cov::PassScore full_lo, part_all, part_lo, none_hi, full_all;
    ASSERT_TRUE(sc.score(m.g, d, true, strip(-INFINITY, 40), full, &full_lo));
    ASSERT_TRUE(sc.score(m.g, d, true, strip(-INFINITY, INFINITY), full, &full_all));
    ASSERT_TRUE(sc.score(m.g, d, true, strip(-INFINITY, INFINITY), south, &part_all));
    ASSERT_TRUE(sc.score(m.g, d, true, strip(-INFINITY, 40), south, &part_lo));
    ASSERT_TRUE(sc.score(m.g, d, true, strip(40, INFINITY), none, &none_hi));
    // THEN on its own rows the partial leg predicts what the full leg does
    EXPECT_NEAR(part_lo.area_mean, full_lo.area_mean, 1e-12);
    // AND over the whole strip it counts the other rows as they are now
    // (the strip (33) judges is what the leg leaves behind: only its rows)
    EXPECT_NEAR(part_all.area_mean * part_all.area_cells,
                part_lo.area_mean * part_lo.area_cells + none_hi.area_mean * none_hi.area_cells,
                1e-6);
    EXPECT_LT(part_all.area_mean, full_all.area_mean - 0.004); // 0.9855 vs 0.9910
    EXPECT_LT(none_hi.area_mean, p.objective.w_avg); // the rows it does not fly stay a gap
    // AND its information is that of its rows only
    EXPECT_GT(part_all.benefit_bits, 0.2 * full_all.benefit_bits);
    EXPECT_LT(part_all.benefit_bits, 0.8 * full_all.benefit_bits);
    EXPECT_DOUBLE_EQ(none_hi.benefit_bits, 0.0);
}

TEST(PlanPartial, TransitCostCountsTheDistanceAndTheTurns) {
    // GIVEN a vehicle at the north end of a leg, heading north, radius 14.3 m
    const double r = 14.3;
    const cov::TransitPose v{0, 90, 0};
    // WHEN the next leg starts 22 m east heading south (a U-turn), straight
    // ahead heading north, or anywhere from an unknown heading
    const double uturn = cov::transit_cost_m(v, {22, 90, M_PI}, r);
    const double ahead = cov::transit_cost_m(v, {0, 130, 0}, r);
    const double unknown = cov::transit_cost_m({0, 90, NAN}, {30, 130, 0}, r);
    // THEN the transit is the shortest Dubins path (dubins.hpp, tested against
    // a brute-force sampler): the U-turn to a line nearer than 2r loops
    // (longer than a half circle of r plus the offset), straight ahead is the
    // distance alone, and an unknown heading starts along the bearing (no
    // first turn: between the distance and the distance plus one turn's arc)
    EXPECT_NEAR(uturn,
                cov::dubins_shortest(cov::Pose2{0, 90, 0}, cov::Pose2{22, 90, M_PI}, r).length_m,
                1e-9);
    EXPECT_GT(uturn, 22 + r * M_PI);
    EXPECT_NEAR(ahead, 40, 1e-9);
    EXPECT_GT(unknown, 50.0);
    EXPECT_LT(unknown, 50 + r * 2.0 * std::atan2(30, 40));
}

TEST(PlanPartial, PerMetrePicksTheNearerOfTwoEqualBenefitLegs) {
    // GIVEN a vehicle at the north end of the leg at x = 0, heading north, and
    // two feasible candidates of equal B: the leg at x = 20 and at x = 100
    const cov::TransitPose v{0, 90, 0};
    const cov::LegSpan span{-10, 90};
    std::vector<cov::AdaptivePlanner::Cand> cands(2);
    const double xs[2] = {100, 20};
    for (int i = 0; i < 2; i++) {
        cands[i].d = xs[i];
        cands[i].B = 5000;
        cands[i].feasible = true;
        cands[i].span = span;
        cands[i].north = false;
        cands[i].path_m = span.length_m() + cov::transit_cost_m(v, {xs[i], 90, M_PI}, 14.3);
    }
    // WHEN the per-metre and the max-benefit rules choose
    const auto *pm = cov::AdaptivePlanner::max_value(cands, true, cov::SelectRule::kPerMetre);
    const auto *mb = cov::AdaptivePlanner::max_value(cands, true, cov::SelectRule::kMaxBenefit);
    // THEN per metre takes the nearer leg, max B the first of equals
    ASSERT_TRUE(pm && mb);
    EXPECT_DOUBLE_EQ(pm->d, 20);
    EXPECT_DOUBLE_EQ(mb->d, 100);
    // AND per metre still takes the nearer one when the far one has a little more B
    cands[0].B = 5500;
    EXPECT_DOUBLE_EQ(cov::AdaptivePlanner::max_value(cands, true, cov::SelectRule::kPerMetre)->d,
                     20);
    EXPECT_DOUBLE_EQ(cov::AdaptivePlanner::max_value(cands, true, cov::SelectRule::kMaxBenefit)->d,
                     100);
}
