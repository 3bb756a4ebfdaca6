// bench_pass — cell-looks per second of the pass update, against the memory
// bandwidth bound and the double-precision reference path measured in the
// same run.
//
// Bandwidth bound: a cell-look reads and writes the cell's K uint16 values
// (4K bytes of histogram traffic); the bound is (measured copy bandwidth, bytes/s,
// counting read + write) / (4K). The summary prints, per K, the fixed-point
// rate, its fraction of that bound, and its speed-up over the double path.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "libcov/cov.h"

namespace {

struct Fixture {
    cov_grid_config_t cfg{};
    std::unique_ptr<cov_lookmodel_t, decltype(&cov_lookmodel_destroy)> lm{nullptr,
                                                                          cov_lookmodel_destroy};
    std::vector<cov_pose_sample_t> pass;

    explicit Fixture(int K) {
        cov_curve_t *c = nullptr;
        cov_curve_preset("cobble-10m", &c);
        const double must[] = {0.9, 0.985, cov_curve_peak(c)};
        cov_levels_default(K, must, 3, &cfg.levels);
        cfg.origin_x_m = 0;
        cfg.origin_y_m = 0;
        cfg.cell_m = 0.5;
        cfg.width_cells = 400;  // 200 m
        cfg.height_cells = 600; // 300 m
        cov_lookmodel_t *m = nullptr;
        cov_lookmodel_create(c, &cfg.levels, &m);
        lm.reset(m);
        cov_curve_destroy(c);
        // 200 s north-going leg at 1.5 m/s, 10 Hz, std 1 m growing 0.05 m/s
        for (int i = 0; i <= 2000; i++) {
            double t = i / 10.0, sd = 1.0 + 0.05 * t;
            cov_pose_sample_t s{};
            s.utime = static_cast<int64_t>(t * 1e6);
            s.x_m = 100.0;
            s.y_m = 1.5 * t;
            s.heading_rad = 0.0;
            s.cov_xx_m2 = s.cov_yy_m2 = sd * sd;
            pass.push_back(s);
        }
    }
};

std::map<std::string, double> g_rates; // name -> items/s, filled by the reporter

// The look table's rows are built on first use, once per look model (~0.5 ms
// a row, ~160 rows here): a pass on a scratch grid builds them before the
// timing, so that the figure is the kernel's steady state, not the table's
// construction (which Google Benchmark would repeat with every fixture).
void warm_rows(const Fixture &f) {
    cov_grid_t *g = nullptr;
    cov_grid_create(&f.cfg, &g);
    cov_pass_apply(g, f.lm.get(), f.pass.data(), f.pass.size(), nullptr);
    cov_grid_destroy(g);
}

void BM_PassFixed(benchmark::State &state) {
    const int K = static_cast<int>(state.range(0));
    Fixture f(K);
    warm_rows(f);
    cov_grid_t *g = nullptr;
    cov_grid_create(&f.cfg, &g);
    size_t looks = 0;
    for (auto _ : state) {
        cov_pass_stats_t st{};
        cov_pass_apply(g, f.lm.get(), f.pass.data(), f.pass.size(), &st);
        looks += st.cells_looked;
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(static_cast<int64_t>(looks));
    state.counters["bytes_per_look"] = 4.0 * K;
    cov_grid_destroy(g);
}

void BM_PassDouble(benchmark::State &state) {
    const int K = static_cast<int>(state.range(0));
    Fixture f(K);
    cov_refgrid_t *r = nullptr;
    cov_refgrid_create(&f.cfg, &r);
    size_t looks = 0;
    for (auto _ : state) {
        cov_pass_stats_t st{};
        cov_refgrid_pass_apply(r, f.lm.get(), f.pass.data(), f.pass.size(), &st);
        looks += st.cells_looked;
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(static_cast<int64_t>(looks));
    cov_refgrid_destroy(r);
}

// One look alone (no traversal, no fusion), K = 16: the fast-CDF fixed-point
// look (cov_look_miss_q16) against the erfc-exact double look
// (cov_look_miss_exact), on the (mu, sigma) of the pass fixture's geometry:
// sigma 1 .. 11 m, mu across the swath and its tails.
void BM_LookOnly(benchmark::State &state) {
    const bool fixed = state.range(0) != 0;
    Fixture f(16);
    std::vector<std::pair<double, double>> ms;
    for (int i = 0; i < 4096; i++) {
        const double sd = 1.0 + 10.0 * ((i * 37) % 101) / 100.0;
        const double mu = -(36.0 + 4.5 * sd) + (72.0 + 9.0 * sd) * ((i * 61) % 257) / 256.0;
        ms.emplace_back(mu, sd);
    }
    cov_q16_t q[COV_K_MAX];
    double m[COV_K_MAX];
    size_t n = 0;
    for (auto _ : state) {
        for (const auto &p : ms) {
            if (fixed)
                cov_look_miss_q16(f.lm.get(), p.first, p.second, q);
            else
                cov_look_miss_exact(f.lm.get(), p.first, p.second, m);
        }
        benchmark::DoNotOptimize(q);
        benchmark::DoNotOptimize(m);
        n += ms.size();
    }
    state.SetItemsProcessed(static_cast<int64_t>(n));
    state.SetLabel(fixed ? "q16 (fast CDF)" : "exact (erfc)");
}

// Memory per touched cell (not a timing: the counters are the result). One
// leg, and a lawnmower of legs every 22 m over the 200 m x 300 m grid; a cell is
// touched when any of its K levels moved off "never seen". Baseline in the
// same run: the K * 2 bytes of histogram a touched cell needs at least, and
// the empty grid (untouched seabed: only the tile directory).
void BM_MemoryPerTouchedCell(benchmark::State &state) {
    const int K = 16;
    const int legs = static_cast<int>(state.range(0));
    Fixture f(K);
    double per_touched = 0, touched = 0, bytes = 0, empty_per_cell = 0;
    for (auto _ : state) {
        cov_grid_t *g = nullptr;
        cov_grid_create(&f.cfg, &g);
        const double cells = static_cast<double>(f.cfg.width_cells) * f.cfg.height_cells;
        empty_per_cell = static_cast<double>(cov_grid_memory_bytes(g)) / cells;
        for (int l = 0; l < legs; l++) {
            std::vector<cov_pose_sample_t> p = f.pass;
            for (auto &s : p)
                s.x_m = 11.0 + 22.0 * l;
            cov_pass_stats_t st{};
            cov_pass_apply(g, f.lm.get(), p.data(), p.size(), &st);
        }
        size_t n = 0;
        for (int32_t iy = 0; iy < f.cfg.height_cells; iy++)
            for (int32_t ix = 0; ix < f.cfg.width_cells; ix++) {
                const cov_q16_t *c = cov_grid_cell(g, ix, iy);
                if (!c)
                    continue;
                for (int k = 0; k < K; k++)
                    if (c[k] != COV_Q16_ONE) {
                        n++;
                        break;
                    }
            }
        bytes = static_cast<double>(cov_grid_memory_bytes(g));
        touched = static_cast<double>(n);
        per_touched = touched > 0 ? bytes / touched : 0;
        cov_grid_destroy(g);
    }
    state.counters["bytes_per_touched_cell"] = per_touched;
    state.counters["histogram_bytes_per_cell"] = 2.0 * K;
    state.counters["touched_cells"] = touched;
    state.counters["grid_bytes"] = bytes;
    state.counters["empty_grid_bytes_per_cell"] = empty_per_cell;
}

// Copy bandwidth on a buffer far larger than the caches; bytes counted as
// read + written.
void BM_CopyBandwidth(benchmark::State &state) {
    const size_t n = 256u << 20;
    std::vector<char> a(n, 1), b(n, 2);
    for (auto _ : state) {
        std::memcpy(b.data(), a.data(), n);
        benchmark::DoNotOptimize(b.data());
        benchmark::ClobberMemory();
    }
    state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * 2 * static_cast<int64_t>(n));
}

BENCHMARK(BM_CopyBandwidth)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PassFixed)->Arg(8)->Arg(16)->Arg(32)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PassDouble)->Arg(8)->Arg(16)->Arg(32)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MemoryPerTouchedCell)->Arg(1)->Arg(10)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LookOnly)->Arg(1)->Arg(0)->Unit(benchmark::kMicrosecond);

class SummaryReporter : public benchmark::ConsoleReporter {
  public:
    void ReportRuns(const std::vector<Run> &runs) override {
        ConsoleReporter::ReportRuns(runs);
        for (const auto &r : runs) {
            if (r.run_type != Run::RT_Iteration || r.error_occurred)
                continue;
            auto it = r.counters.find("items_per_second");
            auto bt = r.counters.find("bytes_per_second");
            if (it != r.counters.end())
                g_rates[r.benchmark_name()] = it->second.value;
            if (bt != r.counters.end())
                g_rates[r.benchmark_name()] = bt->second.value;
        }
    }
};

} // namespace

int main(int argc, char **argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv))
        return 1;
    SummaryReporter rep;
    benchmark::RunSpecifiedBenchmarks(&rep);
    benchmark::Shutdown();

    double bw = 0;
    for (const auto &kv : g_rates)
        if (kv.first.rfind("BM_CopyBandwidth", 0) == 0)
            bw = kv.second;
    std::printf("\nsummary (same run)\n");
    std::printf("copy bandwidth: %.2f GB/s (read + write)\n", bw / 1e9);
    std::printf("%4s %16s %16s %12s %16s %10s\n", "K", "fixed looks/s", "double looks/s",
                "fixed/double", "bw bound looks/s", "of bound");
    for (int K : {8, 16, 32}) {
        const std::string suffix = "/" + std::to_string(K);
        double fx = 0, db = 0;
        for (const auto &kv : g_rates) {
            if (kv.first.rfind("BM_PassFixed", 0) == 0 &&
                kv.first.find(suffix) != std::string::npos)
                fx = kv.second;
            if (kv.first.rfind("BM_PassDouble", 0) == 0 &&
                kv.first.find(suffix) != std::string::npos)
                db = kv.second;
        }
        if (fx == 0)
            continue;
        const double bound = bw > 0 ? bw / (4.0 * K) : 0;
        std::printf("%4d %16.3e %16.3e %12.2f %16.3e %9.2f%%\n", K, fx, db, db > 0 ? fx / db : 0.0,
                    bound, bound > 0 ? 100.0 * fx / bound : 0.0);
    }
    double lq = 0, le = 0;
    for (const auto &kv : g_rates) {
        if (kv.first == "BM_LookOnly/1")
            lq = kv.second;
        if (kv.first == "BM_LookOnly/0")
            le = kv.second;
    }
    if (lq > 0 && le > 0)
        std::printf("look only, K=16: q16 %.3e looks/s, exact %.3e looks/s, q16/exact %.2f\n", lq,
                    le, lq / le);
    return 0;
}
