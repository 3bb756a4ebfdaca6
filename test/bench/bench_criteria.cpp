// bench_criteria - a planner decision on the 2 km x 2 km survey at 0.5 m
// (a 2100 m grid, 17.6 M cells, K = 16, cobble; workspace [-50, 2050]^2, as
// docs/benchmarks.md "Large survey setup"), against a baseline measured in the
// same run: the full evaluation of (16), (17) and the confident mean over the
// same map (cov_criteria_eval + cov_criteria_confident_mean), which is what
// every decision did before the per-tile cache (criteria_cache.h).
//
// The map is built by the lawnmower itself: decide(), then the chosen 2140 m
// leg flown exactly (cross-track std 2 m growing 0.5 %/m, no navigation). The
// first `warm` legs are flown untimed; then each decision is timed, with the
// cache's own cost (cov_criteria_cache_eval after the same leg) and the
// baseline's.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <vector>

#include "bench_fly.hpp"
#include "libcov/cov.h"
#include "plan_core.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct World {
    cov_grid_config_t cfg{};
    cov::LookModelPtr lm;
    cov::WorkspacePtr ws;
    cov::RegionPtr region;
    cov::PlanConfig pc;
    World() {
        pc.workspace_xy_m = {-50, -50, 2050, -50, 2050, 2050, -50, 2050};
        pc.planner = cov::PlannerKind::kLawnmower;
        pc.max_tracks = 200;
        cov_curve_t *c = nullptr;
        cov_curve_preset("cobble-10m", &c);
        cov::CurvePtr curve(c);
        const double must[] = {pc.objective.w_thresh, pc.objective.w_avg, cov_curve_peak(c)};
        cov_levels_default(COV_K_DEFAULT, must, 3, &cfg.levels);
        cfg.origin_x_m = -50;
        cfg.origin_y_m = -50;
        cfg.cell_m = 0.5;
        cfg.width_cells = cfg.height_cells = 4200;
        cov_lookmodel_t *l = nullptr;
        cov_lookmodel_create(c, &cfg.levels, &l);
        lm.reset(l);
        cov_workspace_t *w = nullptr;
        cov_workspace_create(pc.workspace_xy_m.data(), 4, &w);
        ws.reset(w);
        cov_region_t *r = nullptr;
        cov_region_create(&cfg, w, &r);
        region.reset(r);
    }
    /// The leg of a decision flown exactly, std 2 m + 0.5 % of the distance.
    void fly(cov_grid_t *g, const cov::PlanDecision &d) const {
        bench::fly_decision(g, lm.get(), d);
    }
};

void BM_LargeSurveyDecision(benchmark::State &state) {
    const int warm = static_cast<int>(state.range(0)), timed_n = static_cast<int>(state.range(1));
    World w;
    const double alpha = 1.0 - w.pc.confidence;
    double decide_ms = 0, cache_ms = 0, full_ms = 0, tiles = 0;
    int timed = 0;
    for (auto _ : state) {
        state.PauseTiming();
        auto plan = cov::PlanCore::create(w.pc);
        cov_grid_t *raw = nullptr;
        cov_grid_create(&w.cfg, &raw);
        cov::GridPtr g(raw);
        cov_criteria_cache_t *cc = nullptr;
        cov_criteria_cache_create(&cc);
        cov::CriteriaCachePtr cache(cc);
        double vx = -50, vy = -70;
        for (int i = 0; i < warm + timed_n; i++) {
            const bool time_it = i >= warm;
            if (time_it)
                state.ResumeTiming();
            const auto t0 = Clock::now();
            const cov::PlanDecision d = plan->decide(g.get(), vx, vy);
            const double dt = ms_since(t0);
            if (time_it)
                state.PauseTiming();
            cov_criteria_t c{};
            double q = 0;
            const auto t1 = Clock::now(); // the cache alone (its own parts, its own token)
            cov_criteria_cache_eval(cache.get(), g.get(), w.region.get(), &w.pc.objective, alpha,
                                    &c, &q);
            const double dc = ms_since(t1);
            if (time_it) {
                decide_ms += dt;
                cache_ms += dc;
                tiles += static_cast<double>(cov_criteria_cache_recomputed(cache.get()));
                const auto t2 = Clock::now(); // baseline: the full evaluation
                cov_criteria_eval(g.get(), w.region.get(), &w.pc.objective, &c);
                cov_criteria_confident_mean(g.get(), w.region.get(), alpha, &q);
                full_ms += ms_since(t2);
                benchmark::DoNotOptimize(c);
                timed++;
            }
            if (d.done)
                break;
            w.fly(g.get(), d);
            vx = d.end_x_m;
            vy = d.end_y_m;
        }
        g.reset();
        state.ResumeTiming();
    }
    const double n = timed ? timed : 1;
    state.counters["decision_ms"] = decide_ms / n;
    state.counters["cache_ms"] = cache_ms / n;
    state.counters["full_criteria_ms"] = full_ms / n;
    state.counters["tiles_recomputed"] = tiles / n;
    state.counters["decisions"] = timed;
}

} // namespace

// 8 legs flown untimed, then 3 timed decisions (each after one more leg)
BENCHMARK(BM_LargeSurveyDecision)->Args({8, 3})->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
