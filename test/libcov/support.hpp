// support.hpp — shared helpers for the libcov GoogleTest suite.
//
// * RAII owners for the C handles (std::unique_ptr with the destroy function).
// * A small seeded "simulator": straight and curving legs as pose samples with
//   a covariance profile, random curve tables, random looks.
// * Invariant checkers returning ::testing::AssertionResult whose message says
//   what broke (probabilities in range, M_k monotone, fixed point never above
//   the exact value, grid unchanged).
//
// Everything random takes a std::mt19937_64 seeded by the caller with a fixed
// seed, so every run is the same run.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

extern "C" {
#include "libcov/cov.h"
}
#include "libcov/handles.hpp"

#ifndef COV_TEST_DATA_DIR
#error "COV_TEST_DATA_DIR must be defined by the build (path of test/libcov/data)"
#endif

namespace covtest {

// Heavy loops (property cases, reference-EER quadratures) are scaled by this
// factor: 1 in an optimised build, smaller under the sanitizers (Debug + ASan
// is 5-10x slower). Monte Carlo sample counts are never scaled below 1e5.
#ifdef COV_TEST_SANITIZE
constexpr double kHeavyScale = 0.25;
#else
constexpr double kHeavyScale = 1.0;
#endif

// RAII owners: the project-wide deleters of libcov/handles.hpp.
using Curve = cov::CurvePtr;
using LookModel = cov::LookModelPtr;
using Grid = cov::GridPtr;
using RefGrid = cov::RefGridPtr;
using Workspace = cov::WorkspacePtr;
using Region = cov::RegionPtr;

inline std::string data_path(const std::string &name) {
    return std::string(COV_TEST_DATA_DIR) + "/" + name;
}

inline Curve preset(const char *name) {
    cov_curve_t *c = nullptr;
    EXPECT_EQ(cov_curve_preset(name, &c), COV_OK) << name;
    return Curve(c);
}

inline Curve load_csv(const std::string &file) {
    cov_curve_t *c = nullptr;
    cov_parse_error_t err{};
    cov_status_t st = cov_curve_load_csv(data_path(file).c_str(), &c, &err);
    EXPECT_EQ(st, COV_OK) << file << ": line " << err.line << ": " << err.msg;
    return Curve(c);
}

inline Curve make_curve(const std::vector<double> &r, const std::vector<double> &p) {
    cov_curve_t *c = nullptr;
    EXPECT_EQ(cov_curve_create(r.data(), p.data(), r.size(), &c), COV_OK);
    return Curve(c);
}

inline LookModel make_lookmodel(const cov_curve_t *c, const cov_levels_t &lv) {
    cov_lookmodel_t *lm = nullptr;
    EXPECT_EQ(cov_lookmodel_create(c, &lv, &lm), COV_OK);
    return LookModel(lm);
}

inline cov_levels_t default_levels(int k = COV_K_DEFAULT, std::vector<double> must = {}) {
    cov_levels_t lv{};
    EXPECT_EQ(cov_levels_default(k, must.empty() ? nullptr : must.data(), must.size(), &lv),
              COV_OK);
    return lv;
}

inline cov_grid_config_t grid_config(double x0, double y0, double cell, int32_t w, int32_t h,
                                     const cov_levels_t &lv) {
    cov_grid_config_t c{};
    c.origin_x_m = x0;
    c.origin_y_m = y0;
    c.cell_m = cell;
    c.width_cells = w;
    c.height_cells = h;
    c.levels = lv;
    return c;
}

inline Grid make_grid(const cov_grid_config_t &cfg) {
    cov_grid_t *g = nullptr;
    EXPECT_EQ(cov_grid_create(&cfg, &g), COV_OK);
    return Grid(g);
}

inline Grid clone(const cov_grid_t *g) {
    cov_grid_t *c = nullptr;
    EXPECT_EQ(cov_grid_clone(g, &c), COV_OK);
    return Grid(c);
}

// ---- the seeded simulator ----------------------------------------------------
// Covariance profile of a leg: the position covariance at time t (s from the
// start of the leg) is  S(t) = S0 + g(t) * Q,  g(t) = t (linear) or t^2
// (quadratic), with S0 and Q given as (xx, xy, yy) in m^2 (resp. m^2/s or m^2/s^2).
struct CovProfile {
    double s0_xx = 0.04, s0_xy = 0.0, s0_yy = 0.04; // m^2 at t = 0
    double q_xx = 0.02, q_xy = 0.005, q_yy = 0.01;  // growth per s (or per s^2)
    bool quadratic = false;
};

// A leg of duration T seconds starting at (x0, y0) with compass heading psi0,
// speed v (m/s) and turn rate omega (rad/s; 0 = straight). Sampled at rate_hz
// from t = 0 to t = T inclusive (T * rate_hz must be an integer so that every
// rate has the same first and last sample).
struct Leg {
    double x0_m = 0.0, y0_m = 0.0;
    double heading0_rad = M_PI / 2; // east
    double speed_mps = 1.5;
    double turn_rate_radps = 0.0;
    double duration_s = 100.0;
    int64_t utime0 = 1000000;
    CovProfile cov;
};

inline cov_pose_sample_t leg_pose_at(const Leg &L, double t) {
    cov_pose_sample_t s{};
    s.utime = L.utime0 + (int64_t)std::llround(t * 1e6);
    const double w = L.turn_rate_radps;
    const double psi = L.heading0_rad + w * t;
    if (std::fabs(w) < 1e-12) {
        s.x_m = L.x0_m + L.speed_mps * t * std::sin(L.heading0_rad);
        s.y_m = L.y0_m + L.speed_mps * t * std::cos(L.heading0_rad);
    } else { // d/dt (x, y) = v (sin psi, cos psi)
        s.x_m = L.x0_m + L.speed_mps / w * (std::cos(L.heading0_rad) - std::cos(psi));
        s.y_m = L.y0_m + L.speed_mps / w * (std::sin(psi) - std::sin(L.heading0_rad));
    }
    s.heading_rad = psi;
    const double g = L.cov.quadratic ? t * t : t;
    s.cov_xx_m2 = L.cov.s0_xx + g * L.cov.q_xx;
    s.cov_xy_m2 = L.cov.s0_xy + g * L.cov.q_xy;
    s.cov_yy_m2 = L.cov.s0_yy + g * L.cov.q_yy;
    return s;
}

inline std::vector<cov_pose_sample_t> sample_leg(const Leg &L, double rate_hz) {
    const long n = std::lround(L.duration_s * rate_hz);
    std::vector<cov_pose_sample_t> v;
    v.reserve((size_t)n + 1);
    for (long i = 0; i <= n; i++)
        v.push_back(leg_pose_at(L, (double)i / rate_hz));
    return v;
}

// A random valid curve table: symmetric (ranges >= 0) or signed, 3..12 points,
// values in [0.5, 1], with the first and last points at 0.5 more often than not.
inline Curve random_curve(std::mt19937_64 &rng, bool *is_signed_out = nullptr) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::uniform_int_distribution<int> npts(3, 12);
    const bool sgn = u(rng) < 0.35;
    const int n = npts(rng);
    std::vector<double> r(n), p(n);
    double x = sgn ? -60.0 * u(rng) - 1.0 : (u(rng) < 0.5 ? 0.0 : 3.0 * u(rng));
    for (int i = 0; i < n; i++) {
        r[i] = x;
        x += 0.2 + 12.0 * u(rng);
        const double q = u(rng);
        p[i] = q < 0.15 ? 0.5 : (q < 0.3 ? 1.0 : 0.5 + 0.5 * u(rng));
    }
    if (u(rng) < 0.7)
        p[0] = 0.5;
    if (u(rng) < 0.7)
        p[n - 1] = 0.5;
    if (is_signed_out)
        *is_signed_out = r[0] < 0.0;
    return make_curve(r, p);
}

// ---- invariant checkers --------------------------------------------------------
inline ::testing::AssertionResult IsProbability(const char *what, double p) {
    if (std::isfinite(p) && p >= 0.0 && p <= 1.0)
        return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << what << " = " << p << " is not a probability in [0, 1]";
}

// M_k in [0, 1] and non-decreasing in k.
inline ::testing::AssertionResult MissIsCdf(const double *m, int k) {
    for (int i = 0; i < k; i++) {
        if (!(m[i] >= 0.0 && m[i] <= 1.0))
            return ::testing::AssertionFailure() << "M_" << i << " = " << m[i] << " outside [0, 1]";
        if (i > 0 && m[i] < m[i - 1])
            return ::testing::AssertionFailure() << "M not monotone: M_" << i - 1 << " = "
                                                 << m[i - 1] << " > M_" << i << " = " << m[i];
    }
    return ::testing::AssertionSuccess();
}

// The fixed-point histogram never claims more coverage than the exact one:
// q16 miss >= exact miss at every level.
inline ::testing::AssertionResult Q16NotAboveExact(const cov_q16_t *q, const double *exact, int k,
                                                   const std::string &where = "") {
    for (int i = 0; i < k; i++) {
        const double m = cov_q16_to_miss(q[i]);
        if (!(m >= exact[i]))
            return ::testing::AssertionFailure()
                   << where << " level " << i << ": q16 miss " << m << " (q=" << q[i]
                   << ") below the exact miss " << exact[i] << " -> the map overstates coverage by "
                   << exact[i] - m;
    }
    return ::testing::AssertionSuccess();
}

// A value computed by the fixed-point path (lower bound) must not exceed the
// exact value by more than slack.
inline ::testing::AssertionResult NotAbove(const char *what, double fixed, double exact,
                                           double slack = 0.0) {
    if (fixed <= exact + slack)
        return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure()
           << what << ": fixed-point " << fixed << " exceeds exact " << exact << " by "
           << fixed - exact << " (allowed " << slack << ") -> coverage overstated";
}

// |a - b| <= tol, with a message naming what is compared and the tolerance.
inline ::testing::AssertionResult Near(const std::string &what, double a, double b, double tol) {
    if (std::fabs(a - b) <= tol)
        return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << what << ": " << a << " vs " << b << " differ by "
                                         << std::fabs(a - b) << " > tolerance " << tol;
}

// A grid after a rejected call: the same values as its clone taken before,
// and the same generation counter.
inline ::testing::AssertionResult GridUnchanged(const cov_grid_t *g, const cov_grid_t *before,
                                                uint64_t gen_before, size_t tiles_before,
                                                const std::string &call) {
    if (!cov_grid_equal(g, before))
        return ::testing::AssertionFailure() << call << " was rejected but changed cell values";
    if (cov_grid_generation(g) != gen_before)
        return ::testing::AssertionFailure()
               << call << " was rejected but moved the generation from " << gen_before << " to "
               << cov_grid_generation(g);
    if (cov_grid_tiles_allocated(g) != tiles_before)
        return ::testing::AssertionFailure()
               << call << " was rejected but allocated tiles (" << tiles_before << " -> "
               << cov_grid_tiles_allocated(g) << ")";
    return ::testing::AssertionSuccess();
}

// Every cell of the fixed-point grid has miss >= the reference grid's miss.
inline ::testing::AssertionResult GridNotAboveRef(const cov_grid_t *g, const cov_refgrid_t *r) {
    const cov_grid_config_t *cfg = cov_grid_config(g);
    const int K = cfg->levels.k;
    for (int32_t iy = 0; iy < cfg->height_cells; iy++)
        for (int32_t ix = 0; ix < cfg->width_cells; ix++) {
            const cov_q16_t *q = cov_grid_cell(g, ix, iy);
            const double *m = cov_refgrid_cell(r, ix, iy);
            for (int k = 0; k < K; k++) {
                const double qm = q ? cov_q16_to_miss(q[k]) : 1.0;
                if (!(qm >= m[k]))
                    return ::testing::AssertionFailure()
                           << "cell (" << ix << "," << iy << ") level " << k << ": q16 miss " << qm
                           << " below reference miss " << m[k];
            }
        }
    return ::testing::AssertionSuccess();
}

// E[W] of a grid cell (0.5 when unallocated).
inline double cell_mean(const cov_grid_t *g, int32_t ix, int32_t iy) {
    const cov_q16_t *q = cov_grid_cell(g, ix, iy);
    if (!q)
        return 0.5;
    return cov_hist_mean(&cov_grid_config(g)->levels, q);
}

// Monte Carlo of W = max_j P(Y_j), Y_j ~ N(mu_j, sigma_j^2) independent.
struct McResult {
    double mean = 0.0, mean_se = 0.0;
    std::vector<double> p_ge; // P(W >= w_k) for the levels given
    size_t n = 0;
};

inline McResult monte_carlo(const cov_curve_t *c, const std::vector<double> &mu,
                            const std::vector<double> &sigma, const cov_levels_t &lv, size_t n,
                            std::mt19937_64 &rng) {
    std::normal_distribution<double> z(0.0, 1.0);
    McResult r;
    r.n = n;
    r.p_ge.assign((size_t)lv.k, 0.0);
    std::vector<size_t> cnt((size_t)lv.k, 0);
    double s = 0.0, s2 = 0.0;
    for (size_t i = 0; i < n; i++) {
        double w = 0.5;
        for (size_t j = 0; j < mu.size(); j++) {
            const double y = mu[j] + sigma[j] * z(rng);
            const double v = cov_curve_eval(c, y);
            if (v > w)
                w = v;
        }
        s += w;
        s2 += w * w;
        for (int k = 0; k < lv.k; k++)
            if (w >= lv.w[k])
                cnt[(size_t)k]++;
    }
    r.mean = s / (double)n;
    const double var = std::max(0.0, s2 / (double)n - r.mean * r.mean);
    r.mean_se = std::sqrt(var / (double)n);
    for (int k = 0; k < lv.k; k++)
        r.p_ge[(size_t)k] = (double)cnt[(size_t)k] / (double)n;
    return r;
}

// Monte Carlo tolerance for a probability estimated from n samples when the
// exact value is p: 5 standard errors of the binomial estimate, plus a floor.
// Meaning: a correct library fails one such comparison with probability
// about 6e-7 (two-sided 5 sigma of a normal), and the run is seeded, so a
// failure is reproducible, never flaky. The floor (1e-9) only absorbs the
// rounding of the exact value when p is 0 or 1 (sigma = 0).
inline double mc_tol_p(double p, size_t n) {
    const double pp = std::min(1.0, std::max(0.0, p));
    return 5.0 * std::sqrt(pp * (1.0 - pp) / (double)n) + 1e-9;
}

// Upper bound of Var(W), W = max_j P(Y_j), from the exact distribution: W is
// put in bins [a, b) of a fine w grid (2000 bins, plus nodes at the curve's
// confidences and at every P(mu_j), where W has atoms) with the exact bin
// probability M(b) - M(a), M(w) = prod_j P(P(Y_j) < w), and charged the
// largest squared distance of the bin to the mean m. The Monte Carlo
// tolerance of E[W] uses max(sample variance, this bound): the sample
// variance alone misses rare events the sample did not contain (an event of
// probability 1e-7 shifts E[W] by up to 5e-8 but is absent from 1e5 samples).
inline double var_upper_bound(const cov_curve_t *c, const std::vector<double> &mu,
                              const std::vector<double> &sigma, double m) {
    std::vector<double> nodes;
    for (int i = 0; i <= 2000; i++)
        nodes.push_back(0.5 + 0.5 * i / 2000.0);
    for (size_t i = 0; i < cov_curve_size(c); i++) {
        double r, p;
        cov_curve_point(c, i, &r, &p);
        nodes.push_back(p);
    }
    for (double x : mu)
        nodes.push_back(cov_curve_eval(c, x));
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
    auto M = [&](double w) {
        double prod = 1.0;
        for (size_t j = 0; j < mu.size(); j++)
            prod *= cov_look_miss_at(c, w, mu[j], sigma[j]);
        return prod;
    };
    double v = 0.0, prev = M(nodes[0]);
    for (size_t i = 0; i + 1 < nodes.size(); i++) {
        const double next = M(nodes[i + 1]);
        const double d = std::max(std::fabs(nodes[i] - m), std::fabs(nodes[i + 1] - m));
        v += std::max(0.0, next - prev) * d * d;
        prev = next;
    }
    v += std::max(0.0, 1.0 - prev) * (1.0 - m) * (1.0 - m); // W = 1
    return v;
}

// Tolerance of an MC mean against the exact mean: 5 standard errors with the
// variance above (+1e-9 for the rounding of a sum of 1e5 terms).
inline double mc_tol_mean(const McResult &mc, double var_bound) {
    const double var = std::max(mc.mean_se * mc.mean_se * (double)mc.n, var_bound);
    return 5.0 * std::sqrt(var / (double)mc.n) + 1e-9;
}

// Discretisation loss bound of the lower Riemann sum for exact level misses
// M_k (M_0 := 0): exact E[W] - histd_mean <= sum_k (w_k - w_{k-1}) (M_k - M_{k-1}),
// because on (w_{k-1}, w_k] the true P(W >= w) is at most 1 - M_{k-1}.
inline double disc_loss_bound(const cov_levels_t &lv, const double *m) {
    double b = 0.0, prev_w = 0.5, prev_m = 0.0;
    for (int k = 0; k < lv.k; k++) {
        b += (lv.w[k] - prev_w) * (m[k] - prev_m);
        prev_w = lv.w[k];
        prev_m = m[k];
    }
    return b;
}

} // namespace covtest
