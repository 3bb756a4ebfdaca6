// planner_lawnmower.cpp - see planner_lawnmower.hpp.
#include "planner_lawnmower.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace cov {

namespace {

// Mean over one period of an infinite lawnmower with spacing s followed
// exactly (deterministic looks), each cell's value taken at the map level just
// below it, as the map's conservative mean counts it.
double lawnmower_mean(const cov_curve_t *c, double s, const cov_levels_t &lv) {
    const double reach = cov_curve_reach_m(c);
    const int kmax = static_cast<int>(std::ceil(reach / s)) + 1;
    const int n = 400;
    double sum = 0;
    for (int i = 0; i < n; i++) {
        const double x = (i + 0.5) * s / n;
        double best = 0.5;
        for (int k = -kmax; k <= kmax; k++)
            best = std::max(best, cov_curve_eval(c, x - k * s));
        double q = 0.5;
        for (int k = 0; k < lv.k; k++)
            if (lv.w[k] <= best)
                q = lv.w[k];
        sum += q;
    }
    return sum / n;
}

} // namespace

double ideal_lawnmower_spacing_m(const cov_curve_t *curve, const cov_objective_t &objective) {
    const double reach = cov_curve_reach_m(curve);
    const double must[] = {objective.w_thresh, objective.w_avg, cov_curve_peak(curve)};
    cov_levels_t lv;
    cov_levels_default(COV_K_DEFAULT, must, 3, &lv);
    for (double s = 2.0 * reach; s >= 0.5; s -= 0.1)
        if (lawnmower_mean(curve, s, lv) >= objective.w_avg + 0.006) // margin: workspace edges
            return s;
    return 0;
}

LawnmowerPlanner::LawnmowerPlanner(const PlanContext &ctx)
    : LawnmowerPlanner(ctx, ctx.lawn_spacing_m, "lawnmower") {}

LawnmowerPlanner::LawnmowerPlanner(const PlanContext &ctx, double spacing_m, const char *name)
    : Planner(ctx), spacing_m_(spacing_m), name_(name) {}

PlanChoice LawnmowerPlanner::decide(const PlanInput &in) {
    PlanChoice out;
    const double xmin = ctx_.legs.xmin_m(), xmax = ctx_.legs.xmax_m();
    const int n = std::max(1, static_cast<int>(std::ceil((xmax - xmin) / spacing_m_ - 1e-9))) + 1;
    if (in.tracks_planned >= n) {
        out.done = true;
        out.reason = "all " + std::to_string(n) + " planned legs flown";
        return out;
    }
    out.offset_m = std::min(xmin + in.tracks_planned * spacing_m_, xmax);
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s leg %d/%d spacing %.1f m", name_, in.tracks_planned + 1, n,
                  spacing_m_);
    out.reason = buf;
    return out;
}

} // namespace cov
