// Consistency of the navigation filter and smoother over seeded Monte-Carlo runs.
#include <cmath>
#include <cstdio>

#include "nav_scenario.hpp"

namespace cov::test {
namespace {

// Chi-square 95 % two-sided band for the average of N runs of a 2-dof NEES:
// [chi2inv(0.025, 2N), chi2inv(0.975, 2N)] / N. For N = 50 (2N = 100):
constexpr int kRuns = 50;
constexpr double kBandLo = 74.2219 / kRuns;  // 1.484
constexpr double kBandHi = 129.5612 / kRuns; // 2.591

struct McResult {
    double filt_mid = 0, filt_end = 0, filt_mean = 0, filt_in_band = 0;
    double smooth_mid = 0, smooth_mean = 0, smooth_in_band = 0;
    double rms_filt_mid = 0, rms_smooth_mid = 0;
};

// Truth drawn from the filter's prior (compass bias and DVL scale), so the
// NEES test checks the model, not one lucky bias value.
McResult monte_carlo() {
    McResult m;
    nav::NavParams np;
    np.init_deviation_std_rad = 0.0; // this simulated compass has no deviation
    // the NIS monitor's factor held at 1.000: this checks the model, not the monitor
    np.nis_prior_count = 1000.0;
    np.nis_confidence = 0.5;
    std::vector<std::vector<double>> nf, ns; // [time index][run]
    for (int run = 0; run < kRuns; ++run) {
        sim::SimParams sp;
        sp.seed = 1000 + static_cast<uint64_t>(run);
        sp.compass_bias_rad = 0.0;
        sp.compass_bias_random_std_rad = np.init_bias_std_rad;
        sp.dvl_scale = 1.0;
        sp.dvl_scale_random_std = np.init_scale_std;
        sp.gps_outlier_prob = 0.0;
        const RunResult r = run_scenario(sp, np, one_track());
        // dived part of the first track, indexed by steps since the dive
        std::vector<const StepRecord *> dived;
        for (const auto &s : r.steps)
            if (s.dived)
                dived.push_back(&s);
        // the smoothed window that ends at the end-of-track fixes
        const WindowRecord *w = nullptr;
        for (const auto &win : r.windows)
            if (win.t.window_id == 1)
                w = &win;
        if (w == nullptr || dived.empty()) {
            ADD_FAILURE() << "run " << run << ": no track window";
            continue;
        }
        std::map<int64_t, const nav::PoseSample *> sm;
        for (const auto &p : w->samples)
            sm[p.utime] = &p;
        if (nf.size() < dived.size()) {
            nf.resize(dived.size());
            ns.resize(dived.size());
        }
        for (size_t i = 0; i < dived.size(); ++i) {
            const StepRecord &s = *dived[i];
            nf[i].push_back(nees2(s.x, s.P, s.truth.x_m, s.truth.y_m));
            auto it = sm.find(s.utime);
            if (it != sm.end()) {
                const nav::PoseSample &p = *it->second;
                Eigen::Matrix2d P;
                P << p.pos_cov[0], p.pos_cov[1], p.pos_cov[2], p.pos_cov[3];
                ns[i].push_back(nees2(Eigen::Vector2d(p.x_m, p.y_m), P, s.truth.x_m, s.truth.y_m));
            }
            if (i == dived.size() / 2) {
                m.rms_filt_mid +=
                    std::pow(s.x(0) - s.truth.x_m, 2) + std::pow(s.x(1) - s.truth.y_m, 2);
                if (it != sm.end())
                    m.rms_smooth_mid += std::pow(it->second->x_m - s.truth.x_m, 2) +
                                        std::pow(it->second->y_m - s.truth.y_m, 2);
            }
        }
    }
    auto avg = [](const std::vector<double> &v) {
        double a = 0;
        for (double x : v)
            a += x;
        return v.empty() ? NAN : a / static_cast<double>(v.size());
    };
    // only time indices reached by every run
    size_t n_t = 0;
    while (n_t < nf.size() && nf[n_t].size() == static_cast<size_t>(kRuns))
        ++n_t;
    int inb_f = 0, inb_s = 0, n_s = 0;
    for (size_t i = 0; i < n_t; ++i) {
        const double af = avg(nf[i]);
        m.filt_mean += af;
        inb_f += (af >= kBandLo && af <= kBandHi);
        if (ns[i].size() == static_cast<size_t>(kRuns)) {
            const double as = avg(ns[i]);
            m.smooth_mean += as;
            inb_s += (as >= kBandLo && as <= kBandHi);
            ++n_s;
        }
    }
    m.filt_mean /= static_cast<double>(n_t);
    m.filt_in_band = static_cast<double>(inb_f) / static_cast<double>(n_t);
    m.smooth_mean /= std::max(1, n_s);
    m.smooth_in_band = static_cast<double>(inb_s) / std::max(1, n_s);
    m.filt_mid = avg(nf[n_t / 2]);
    m.filt_end = avg(nf[n_t - 1]);
    m.smooth_mid = avg(ns[n_t / 2]);
    m.rms_filt_mid = std::sqrt(m.rms_filt_mid / kRuns);
    m.rms_smooth_mid = std::sqrt(m.rms_smooth_mid / kRuns);
    std::printf("NEES over %d runs (95%% band [%.3f, %.3f]), %zu dived steps:\n"
                "  filter:   mean %.3f  mid-track %.3f  end %.3f  steps in band %.1f %%\n"
                "  smoother: mean %.3f  mid-track %.3f  steps in band %.1f %%\n"
                "  mid-track RMS position error: filter %.2f m, smoother %.2f m\n",
                kRuns, kBandLo, kBandHi, n_t, m.filt_mean, m.filt_mid, m.filt_end,
                100 * m.filt_in_band, m.smooth_mean, m.smooth_mid, 100 * m.smooth_in_band,
                m.rms_filt_mid, m.rms_smooth_mid);
    return m;
}

const McResult &mc() {
    static const McResult m = monte_carlo();
    return m;
}

TEST(NavConsistency, FilterPositionNeesInsideChiSquareBand) {
    // GIVEN 50 seeded runs of one 200 m track, truth bias/scale drawn from the prior
    // WHEN the filter runs on the simulated DVL, compass and GPS
    const McResult &m = mc();
    // THEN the run-averaged position NEES lies inside the 95 % band on average,
    // mid-track and at the end of the dive, and at most time steps
    EXPECT_GE(m.filt_mean, kBandLo);
    EXPECT_LE(m.filt_mean, kBandHi);
    EXPECT_GE(m.filt_mid, kBandLo);
    EXPECT_LE(m.filt_mid, kBandHi);
    EXPECT_LE(m.filt_end, kBandHi);
    EXPECT_GE(m.filt_in_band, 0.85);
}

TEST(NavConsistency, SmootherPositionNeesInsideChiSquareBand) {
    // GIVEN the same runs WHEN the window is RTS-smoothed at the end-of-track fix
    const McResult &m = mc();
    // THEN the smoothed position NEES lies inside the 95 % band
    EXPECT_GE(m.smooth_mean, kBandLo);
    EXPECT_LE(m.smooth_mean, kBandHi);
    EXPECT_GE(m.smooth_mid, kBandLo);
    EXPECT_LE(m.smooth_mid, kBandHi);
    EXPECT_GE(m.smooth_in_band, 0.85);
}

TEST(NavConsistency, SmoothedErrorSmallerThanFilteredMidTrack) {
    // GIVEN the same runs WHEN comparing mid-track position errors
    const McResult &m = mc();
    // THEN smoothing (using the end-of-track fix) reduces the RMS error
    EXPECT_LT(m.rms_smooth_mid, m.rms_filt_mid);
}

} // namespace
} // namespace cov::test
