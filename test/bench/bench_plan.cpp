// bench_plan - time of one adaptive planner decision on the default survey
// (workspace 300 m x 200 m in a 400 m x 300 m grid at 0.5 m, K = 16, cobble),
// against a baseline measured in the same run: one evaluation of the criteria
// (16)/(17) over the same map (cov_criteria_eval, a pass over every workspace
// cell), which every decision also does.
//
// The map is built by the planner itself: a closed loop of decide() and a
// straight pass along the chosen leg (cross-track std 2 m growing 0.5 %/m, no
// navigation), so the timed decisions see the maps of a real sweep. Each
// iteration replays the loop from an empty map and times decisions 2..N.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "bench_fly.hpp"
#include "libcov/cov.h"
#include "plan_core.hpp"

namespace {

constexpr double kCellM = 0.5;

struct World {
    cov_grid_config_t cfg{};
    cov_lookmodel_t *lm = nullptr;
    cov_region_t *region = nullptr;
    cov_workspace_t *ws = nullptr;
    cov::PlanConfig pc;
    World() {
        pc.workspace_xy_m = {0, 0, 300, 0, 300, 200, 0, 200};
        cov_curve_t *c = nullptr;
        cov_curve_preset("cobble-10m", &c);
        const double must[] = {pc.objective.w_thresh, pc.objective.w_avg, cov_curve_peak(c)};
        cov_levels_default(COV_K_DEFAULT, must, 3, &cfg.levels);
        cfg.origin_x_m = -50;
        cfg.origin_y_m = -50;
        cfg.cell_m = kCellM;
        cfg.width_cells = 800;
        cfg.height_cells = 600;
        cov_lookmodel_create(c, &cfg.levels, &lm);
        cov_curve_destroy(c);
        cov_workspace_create(pc.workspace_xy_m.data(), 4, &ws);
        cov_region_create(&cfg, ws, &region);
    }
    ~World() {
        cov_region_destroy(region);
        cov_workspace_destroy(ws);
        cov_lookmodel_destroy(lm);
    }
    /// The leg of a decision flown exactly, std 2 m + 0.5 % of the distance.
    void fly(cov_grid_t *g, const cov::PlanDecision &d) const { bench::fly_decision(g, lm, d); }
};

void BM_PlannerDecision(benchmark::State &state) {
    const int n = static_cast<int>(state.range(0)); // decisions per loop
    World w;
    double ms_total = 0, criteria_ms = 0;
    int timed = 0, criteria_n = 0;
    for (auto _ : state) {
        state.PauseTiming();
        auto plan = cov::PlanCore::create(w.pc);
        cov_grid_t *g = nullptr;
        cov_grid_create(&w.cfg, &g);
        double vx = 0, vy = -20;
        for (int i = 0; i < n; i++) {
            const bool time_it = i > 0; // the first decision is on an empty map
            if (time_it)
                state.ResumeTiming();
            const auto t0 = std::chrono::steady_clock::now();
            cov::PlanDecision d = plan->decide(g, vx, vy);
            const auto t1 = std::chrono::steady_clock::now();
            if (time_it) {
                state.PauseTiming();
                ms_total += std::chrono::duration<double, std::milli>(t1 - t0).count();
                timed++;
            }
            if (d.done)
                break;
            w.fly(g, d);
            vx = d.end_x_m;
            vy = d.end_y_m;
            // baseline: one criteria pass over the same map
            cov_criteria_t cr{};
            const auto c0 = std::chrono::steady_clock::now();
            cov_criteria_eval(g, w.region, &w.pc.objective, &cr);
            criteria_ms +=
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - c0)
                    .count();
            criteria_n++;
            benchmark::DoNotOptimize(cr);
        }
        cov_grid_destroy(g);
        state.ResumeTiming();
    }
    const double dec = timed ? ms_total / timed : 0,
                 crit = criteria_n ? criteria_ms / criteria_n : 0;
    state.counters["decision_ms"] = dec;
    state.counters["criteria_ms"] = crit;
    state.counters["decision_per_criteria"] = crit > 0 ? dec / crit : 0;
    state.counters["decisions"] = timed;
}

} // namespace

BENCHMARK(BM_PlannerDecision)->Arg(12)->Iterations(2)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
