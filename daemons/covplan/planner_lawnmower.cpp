// planner_lawnmower.cpp - see planner_lawnmower.hpp.
#include "planner_lawnmower.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cov/common/core_status.hpp"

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

// Stride m from first class c0: the legs i = c (mod m) for c = c0, c0 + 1, ...
// (mod m), the first class eastward, the next westward, and so on.
std::vector<int> strided(int n, int m, int c0) {
    std::vector<int> o;
    for (int j = 0; j < m; j++) {
        const int c = (c0 + j) % m;
        std::vector<int> cls;
        for (int i = c; i < n; i += m)
            cls.push_back(i);
        if (j % 2 != 0)
            std::reverse(cls.begin(), cls.end());
        o.insert(o.end(), cls.begin(), cls.end());
    }
    return o;
}

std::vector<int> mirrored(std::vector<int> o) {
    const int n = static_cast<int>(o.size());
    for (int &i : o)
        i = n - 1 - i;
    return o;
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

std::vector<double> lawnmower_offsets(double xmin_m, double xmax_m, double spacing_m) {
    const int n =
        std::max(1, static_cast<int>(std::ceil((xmax_m - xmin_m) / spacing_m - 1e-9))) + 1;
    std::vector<double> out;
    for (int i = 0; i < n; i++)
        out.push_back(std::min(xmin_m + i * spacing_m, xmax_m));
    return out;
}

std::vector<std::vector<int>> lawnmower_orders(int n, int max_stride) {
    std::vector<std::vector<int>> out{strided(n, 1, 0), mirrored(strided(n, 1, 0))};
    for (int m = 2; m <= std::min(max_stride, n); m++)
        for (int c0 = 0; c0 < m; c0++) {
            out.push_back(strided(n, m, c0));
            out.push_back(mirrored(strided(n, m, c0)));
        }
    return out;
}

int interlace_max_stride(int n, double spacing_m, double radius_m) {
    if (n < 2 || !(spacing_m > 0))
        return 1;
    return std::min(n, static_cast<int>(std::ceil(2 * radius_m / spacing_m - 1e-9)) + 1);
}

double lawnmower_path_m(const LegGeometry &legs, const std::vector<double> &offsets,
                        const std::vector<int> &order, double launch_x_m, double launch_y_m,
                        double radius_m) {
    double total = 0, vy = launch_y_m;
    Pose2 at{launch_x_m, launch_y_m, 0};
    bool first = true;
    for (int idx : order) {
        const PlannedLeg l = legs.leg_at(offsets[static_cast<size_t>(idx)], vy);
        const double heading = l.north ? 0.0 : M_PI;
        const Pose2 start{l.start_x_m, l.start_y_m, heading};
        if (first) // launched pointing at the first leg's start
            at.heading_rad = std::atan2(start.x_m - at.x_m, start.y_m - at.y_m);
        first = false;
        total += dubins_shortest(at, start, radius_m).length_m + legs.length_m();
        at = Pose2{l.end_x_m, l.end_y_m, heading};
        vy = l.end_y_m;
    }
    return total;
}

std::vector<int> cheapest_lawnmower_order(const LegGeometry &legs,
                                          const std::vector<double> &offsets, double launch_x_m,
                                          double launch_y_m, double radius_m, double *path_m) {
    std::vector<int> best;
    double best_m = INFINITY;
    const int n = static_cast<int>(offsets.size());
    const int stride = interlace_max_stride(n, n >= 2 ? offsets[1] - offsets[0] : 0, radius_m);
    for (const std::vector<int> &o : lawnmower_orders(n, stride)) {
        const double m = lawnmower_path_m(legs, offsets, o, launch_x_m, launch_y_m, radius_m);
        if (m < best_m) {
            best_m = m;
            best = o;
        }
    }
    if (path_m)
        *path_m = best_m;
    return best;
}

LawnmowerPlanner::LawnmowerPlanner(const PlanContext &ctx)
    : LawnmowerPlanner(ctx, ctx.lawn_spacing_m, "lawnmower") {}

LawnmowerPlanner::LawnmowerPlanner(const PlanContext &ctx, double spacing_m, const char *name)
    : Planner(ctx), spacing_m_(spacing_m), name_(name),
      offsets_(lawnmower_offsets(ctx.legs.xmin_m(), ctx.legs.xmax_m(), spacing_m)) {
    if (ctx.cfg.lawnmower_order == LawnmowerOrder::kInterlaced && !(ctx.cfg.turn_radius_m > 0))
        throw ConfigError("[plan] turn_radius_m = " + std::to_string(ctx.cfg.turn_radius_m) +
                          ": must be > 0 for lawnmower_order = interlaced");
    if (ctx.cfg.lawnmower_order == LawnmowerOrder::kSequential)
        order_ = lawnmower_orders(static_cast<int>(offsets_.size()), 1).front();
}

PlanChoice LawnmowerPlanner::decide(const PlanInput &in) {
    PlanChoice out;
    if (order_.empty()) // interlaced: chosen once, from where the vehicle starts
        order_ = cheapest_lawnmower_order(ctx_.legs, offsets_, in.vehicle_x_m, in.vehicle_y_m,
                                          ctx_.cfg.turn_radius_m, nullptr);
    const int n = static_cast<int>(order_.size());
    if (in.tracks_planned >= n) {
        out.done = true;
        out.reason = "all " + std::to_string(n) + " planned legs flown";
        return out;
    }
    const int line = order_[static_cast<size_t>(in.tracks_planned)];
    out.offset_m = offsets_[static_cast<size_t>(line)];
    char buf[128];
    std::snprintf(buf, sizeof buf, "%s leg %d/%d spacing %.1f m", name_, in.tracks_planned + 1, n,
                  spacing_m_);
    out.reason = buf;
    if (ctx_.cfg.lawnmower_order == LawnmowerOrder::kInterlaced) {
        std::snprintf(buf, sizeof buf, " (interlaced: line %d)", line + 1);
        out.reason += buf;
    }
    return out;
}

} // namespace cov
