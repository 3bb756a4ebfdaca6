// planner_adaptive.cpp - see planner_adaptive.hpp.
#include "planner_adaptive.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace cov {

double no_gap_behind_m(const cov_curve_t *curve, double w_avg, double sigma0_m) {
    const double reach = cov_curve_reach_m(curve);
    double r_in = 0;
    for (double y = 0; y <= reach; y += 0.05)
        if (cov_curve_eval(curve, y) >= w_avg) {
            r_in = y;
            break;
        }
    return r_in + 2.0 * sigma0_m;
}

namespace {

const char *phase_name(AdaptivePlanner::Phase p) {
    switch (p) {
    case AdaptivePlanner::Phase::kGapRevisit:
        return "gap revisit";
    case AdaptivePlanner::Phase::kSweep:
        return "sweep";
    case AdaptivePlanner::Phase::kSweepRelaxed:
        return "sweep (33 relaxed)";
    case AdaptivePlanner::Phase::kCleanup:
        return "cleanup";
    }
    return "?";
}

} // namespace

AdaptivePlanner::AdaptivePlanner(const PlanContext &ctx)
    : Planner(ctx), reach_m_(cov_curve_reach_m(ctx.curve)) {}

bool AdaptivePlanner::score(const cov_grid_t *map, double d_m, bool north, PassScore *out) {
    if (!ctx_.scorer.prepare(map))
        return false;
    const Strip a = sweep_strip(d_m);
    return ctx_.scorer.score(map, d_m, north, a.x_from_m, a.x_to_m, out);
}

Strip AdaptivePlanner::sweep_strip(double d_m) const {
    // eastward: x in (frontier - behind, d - behind]; westward the mirror image
    const double d = LegGeometry::snap_m(ctx_.scorer.grid(), d_m);
    Strip a;
    if (dir_ > 0) {
        a.x_from_m = have_frontier_ ? frontier_ - ctx_.behind_m : -INFINITY;
        a.x_to_m = d - ctx_.behind_m;
    } else {
        a.x_from_m = d + ctx_.behind_m;
        a.x_to_m = have_frontier_ ? frontier_ + ctx_.behind_m : INFINITY;
    }
    return a;
}

void AdaptivePlanner::choose_direction(double vehicle_x_m) {
    // sweep from the edge nearer the vehicle at the first decision: the transit
    // to the first leg is then the shortest (from the far edge it costs the
    // workspace's width, measured 180 m on the default box along its long axis)
    if (dir_set_)
        return;
    dir_set_ = true;
    const double mid = 0.5 * (ctx_.legs.xmin_m() + ctx_.legs.xmax_m());
    dir_ = std::isfinite(vehicle_x_m) && vehicle_x_m > mid ? -1 : 1;
}

namespace {
/// a within line (a partial leg lies on its line's span); line if they miss
LegSpan within(const LegSpan &a, const LegSpan &line) {
    const LegSpan s{std::max(a.y0_m, line.y0_m), std::min(a.y1_m, line.y1_m)};
    return s.y1_m > s.y0_m ? s : line;
}
} // namespace

LegSpan AdaptivePlanner::span_for(Round *r, double d_m, Strip *a) const {
    const LegGeometry &legs = ctx_.legs;
    const LegSpan line = ctx_.clip.line_span(d_m); // the full leg clipped to the workspace
    if (!ctx_.cfg.partial_legs)
        return line;
    if (r->phase == Phase::kGapRevisit) {
        if (!r->gap_rows)
            return line;
        a->y_from_m = r->gap_y0;
        a->y_to_m = r->gap_y1;
        return within(legs.span_over(r->gap_y0, r->gap_y1), line);
    }
    if (r->phase != Phase::kCleanup)
        return line;
    double y0 = 0, y1 = 0;
    if (!ctx_.scorer.low_rows(r->map, d_m - reach_m_, d_m + reach_m_, ctx_.cfg.objective.w_avg, &y0,
                              &y1))
        return line;
    const LegSpan span = within(legs.span_over(y0, y1), line);
    a->y_from_m = span.y0_m;
    a->y_to_m = span.y1_m;
    return span;
}

AdaptivePlanner::Cand AdaptivePlanner::eval(Round *r, double d_m) {
    Cand c;
    c.d = d_m;
    Strip a;
    if (r->phase == Phase::kGapRevisit) {
        a.x_from_m = r->gap_lo;
        a.x_to_m = r->gap_hi;
    } else {
        a = sweep_strip(d_m);
    }
    c.span = span_for(r, d_m, &a);
    c.north = LegGeometry::heads_north(c.span, r->vehicle.y_m); // from the nearer end
    PassScore s;
    if (ctx_.scorer.score(r->map, d_m, c.north, a, ctx_.clip.pieces(d_m, c.span), &s)) {
        c.B = s.benefit_bits;
        c.area = s.area_mean;
        c.feasible = c.area >= ctx_.cfg.objective.w_avg;
    }
    const PlannedLeg leg = LegGeometry::leg_on(d_m, c.span, c.north);
    const TransitPose start{leg.start_x_m, leg.start_y_m, c.north ? 0.0 : M_PI};
    c.path_m = c.span.length_m() + transit_cost_m(r->vehicle, start, ctx_.cfg.turn_radius_m);
    r->candidates++;
    return c;
}

double AdaptivePlanner::value(const Cand &c, SelectRule rule) {
    return rule == SelectRule::kMaxBenefit ? c.B : c.B / std::max(c.path_m, 1.0);
}

std::vector<AdaptivePlanner::Cand> AdaptivePlanner::eval_all(Round *r,
                                                             const std::vector<double> &offsets) {
    std::vector<Cand> out;
    out.reserve(offsets.size());
    for (double d : offsets)
        out.push_back(eval(r, d));
    return out;
}

bool AdaptivePlanner::find_gap(const cov_grid_t *map, Round *r, double *centre_m) {
    // Per survey-grid column behind the front (dir (x - x_front) <= 0, x the
    // column's centre): the sum and count of the workspace cell means, every
    // second row the scorer reads; 0 and 0 for the columns ahead (no gap there).
    const double x_front = frontier_ - dir_ * ctx_.behind_m;
    const cov_grid_config_t &g = ctx_.scorer.grid();
    std::vector<int32_t> behind;
    for (int32_t ix = 0; ix < g.width_cells; ix++)
        if (dir_ * (g.origin_x_m + (ix + 0.5) * g.cell_m - x_front) <= 0)
            behind.push_back(ix);
    std::vector<double> sum, cnt;
    gap_columns_.sums(map, ctx_.scorer, 2 * ctx_.scorer.row_stride(), behind, &sum, &cnt);
    const double cell = g.cell_m;
    const double low = ctx_.cfg.objective.w_avg - ctx_.cfg.gap_margin;
    int best_len = 0, best_start = -1, run = 0;
    for (int32_t ix = 0; ix < g.width_cells; ix++) {
        const size_t i = static_cast<size_t>(ix);
        const double x = g.origin_x_m + (ix + 0.5) * cell;
        const bool gap = dir_ * (x - x_front) <= 0 && cnt[i] > 0 && sum[i] / cnt[i] < low;
        run = gap ? run + 1 : 0;
        if (run > best_len) {
            best_len = run;
            best_start = ix - run + 1;
        }
    }
    if (!(best_len * cell >= ctx_.cfg.gap_min_width_m))
        return false;
    *centre_m = g.origin_x_m + (best_start + 0.5 * best_len) * cell;
    r->gap_lo = g.origin_x_m + best_start * cell;
    r->gap_hi = r->gap_lo + best_len * cell;
    r->gap_rows = ctx_.cfg.partial_legs &&
                  ctx_.scorer.low_rows(map, r->gap_lo, r->gap_hi, ctx_.cfg.objective.w_avg,
                                       &r->gap_y0, &r->gap_y1);
    return true;
}

namespace {

using Cands = std::vector<AdaptivePlanner::Cand>;

/// The pass that best fills the gap (predicted mean over it), then the larger B.
const AdaptivePlanner::Cand *best_fill(const Cands &cs) {
    const AdaptivePlanner::Cand *best = nullptr;
    for (const auto &c : cs)
        if (c.B > 1e-9 && (!best || c.area > best->area + 1e-9 ||
                           (std::fabs(c.area - best->area) <= 1e-9 && c.B > best->B)))
            best = &c;
    return best;
}

/// No candidate meets (33): the one whose strip comes closest, advancing as
/// little as needed.
const AdaptivePlanner::Cand *closest_to_objective(const Cands &cs) {
    const AdaptivePlanner::Cand *best = nullptr;
    for (const auto &c : cs)
        if (c.B > 1e-9 && (!best || c.area > best->area + 1e-12))
            best = &c;
    return best;
}

} // namespace

const AdaptivePlanner::Cand *AdaptivePlanner::max_value(const std::vector<Cand> &cs,
                                                        bool feasible_only, SelectRule rule) {
    const Cand *best = nullptr;
    for (const auto &c : cs) {
        if (feasible_only && !c.feasible)
            continue;
        if (!best || value(c, rule) > value(*best, rule))
            best = &c;
    }
    return best;
}

const AdaptivePlanner::Cand *AdaptivePlanner::pick(const std::vector<Cand> &cs,
                                                   bool feasible_only) const {
    return max_value(cs, feasible_only, ctx_.cfg.select);
}

const AdaptivePlanner::Cand *AdaptivePlanner::gap_choice(const std::vector<Cand> &cs) const {
    const Cand *fill = ctx_.cfg.select == SelectRule::kPerMetre ? pick(cs, true) : nullptr;
    return fill && fill->B > 1e-9 ? fill : best_fill(cs);
}

const AdaptivePlanner::Cand *AdaptivePlanner::first_choice(Round *r, std::vector<Cand> *cands) {
    const double step = ctx_.cfg.candidate_step_m;
    double lo = 0, hi = 0, centre = 0;
    if (have_frontier_ && !sweep_done_ && find_gap(r->map, r, &centre)) {
        r->phase = Phase::kGapRevisit;
        lo = centre - reach_m_;
        hi = centre + reach_m_;
    } else if (!sweep_done_) {
        r->phase = Phase::kSweep;
        // ahead of the frontier (from the start edge: half a reach outside it)
        const double edge = dir_ > 0 ? ctx_.legs.xmin_m() : ctx_.legs.xmax_m();
        const double near = have_frontier_ ? frontier_ + dir_ * step : edge - dir_ * 0.5 * reach_m_;
        const double far = (have_frontier_ ? frontier_ : edge) + dir_ * 2.0 * reach_m_;
        lo = std::min(near, far);
        hi = std::max(near, far);
    } else {
        return nullptr;
    }
    *cands = eval_all(r, LegGeometry::offsets(ctx_.scorer.grid(), lo, hi, step));
    if (r->phase == Phase::kGapRevisit) {
        const Cand *fill = gap_choice(*cands);
        if (r->gap_rows && !(fill && fill->feasible)) {
            // no partial leg is predicted to fill the gap's rows: the full leg, as
            // before partial legs (a short leg that cannot fill it is flown again
            // and again, measured: 8 revisits of one gap on seed 1004)
            r->gap_rows = false;
            *cands = eval_all(r, LegGeometry::offsets(ctx_.scorer.grid(), lo, hi, step));
            fill = gap_choice(*cands);
        }
        return fill;
    }
    const Cand *best = pick(*cands, true);
    if (!best) {
        best = closest_to_objective(*cands);
        if (best)
            r->phase = Phase::kSweepRelaxed;
    }
    if (!best || best->B <= 1e-9) {
        sweep_done_ = true; // nothing ahead adds information
        return nullptr;
    }
    return best;
}

AdaptivePlanner::Cand AdaptivePlanner::refine(Round *r, const Cand &best) {
    // around the best at cell resolution
    const double step = ctx_.cfg.candidate_step_m;
    const double fine_step = std::max(ctx_.scorer.grid().cell_m, step / 4);
    const std::vector<Cand> fine = eval_all(
        r, LegGeometry::offsets(ctx_.scorer.grid(), best.d - step, best.d + step, fine_step));
    Cand chosen = best;
    const Cand *f = nullptr;
    const SelectRule rule = ctx_.cfg.select;
    switch (r->phase) {
    case Phase::kSweep:
        f = pick(fine, true);
        if (f && value(*f, rule) > value(chosen, rule) &&
            (!have_frontier_ || dir_ * (f->d - frontier_) > 0))
            chosen = *f;
        break;
    case Phase::kCleanup:
        f = pick(fine, false);
        if (f && value(*f, rule) > value(chosen, rule))
            chosen = *f;
        break;
    case Phase::kGapRevisit:
        f = rule == SelectRule::kPerMetre && chosen.feasible ? pick(fine, true) : nullptr;
        if (f && value(*f, rule) > value(chosen, rule))
            chosen = *f;
        if (f)
            break; // per metre among the passes that fill the gap
        for (const auto &c : fine)
            if (c.B > 1e-9 && c.area > chosen.area + 1e-9)
                chosen = c;
        break;
    case Phase::kSweepRelaxed:
        break; // the strip that came closest stands
    }
    return chosen;
}

void AdaptivePlanner::advance_frontier(const Round &r, double d_m) {
    if (r.phase != Phase::kSweep && r.phase != Phase::kSweepRelaxed)
        return;
    frontier_ = d_m;
    have_frontier_ = true;
    const double reached = frontier_ - dir_ * ctx_.behind_m;
    if (dir_ > 0 ? reached >= ctx_.legs.xmax_m() : reached <= ctx_.legs.xmin_m())
        sweep_done_ = true; // the strips reached the far edge
}

std::string AdaptivePlanner::reason(const Round &r, const Cand &c) {
    char buf[200];
    if (r.phase == Phase::kGapRevisit)
        std::snprintf(buf, sizeof buf,
                      "gap revisit: x %.1f..%.1f m, d=%.1f m, predicted gap mean %.4f, B=%.0f bits",
                      r.gap_lo, r.gap_hi, c.d, c.area, c.B);
    else
        std::snprintf(buf, sizeof buf, "%s: max EER d=%.1f m, B=%.0f bits, area-behind mean %.4f",
                      phase_name(r.phase), c.d, c.B, c.area);
    return buf;
}

PlanChoice AdaptivePlanner::decide(const PlanInput &in) {
    PlanChoice out;
    if (in.objective_met) {
        out.done = true;
        out.reason = std::string("objective met (") + stop_rule_name(ctx_.cfg.stop_rule) + ")";
        return out;
    }
    if (in.tracks_planned >= ctx_.cfg.max_tracks) {
        out.done = true;
        out.reason = "max_tracks reached with the objective not met";
        return out;
    }
    Round r;
    r.map = in.map;
    r.vehicle = TransitPose{in.vehicle_x_m, in.vehicle_y_m, in.vehicle_heading_rad};
    choose_direction(in.vehicle_x_m);
    std::vector<Cand> cands;
    const Cand *best = first_choice(&r, &cands);
    if (!best) {
        r.phase = Phase::kCleanup;
        const double step = 2.0 * ctx_.cfg.candidate_step_m;
        cands = eval_all(&r, LegGeometry::offsets(ctx_.scorer.grid(), ctx_.legs.xmin_m(),
                                                  ctx_.legs.xmax_m(), step));
        best = pick(cands, false);
    }
    out.candidates = r.candidates;
    if (!best || best->B <= 1e-9) {
        out.done = true;
        out.reason = "no track can add information; objective not met";
        return out;
    }
    const Cand chosen = refine(&r, *best);
    advance_frontier(r, chosen.d);
    out.offset_m = chosen.d;
    out.has_span = true;
    out.span = chosen.span;
    out.north = chosen.north;
    out.path_m = chosen.path_m;
    out.benefit_bits = chosen.B;
    out.predicted_area_mean = chosen.area;
    out.candidates = r.candidates;
    out.reason = reason(r, chosen);
    const LegSpan line = ctx_.clip.line_span(chosen.d);
    if (chosen.span.y0_m > line.y0_m || chosen.span.y1_m < line.y1_m) {
        char buf[64];
        std::snprintf(buf, sizeof buf, ", partial leg y %.1f..%.1f m", chosen.span.y0_m,
                      chosen.span.y1_m);
        out.reason += buf;
    }
    return out;
}

} // namespace cov
