// covplan in the survey frame (issue 15, "any leg direction"): legs at a
// configured heading are parallel to it and clipped to the workspace; over a
// non-convex L with a keep-out hole every leg stays inside the polygon and out
// of the hole except its run-in, the sweep meets the no-gap constraint (33) in
// the map it leaves, and the stop rule counts no keep-out cell.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "leg_clipper.hpp"
#include "plan_fixture.hpp"

using plan_test::config;
using plan_test::make_maps;
using plan_test::Maps;

namespace {

constexpr double kDeg = M_PI / 180.0;

// an L (120 m x 40 m foot, 50 m x 40 m upright) with a 40 m x 22 m hole in its foot
const std::vector<double> kL = {0, 0, 120, 0, 120, 40, 50, 40, 50, 80, 0, 80};
const std::vector<double> kHole = {64, 8, 104, 8, 104, 30, 64, 30};
constexpr double kLArea = 120 * 40 + 50 * 40 - 40 * 22; // m^2

// fly the decided leg exactly, at any heading, with cross-track std sigma
void fly_leg(Maps *m, const cov::PlanDecision &d, double sigma) {
    std::vector<cov_pose_sample_t> s;
    const double heading = std::atan2(d.end_x_m - d.start_x_m, d.end_y_m - d.start_y_m);
    for (int i = 0; i <= 400; i++) {
        const double f = i / 400.0;
        cov_pose_sample_t p{};
        p.utime = i * 250000;
        p.x_m = d.start_x_m + f * (d.end_x_m - d.start_x_m);
        p.y_m = d.start_y_m + f * (d.end_y_m - d.start_y_m);
        p.heading_rad = heading;
        p.cov_xx_m2 = p.cov_yy_m2 = sigma * sigma;
        s.push_back(p);
    }
    ASSERT_EQ(cov_pass_apply(m->g, m->lm, s.data(), s.size(), nullptr), COV_OK);
}

// the leg's direction as an axis in [0, 180) deg
double axis_deg(const cov::PlanDecision &d) {
    double a = std::atan2(d.end_x_m - d.start_x_m, d.end_y_m - d.start_y_m) / kDeg;
    a = std::fmod(a + 360.0, 180.0);
    return a >= 180.0 - 1e-9 ? a - 180.0 : a;
}

struct Ws {
    cov_workspace_t *w = nullptr;
    Ws(const std::vector<double> &outer, const std::vector<std::vector<double>> &holes) {
        EXPECT_EQ(cov_workspace_create(outer.data(), outer.size() / 2, &w), COV_OK);
        for (const auto &h : holes)
            EXPECT_EQ(cov_workspace_add_hole(w, h.data(), h.size() / 2), COV_OK);
    }
    ~Ws() { cov_workspace_destroy(w); }
};

// Every point of the leg (sampled each 0.1 m) inside the workspace, or within
// run_in_m of a point of the leg inside it; *outside_m receives the longest
// run outside (m).
testing::AssertionResult inside_but_run_in(const cov_workspace_t *ws, const cov::PlanDecision &d,
                                           double run_in_m, double *outside_m) {
    const double len = std::hypot(d.end_x_m - d.start_x_m, d.end_y_m - d.start_y_m);
    const int n = static_cast<int>(len / 0.1) + 1;
    std::vector<double> in_at; // along-leg positions inside
    std::vector<bool> in(static_cast<size_t>(n + 1));
    for (int i = 0; i <= n; i++) {
        const double f = static_cast<double>(i) / n;
        in[static_cast<size_t>(i)] =
            cov_workspace_contains(ws, d.start_x_m + f * (d.end_x_m - d.start_x_m),
                                   d.start_y_m + f * (d.end_y_m - d.start_y_m)) == 1;
        if (in[static_cast<size_t>(i)])
            in_at.push_back(f * len);
    }
    if (in_at.empty())
        return testing::AssertionFailure() << "no point of the leg is inside the workspace";
    double run = 0, longest = 0;
    for (int i = 0; i <= n; i++) {
        const double s = static_cast<double>(i) / n * len;
        run = in[static_cast<size_t>(i)] ? 0 : run + len / n;
        longest = std::max(longest, run);
        double nearest = INFINITY;
        for (double t : in_at)
            nearest = std::min(nearest, std::fabs(t - s));
        if (nearest > run_in_m + 0.2)
            return testing::AssertionFailure()
                   << "the point " << s << " m along the leg is " << nearest
                   << " m from the workspace along it (run-in " << run_in_m << " m)";
    }
    *outside_m = longest;
    return testing::AssertionSuccess();
}

// the mean of the map over the workspace cells with survey cross-track c in
// (c0, c1] for legs at heading_rad
double strip_mean(const Maps &m, const cov_workspace_t *ws, double heading_rad, double c0,
                  double c1) {
    const cov_grid_config_t *g = cov_grid_config(m.g);
    const cov_survey_frame_t f{0, 0, heading_rad};
    double sum = 0, n = 0;
    for (int32_t iy = 0; iy < g->height_cells; iy++)
        for (int32_t ix = 0; ix < g->width_cells; ix++) {
            const double x = g->origin_x_m + (ix + 0.5) * g->cell_m;
            const double y = g->origin_y_m + (iy + 0.5) * g->cell_m;
            double s = 0, c = 0;
            cov_survey_from_local(&f, x, y, &s, &c);
            if (!(c > c0 && c <= c1) || !cov_workspace_contains(ws, x, y))
                continue;
            const cov_q16_t *q = cov_grid_cell(m.g, ix, iy);
            sum += q ? cov_hist_mean(&g->levels, q) : 0.5;
            n += 1;
        }
    return n > 0 ? sum / n : 1.0;
}

} // namespace

TEST(PlanGeometry, LegsAtAConfiguredHeadingAreParallelToItAndClippedToTheRectangle) {
    // GIVEN the 120 m x 80 m rectangle, legs at 37 deg, the lawnmower
    cov::PlanConfig p = config();
    p.planner = cov::PlannerKind::kLawnmower;
    p.survey_heading_rad = 37 * kDeg;
    Maps m;
    make_maps(&m, p);
    auto plan = cov::PlanCore::create(p);
    const Ws ws(p.workspace_xy_m, {});
    const cov_survey_frame_t frame{0, 0, 37 * kDeg};
    const double reach = cov_curve_reach_m(m.c);
    // WHEN every leg is planned and flown
    double vx = 0, vy = 0, prev_offset = NAN;
    int legs = 0, edge_lines = 0;
    for (int k = 0; k < 40; k++) {
        const cov::PlanDecision d = plan->decide(m.g, vx, vy);
        if (d.done)
            break;
        legs++;
        // THEN it runs at 37 deg (either way) ...
        EXPECT_NEAR(axis_deg(d), 37.0, 1e-9) << "leg " << k;
        // ... at the lawnmower spacing from the last (the last line: on the far edge) ...
        if (!std::isnan(prev_offset)) {
            EXPECT_LE(d.offset_m - prev_offset, plan->lawnmower_spacing_m() + 1e-9) << k;
            EXPECT_GT(d.offset_m - prev_offset, 0.0) << k;
        }
        prev_offset = d.offset_m;
        double s0 = 0, c0 = 0, s1 = 0, c1 = 0;
        cov_survey_from_local(&frame, d.start_x_m, d.start_y_m, &s0, &c0);
        cov_survey_from_local(&frame, d.end_x_m, d.end_y_m, &s1, &c1);
        EXPECT_NEAR(c0, d.offset_m, 1e-9);
        EXPECT_NEAR(c1, d.offset_m, 1e-9);
        // ... and its ends are run_in_m beyond where its line crosses the rectangle
        // (not its bounding box) ...
        cov_leg_segment_t seg[4];
        size_t n = 0;
        ASSERT_EQ(cov_leg_clip(ws.w, &frame, d.offset_m, seg, 4, &n), COV_OK);
        double lo = INFINITY, hi = -INFINITY;
        if (n == 1) {
            lo = seg[0].s0_m;
            hi = seg[0].s1_m;
        } else { // ... or, for a line through a corner only, where the rectangle is within reach
            ASSERT_EQ(n, 0u) << "a rectangle cuts a line once";
            edge_lines++;
            for (double x = 0; x <= 120; x += 0.1)
                for (double y = 0; y <= 80; y += 0.1) {
                    double s = 0, c = 0;
                    cov_survey_from_local(&frame, x, y, &s, &c);
                    if (std::fabs(c - d.offset_m) <= reach) {
                        lo = std::min(lo, s);
                        hi = std::max(hi, s);
                    }
                }
        }
        const double tol = n == 1 ? 1e-9 : 0.5; // the reach search samples lines 0.5 m apart
        EXPECT_NEAR(std::min(s0, s1), lo - p.run_in_m, tol) << "leg " << k;
        EXPECT_NEAR(std::max(s0, s1), hi + p.run_in_m, tol) << "leg " << k;
        fly_leg(&m, d, p.sigma0_m);
        vx = d.end_x_m;
        vy = d.end_y_m;
    }
    // AND the lines cross the whole rectangle: its width across 37 deg over the spacing
    const double width = 120 * std::cos(37 * kDeg) + 80 * std::sin(37 * kDeg);
    std::printf("37 deg lawnmower: %d legs (%d through a corner only), width %.1f m, spacing "
                "%.1f m\n",
                legs, edge_lines, width, plan->lawnmower_spacing_m());
    EXPECT_EQ(legs, static_cast<int>(std::ceil(width / plan->lawnmower_spacing_m() - 1e-9)) + 1);
}

TEST(PlanGeometry, AnLWithAHoleIsSurveyedInsideItWithTurnedLegsAndNoGap) {
    // GIVEN the L with a keep-out hole, legs at 37 deg, the adaptive planner,
    // each leg flown exactly (sigma0)
    cov::PlanConfig p = config();
    p.workspace_xy_m = kL;
    p.holes_xy_m = {kHole};
    p.survey_heading_rad = 37 * kDeg;
    Maps m;
    make_maps(&m, p);
    auto plan = cov::PlanCore::create(p);
    const Ws ws(kL, {kHole});
    double vx = 0, vy = 0, front = -INFINITY, worst_strip = 1, worst_outside = 0;
    int sweeps = 0, pieces = 0, k = 0;
    bool sweep = false; // a sweep line whose strip is still to be checked
    double sweep_to = 0;
    std::string sweep_reason;
    cov::PlanDecision d;
    for (; k < 60; k++) {
        d = plan->decide(m.g, vx, vy);
        if (k == 0) { // THEN the stop rule's cells are the L's less the hole's (0.5 m cells)
            ASSERT_NE(plan->region(), nullptr);
            EXPECT_NEAR(cov_region_cells(plan->region()), kLArea / 0.25, 0.01 * kLArea / 0.25);
        }
        if (d.done)
            break;
        // THEN the leg runs at 37 deg, inside the L and outside the hole but for its run-in
        EXPECT_NEAR(axis_deg(d), 37.0, 1e-9) << d.reason;
        double outside = 0;
        EXPECT_TRUE(inside_but_run_in(ws.w, d, p.run_in_m, &outside)) << d.reason;
        worst_outside = std::max(worst_outside, outside);
        const bool next_piece = d.reason.find("next piece") != std::string::npos;
        pieces += next_piece;
        // AND a sweep line, once all its pieces are flown, leaves its strip at w_avg,
        // as predicted (33) and in the map
        if (!next_piece && sweep) {
            const double now = strip_mean(m, ws.w, p.survey_heading_rad, front, sweep_to);
            worst_strip = std::min(worst_strip, now);
            EXPECT_GE(now, p.objective.w_avg) << sweep_reason;
            front = sweep_to;
            sweep = false;
        }
        fly_leg(&m, d, p.sigma0_m);
        if (d.reason.rfind("sweep:", 0) == 0) {
            EXPECT_GE(d.predicted_area_mean, p.objective.w_avg) << d.reason;
            sweep = true;
            sweep_to = d.offset_m - plan->behind_m();
            sweep_reason = d.reason;
            sweeps++;
        }
        vx = d.end_x_m;
        vy = d.end_y_m;
    }
    std::printf("L with a hole at 37 deg: %d tracks (%d sweeps, %d second pieces), worst swept "
                "strip %.4f, longest run outside %.1f m, final mean %.4f\n",
                k, sweeps, pieces, worst_strip, worst_outside, d.criteria.mean);
    EXPECT_GE(sweeps, 3);
    EXPECT_GE(pieces, 1) << "no line was cut by the hole or the notch";
    // AND the mission stops with criterion (17) met over the L less the hole
    EXPECT_TRUE(d.done && d.objective_met) << d.reason;
    EXPECT_GT(d.criteria.mean, p.objective.w_avg);
}

TEST(PlanGeometry, TheLongAxisOfTheDefaultBoxIsEastWestAndHeadingZeroIsTheLocalFrame) {
    // GIVEN the default 300 m x 200 m box WHEN its long axis is asked THEN it is
    // east-west (90 deg): the shipped config, which gives no survey_heading_deg,
    // flies east-west legs; and with survey_heading_deg = 0 (the paper's
    // north-south tracks, test/data/covreplay.toml) the legs are the local frame's
    const Ws ws({0, 0, 300, 0, 300, 200, 0, 200}, {});
    double axis = 0;
    ASSERT_EQ(cov_workspace_long_axis(ws.w, &axis, nullptr), COV_OK);
    EXPECT_NEAR(axis, 90 * kDeg, 1e-12);
    const cov::LegGeometry legs = cov::LegGeometry::of_workspace(ws.w, 0.0, 20.0);
    EXPECT_EQ(legs.xmin_m(), 0.0);
    EXPECT_EQ(legs.xmax_m(), 300.0);
    EXPECT_EQ(legs.south_end_m(), -20.0);
    EXPECT_EQ(legs.north_end_m(), 220.0);
    const cov::LegClipper clip(legs, ws.w, 40.0);
    const cov::LegSpan line = clip.line_span(151.25);
    EXPECT_EQ(line.y0_m, -20.0);
    EXPECT_EQ(line.y1_m, 220.0);
    const std::vector<cov::LegSpan> one = clip.pieces(151.25, line);
    ASSERT_EQ(one.size(), 1u);
    EXPECT_EQ(one[0].y0_m, -20.0);
    EXPECT_EQ(one[0].y1_m, 220.0);
}
