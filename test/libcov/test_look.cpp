// test_look.cpp — libcov/src/look.c (and the one-cell references of
// libcov/src/ref.c) through libcov/look.h and libcov/ref.h: single looks and
// fused looks against Monte Carlo, the conservative-rounding property over
// random cases, sigma = 0, and bad arguments.
//
// Tolerances (see support.hpp): a probability estimated from N Monte Carlo
// samples is compared with the exact value within 5 binomial standard errors
// (+1e-9): a correct library fails a given comparison with probability ~6e-7,
// and the run is seeded so any failure is reproducible. E[W] is compared
// within 5 standard errors of the MC mean (+1e-9), the variance being the
// larger of the sample variance and an upper bound of Var(W) from the exact
// distribution (support.hpp: var_upper_bound), so that rare events absent
// from the sample do not make the tolerance too tight.
#include "support.hpp"

#include <cstdio>

using namespace covtest;

namespace {

constexpr size_t kMcSamples = 100000; // >= 1e5 per (mu, sigma), never scaled down

struct CurveCase {
    const char *name; // preset name or data file
    bool file;
};

void PrintTo(const CurveCase &c, std::ostream *os) {
    *os << c.name;
}

Curve get_curve(const CurveCase &c) {
    return c.file ? load_csv(c.name) : preset(c.name);
}

const CurveCase kCurves[] = {{"cobble-10m", false},
                             {"sand-10m", false},
                             {"clay-10m", false},
                             {"symmetric_rock.csv", true},
                             {"signed_pdetect.csv", true}};

std::string case_name(const ::testing::TestParamInfo<CurveCase> &i) {
    std::string s = i.param.name;
    for (char &ch : s)
        if (!std::isalnum((unsigned char)ch))
            ch = '_';
    return s;
}

// Levels used against MC: the default placement with two mission thresholds.
cov_levels_t mc_levels() {
    return default_levels(16, {0.95, 0.985});
}

class SingleLookMc : public ::testing::TestWithParam<CurveCase> {};

// GIVEN a curve (every preset, a two-lobe CSV and a signed p_detect CSV) and
// a grid of (mu, sigma) with mu from 0 (or -reach) to past the reach and sigma
// from 0 to 20 m
// WHEN one look's miss histogram and means are computed
// THEN P(W >= w_k) = 1 - M_k agrees with Monte Carlo of P(Y) (1e5 samples),
//      cov_ref_mean_exact agrees with the MC mean, the fixed-point histogram
//      never claims more than exact (per level), and the fixed-point mean is
//      <= exact and within the level-discretisation loss (+ the Q16 step).
TEST_P(SingleLookMc, AgreesWithMonteCarlo) {
    Curve c = get_curve(GetParam());
    ASSERT_TRUE(c);
    const cov_levels_t lv = mc_levels();
    LookModel lm = make_lookmodel(c.get(), lv);
    ASSERT_TRUE(lm);
    const double R = cov_curve_reach_m(c.get());
    std::vector<double> mus;
    for (double f : {0.0, 0.1, 0.25, 0.4, 0.55, 0.7, 0.85, 1.0, 1.2}) {
        mus.push_back(f * R);
        if (cov_curve_is_signed(c.get()) && f > 0.0)
            mus.push_back(-f * R);
    }
    const double sigmas[] = {0.0, 0.3, 1.0, 3.0, 8.0, 20.0};
    std::mt19937_64 rng(0xA11CE000u + (uint64_t)std::hash<std::string>{}(GetParam().name) % 1000);
    double worst_p_z = 0.0, worst_mean_z = 0.0, worst_loss = 0.0, worst_loss_margin = 1.0;
    for (double mu : mus)
        for (double sigma : sigmas) {
            const std::string where = std::string(GetParam().name) + " mu=" + std::to_string(mu) +
                                      " sigma=" + std::to_string(sigma);
            double m[COV_K_MAX];
            cov_q16_t q[COV_K_MAX];
            ASSERT_EQ(cov_look_miss_exact(lm.get(), mu, sigma, m), COV_OK) << where;
            ASSERT_EQ(cov_look_miss_q16(lm.get(), mu, sigma, q), COV_OK) << where;
            ASSERT_TRUE(MissIsCdf(m, lv.k)) << where;
            ASSERT_TRUE(Q16NotAboveExact(q, m, lv.k, where));
            const McResult mc = monte_carlo(c.get(), {mu}, {sigma}, lv, kMcSamples, rng);
            for (int k = 0; k < lv.k; k++) {
                const double pe = 1.0 - m[k];
                const double tol = mc_tol_p(pe, kMcSamples);
                EXPECT_TRUE(Near(where + " P(W>=" + std::to_string(lv.w[k]) + ") exact vs MC", pe,
                                 mc.p_ge[(size_t)k], tol));
                const double se = std::sqrt(std::max(pe * (1 - pe), 1e-300) / kMcSamples);
                worst_p_z =
                    std::max(worst_p_z, std::fabs(pe - mc.p_ge[(size_t)k]) / std::max(se, 1e-9));
                // the direct reference and the precomputed look model agree
                EXPECT_NEAR(cov_look_miss_at(c.get(), lv.w[k], mu, sigma), m[k], 1e-12) << where;
                EXPECT_NEAR(cov_ref_p_ge_exact(c.get(), lv.w[k], &mu, &sigma, 1), pe, 1e-12)
                    << where;
                // fixed point: never above exact
                EXPECT_TRUE(NotAbove((where + " q16 P(W>=w_k)").c_str(),
                                     cov_hist_p_ge(&lv, q, lv.w[k]), pe));
            }
            const double exact = cov_ref_mean_exact(c.get(), &mu, &sigma, 1);
            const double tm = mc_tol_mean(mc, var_upper_bound(c.get(), {mu}, {sigma}, exact));
            EXPECT_TRUE(Near(where + " E[W] exact vs MC", exact, mc.mean, tm));
            worst_mean_z = std::max(worst_mean_z, 5.0 * std::fabs(exact - mc.mean) / tm);
            const double qm = cov_hist_mean(&lv, q);
            const double dm = cov_histd_mean(&lv, m);
            EXPECT_TRUE(NotAbove((where + " q16 mean vs exact").c_str(), qm, exact, 1e-12));
            EXPECT_TRUE(NotAbove((where + " q16 mean vs double levels").c_str(), qm, dm));
            EXPECT_TRUE(
                NotAbove((where + " double-level mean vs exact").c_str(), dm, exact, 1e-12));
            const double bound =
                disc_loss_bound(lv, m) + 0.5 * (1.0 + 1e-9) / COV_Q16_SCALE + 1e-10;
            EXPECT_LE(exact - qm, bound)
                << where << ": fixed-point loss beyond the discretisation bound";
            worst_loss = std::max(worst_loss, exact - qm);
            worst_loss_margin = std::min(worst_loss_margin, bound - (exact - qm));
        }
    std::printf("[ MEASURE  ] %s single look: max |exact-MC|/SE over P(W>=w_k) = %.2f, over E[W] "
                "(in SE of the tolerance) = %.2f, "
                "max fixed-point loss E[W] = %.3g\n",
                GetParam().name, worst_p_z, worst_mean_z, worst_loss);
}

INSTANTIATE_TEST_SUITE_P(Curves, SingleLookMc, ::testing::ValuesIn(kCurves), case_name);

class FusedLooksMc : public ::testing::TestWithParam<CurveCase> {};

// GIVEN a curve and 2..5 independent looks with seeded random (mu, sigma)
// WHEN the looks are fused (cov_hist_fuse on q16, product of exact misses)
// THEN the exact P(W >= w_k) = 1 - prod_j M_k(j) and cov_ref_mean_exact agree
//      with Monte Carlo of max_j P(Y_j), and the fused fixed-point cell never
//      claims more than exact (per level, mean, and P(W >= w)).
TEST_P(FusedLooksMc, AgreesWithMonteCarlo) {
    Curve c = get_curve(GetParam());
    ASSERT_TRUE(c);
    const cov_levels_t lv = mc_levels();
    LookModel lm = make_lookmodel(c.get(), lv);
    const double R = cov_curve_reach_m(c.get());
    const bool sgn = cov_curve_is_signed(c.get());
    std::mt19937_64 rng(0xF05EDu + (uint64_t)std::hash<std::string>{}(GetParam().name) % 1000);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    double worst_p_z = 0.0, worst_mean_z = 0.0;
    for (int n = 2; n <= 5; n++)
        for (int rep = 0; rep < 8; rep++) {
            std::vector<double> mu(n), sg(n);
            for (int j = 0; j < n; j++) {
                mu[j] = (sgn ? -1.1 + 2.2 * u(rng) : 1.1 * u(rng)) * R;
                sg[j] = rep == 0 ? 0.0 : (u(rng) < 0.1 ? 0.0 : 0.2 + 10.0 * u(rng) * u(rng));
            }
            std::ostringstream where;
            where << GetParam().name << " n=" << n << " looks:";
            for (int j = 0; j < n; j++)
                where << " (" << mu[j] << "," << sg[j] << ")";
            std::vector<cov_q16_t> cell((size_t)lv.k, COV_Q16_ONE);
            std::vector<double> prod((size_t)lv.k, 1.0);
            for (int j = 0; j < n; j++) {
                double m[COV_K_MAX];
                cov_q16_t q[COV_K_MAX];
                ASSERT_EQ(cov_look_miss_exact(lm.get(), mu[j], sg[j], m), COV_OK);
                ASSERT_EQ(cov_look_miss_q16(lm.get(), mu[j], sg[j], q), COV_OK);
                cov_hist_fuse(lv.k, cell.data(), q);
                for (int k = 0; k < lv.k; k++)
                    prod[(size_t)k] *= m[k];
            }
            ASSERT_TRUE(Q16NotAboveExact(cell.data(), prod.data(), lv.k, where.str()));
            const McResult mc = monte_carlo(c.get(), mu, sg, lv, kMcSamples, rng);
            for (int k = 0; k < lv.k; k++) {
                const double pe = 1.0 - prod[(size_t)k];
                EXPECT_TRUE(Near(where.str() + " P(W>=w_" + std::to_string(k) + ") exact vs MC", pe,
                                 mc.p_ge[(size_t)k], mc_tol_p(pe, kMcSamples)));
                const double se = std::sqrt(std::max(pe * (1 - pe), 1e-300) / kMcSamples);
                worst_p_z =
                    std::max(worst_p_z, std::fabs(pe - mc.p_ge[(size_t)k]) / std::max(se, 1e-9));
                EXPECT_NEAR(cov_ref_p_ge_exact(c.get(), lv.w[k], mu.data(), sg.data(), (size_t)n),
                            pe, 1e-12);
                EXPECT_TRUE(
                    NotAbove("fused q16 P(W>=w_k)", cov_hist_p_ge(&lv, cell.data(), lv.w[k]), pe));
            }
            const double exact = cov_ref_mean_exact(c.get(), mu.data(), sg.data(), (size_t)n);
            const double tm = mc_tol_mean(mc, var_upper_bound(c.get(), mu, sg, exact));
            EXPECT_TRUE(Near(where.str() + " E[W] exact vs MC", exact, mc.mean, tm));
            worst_mean_z = std::max(worst_mean_z, 5.0 * std::fabs(exact - mc.mean) / tm);
            const double qm = cov_hist_mean(&lv, cell.data());
            EXPECT_TRUE(
                NotAbove((where.str() + " fused q16 mean vs exact").c_str(), qm, exact, 1e-12));
            EXPECT_LE(exact - qm, disc_loss_bound(lv, prod.data()) +
                                      n * 0.5 * (1 + 1e-9) / COV_Q16_SCALE + 1e-10)
                << where.str();
        }
    std::printf("[ MEASURE  ] %s fused 2-5 looks: max |exact-MC|/SE over P(W>=w_k) = %.2f, over "
                "E[W] (in SE of the tolerance) = %.2f\n",
                GetParam().name, worst_p_z, worst_mean_z);
}

INSTANTIATE_TEST_SUITE_P(Curves, FusedLooksMc, ::testing::ValuesIn(kCurves), case_name);

// ---- property test ---------------------------------------------------------------
// 10 shards (each its own CTest entry, so two cores share them) of 1000
// seeded random cases each = 10,000 cases in an optimised build.
constexpr int kShards = 10;
const int kCasesPerShard = (int)(1000 * kHeavyScale);

struct LossStats {
    double max_loss = 0.0, sum_loss = 0.0, max_level_loss = 0.0;
    long n = 0;
};

class ConservativeProperty : public ::testing::TestWithParam<int> {};

// GIVEN a random curve (a preset or a random table, symmetric or signed),
// random levels (cov_levels_default with random k and random musts) and
// 1..5 random looks (mu past the reach, sigma 0 .. 20 m)
// WHEN the looks are fused in fixed point
// THEN (a) q16 miss >= exact miss at every level, for every look and fused,
//          for the fast-CDF look and for the pass kernel's table look;
//      (b) fixed-point mean <= double-level mean (cov_histd_mean of the
//          product of cov_look_miss_exact) <= cov_ref_mean_exact;
//      (c) cov_hist_p_ge <= cov_ref_p_ge_exact at every level and at random w.
TEST_P(ConservativeProperty, FixedPointNeverAboveExact) {
    std::mt19937_64 rng(0x9E3779B97F4A7C15ull ^ (uint64_t)GetParam() * 0x100000001B3ull);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const char *const *names = cov_curve_preset_names();
    LossStats st;
    for (int it = 0; it < kCasesPerShard; it++) {
        Curve c = u(rng) < 0.5 ? preset(names[rng() % 3]) : random_curve(rng);
        ASSERT_TRUE(c);
        const int k = COV_K_MIN + (int)(rng() % (COV_K_MAX - COV_K_MIN + 1));
        std::vector<double> must;
        for (int j = (int)(rng() % 4); j > 0; j--)
            must.push_back(0.5 + 0.5 * u(rng));
        if (u(rng) < 0.3)
            must.push_back(cov_curve_peak(c.get())); // a plateau confidence
        cov_levels_t lv{};
        ASSERT_EQ(cov_levels_default(k, must.data(), must.size(), &lv), COV_OK);
        LookModel lm = make_lookmodel(c.get(), lv);
        ASSERT_TRUE(lm);
        const double R = std::max(cov_curve_reach_m(c.get()), 1.0);
        const int n = 1 + (int)(rng() % 5);
        std::vector<double> mu(n), sg(n);
        for (int j = 0; j < n; j++) {
            mu[j] = (-1.3 + 2.6 * u(rng)) * R;
            sg[j] = u(rng) < 0.15 ? 0.0 : std::exp(std::log(0.01) + u(rng) * std::log(2000.0));
        }
        std::ostringstream where;
        where << "shard " << GetParam() << " case " << it << " k=" << k << " looks:";
        for (int j = 0; j < n; j++)
            where << " (" << mu[j] << "," << sg[j] << ")";
        std::vector<cov_q16_t> cell((size_t)k, COV_Q16_ONE), tcell = cell;
        std::vector<double> prod((size_t)k, 1.0);
        for (int j = 0; j < n; j++) {
            double m[COV_K_MAX];
            cov_q16_t q[COV_K_MAX], t[COV_K_MAX];
            ASSERT_EQ(cov_look_miss_exact(lm.get(), mu[j], sg[j], m), COV_OK);
            ASSERT_EQ(cov_look_miss_q16(lm.get(), mu[j], sg[j], q), COV_OK);
            ASSERT_EQ(cov_look_miss_q16_table(lm.get(), mu[j], sg[j], t), COV_OK);
            ASSERT_TRUE(MissIsCdf(m, k)) << where.str();
            ASSERT_TRUE(Q16NotAboveExact(q, m, k, where.str() + " look " + std::to_string(j)));
            ASSERT_TRUE(
                Q16NotAboveExact(t, m, k, where.str() + " table look " + std::to_string(j)));
            cov_hist_fuse(k, cell.data(), q);
            cov_hist_fuse(k, tcell.data(), t);
            for (int i = 0; i < k; i++)
                prod[(size_t)i] *= m[i];
        }
        ASSERT_TRUE(Q16NotAboveExact(cell.data(), prod.data(), k, where.str() + " fused"));
        // the pass kernel's table looks (look.h), fused: never above the exact either
        ASSERT_TRUE(Q16NotAboveExact(tcell.data(), prod.data(), k, where.str() + " table fused"));
        ASSERT_TRUE(NotAbove((where.str() + " table mean vs exact").c_str(),
                             cov_hist_mean(&lv, tcell.data()),
                             cov_ref_mean_exact(c.get(), mu.data(), sg.data(), (size_t)n)));
        const double qm = cov_hist_mean(&lv, cell.data());
        const double dm = cov_histd_mean(&lv, prod.data());
        const double ex = cov_ref_mean_exact(c.get(), mu.data(), sg.data(), (size_t)n);
        ASSERT_TRUE(NotAbove((where.str() + " q16 mean vs double levels").c_str(), qm, dm));
        ASSERT_TRUE(NotAbove((where.str() + " q16 mean vs exact").c_str(), qm, ex));
        ASSERT_TRUE(NotAbove((where.str() + " double-level mean vs exact").c_str(), dm, ex, 1e-12));
        for (int i = 0; i < k; i++) {
            const double pe = cov_ref_p_ge_exact(c.get(), lv.w[i], mu.data(), sg.data(), (size_t)n);
            ASSERT_TRUE(NotAbove((where.str() + " P(W>=w_" + std::to_string(i) + ")").c_str(),
                                 cov_hist_p_ge(&lv, cell.data(), lv.w[i]), pe));
            st.max_level_loss =
                std::max(st.max_level_loss, pe - cov_hist_p_ge(&lv, cell.data(), lv.w[i]));
        }
        for (int r = 0; r < 4; r++) {
            const double w = 0.45 + 0.6 * u(rng);
            const double pe = cov_ref_p_ge_exact(c.get(), w, mu.data(), sg.data(), (size_t)n);
            ASSERT_TRUE(NotAbove((where.str() + " P(W>=" + std::to_string(w) + ")").c_str(),
                                 cov_hist_p_ge(&lv, cell.data(), w), pe));
        }
        st.max_loss = std::max(st.max_loss, ex - qm);
        st.sum_loss += ex - qm;
        st.n++;
    }
    std::printf("[ MEASURE  ] property shard %d: %ld cases, fixed-point loss of E[W] vs exact: max "
                "%.4g mean %.4g; "
                "max P(W>=w_k) loss %.3g\n",
                GetParam(), st.n, st.max_loss, st.n ? st.sum_loss / st.n : 0.0, st.max_level_loss);
}

INSTANTIATE_TEST_SUITE_P(Shards, ConservativeProperty, ::testing::Range(0, kShards));

// ---- sigma = 0 ----------------------------------------------------------------------
class CertainPose : public ::testing::TestWithParam<CurveCase> {};

// GIVEN a certain pose (sigma = 0) at many mu
// WHEN one look is computed
// THEN M_k is exactly 0 or 1 by P(mu) >= w_k (exact), q16 is 0 or COV_Q16_ONE
//      accordingly, the fixed-point mean is the level at or below P(mu)
//      within 2^-16, and cov_ref_mean_exact == P(mu) (deterministic coverage).
TEST_P(CertainPose, ReproducesDeterministicCoverage) {
    Curve c = get_curve(GetParam());
    const cov_levels_t lv = mc_levels();
    LookModel lm = make_lookmodel(c.get(), lv);
    const double R = cov_curve_reach_m(c.get());
    double worst_ref = 0.0;
    for (double mu = -1.2 * R; mu <= 1.2 * R; mu += R / 97.0) {
        const double P = cov_curve_eval(c.get(), mu);
        double m[COV_K_MAX];
        cov_q16_t q[COV_K_MAX];
        ASSERT_EQ(cov_look_miss_exact(lm.get(), mu, 0.0, m), COV_OK);
        ASSERT_EQ(cov_look_miss_q16(lm.get(), mu, 0.0, q), COV_OK);
        double below = 0.5;
        for (int k = 0; k < lv.k; k++) {
            const bool hit = P >= lv.w[k];
            EXPECT_EQ(m[k], hit ? 0.0 : 1.0) << "mu=" << mu << " k=" << k;
            EXPECT_EQ(q[k], hit ? 0 : COV_Q16_ONE) << "mu=" << mu << " k=" << k;
            if (hit)
                below = lv.w[k];
        }
        EXPECT_NEAR(cov_hist_mean(&lv, q), below, 1.0 / 65536.0) << "mu=" << mu << " P=" << P;
        EXPECT_LE(cov_hist_mean(&lv, q), below);
        EXPECT_DOUBLE_EQ(cov_histd_mean(&lv, m), below);
        EXPECT_EQ(cov_ref_mean_exact(c.get(), nullptr, nullptr, 0), 0.5) << "no look: nothing seen";
        const double zero = 0.0;
        const double ref = cov_ref_mean_exact(c.get(), &mu, &zero, 1);
        EXPECT_NEAR(ref, P, 1e-12) << "mu=" << mu << ": exact mean of a certain look must be P(mu)";
        worst_ref = std::max(worst_ref, std::fabs(ref - P));
        for (double w = 0.51; w <= 1.0; w += 0.049)
            EXPECT_EQ(cov_ref_p_ge_exact(c.get(), w, &mu, &zero, 1), P >= w ? 1.0 : 0.0);
    }
    std::printf("[ MEASURE  ] %s sigma=0: max |cov_ref_mean_exact - P(mu)| = %.3g\n",
                GetParam().name, worst_ref);
}

INSTANTIATE_TEST_SUITE_P(Curves, CertainPose, ::testing::ValuesIn(kCurves), case_name);

// GIVEN a look far beyond the reach WHEN computed THEN it tells nothing (M = 1).
TEST(Look, BeyondReachTellsNothing) {
    Curve c = preset("sand-10m");
    const cov_levels_t lv = default_levels();
    LookModel lm = make_lookmodel(c.get(), lv);
    EXPECT_DOUBLE_EQ(cov_lookmodel_extent_m(lm.get(), 2.0), cov_curve_reach_m(c.get()) + 12.0);
    EXPECT_EQ(cov_lookmodel_curve(lm.get()) != nullptr, true);
    EXPECT_EQ(cov_lookmodel_levels(lm.get())->k, lv.k);
    for (double sigma : {0.0, 1.0, 5.0}) {
        const double mu = cov_lookmodel_extent_m(lm.get(), sigma) + 2.0 * sigma + 0.1;
        cov_q16_t q[COV_K_MAX];
        ASSERT_EQ(cov_look_miss_q16(lm.get(), mu, sigma, q), COV_OK);
        for (int k = 0; k < lv.k; k++)
            EXPECT_EQ(q[k], COV_Q16_ONE) << "sigma=" << sigma;
    }
    // standard normal CDF in both tails
    EXPECT_DOUBLE_EQ(cov_normal_cdf(0.0), 0.5);
    EXPECT_NEAR(cov_normal_cdf(-10.0), 7.619853024160527e-24, 1e-36);
    EXPECT_NEAR(cov_normal_cdf(1.959963984540054), 0.975, 1e-15);
}

// GIVEN bad arguments (NaN/inf mu, negative/NaN/inf sigma, NULLs)
// WHEN a look is computed THEN COV_EINVAL and the output is untouched.
TEST(Look, RejectsBadArguments) {
    Curve c = preset("clay-10m");
    const cov_levels_t lv = default_levels();
    LookModel lm = make_lookmodel(c.get(), lv);
    const double bad[][2] = {{NAN, 1.0},  {INFINITY, 1.0}, {-INFINITY, 1.0}, {5.0, -1e-12},
                             {5.0, -1.0}, {5.0, NAN},      {5.0, INFINITY}};
    for (const auto &b : bad) {
        cov_q16_t q[COV_K_MAX];
        double m[COV_K_MAX];
        for (int k = 0; k < COV_K_MAX; k++) {
            q[k] = 0x1234;
            m[k] = -7.0;
        }
        EXPECT_EQ(cov_look_miss_q16(lm.get(), b[0], b[1], q), COV_EINVAL) << b[0] << "," << b[1];
        EXPECT_EQ(cov_look_miss_exact(lm.get(), b[0], b[1], m), COV_EINVAL) << b[0] << "," << b[1];
        for (int k = 0; k < COV_K_MAX; k++) {
            EXPECT_EQ(q[k], 0x1234);
            EXPECT_EQ(m[k], -7.0);
        }
        EXPECT_TRUE(std::isnan(cov_look_miss_at(c.get(), 0.9, b[0], b[1])));
        EXPECT_TRUE(std::isnan(cov_ref_mean_exact(c.get(), &b[0], &b[1], 1)));
        EXPECT_TRUE(std::isnan(cov_ref_p_ge_exact(c.get(), 0.9, &b[0], &b[1], 1)));
    }
    cov_q16_t q[COV_K_MAX];
    EXPECT_EQ(cov_look_miss_q16(nullptr, 1.0, 1.0, q), COV_EINVAL);
    EXPECT_EQ(cov_look_miss_q16(lm.get(), 1.0, 1.0, nullptr), COV_EINVAL);
    EXPECT_TRUE(std::isnan(cov_look_miss_at(c.get(), NAN, 1.0, 1.0)));
}

// GIVEN bad look-model inputs WHEN created THEN COV_EINVAL, *out untouched.
TEST(LookModel, RejectsBadInputs) {
    Curve c = preset("cobble-10m");
    cov_levels_t lv = default_levels();
    cov_lookmodel_t *lm = reinterpret_cast<cov_lookmodel_t *>(0x1);
    cov_levels_t bad = lv;
    bad.w[bad.k - 1] = 0.999; // must end at 1
    EXPECT_EQ(cov_lookmodel_create(c.get(), &bad, &lm), COV_EINVAL);
    bad = lv;
    bad.k = 1;
    EXPECT_EQ(cov_lookmodel_create(c.get(), &bad, &lm), COV_EINVAL);
    bad = lv;
    bad.w[3] = bad.w[2];
    EXPECT_EQ(cov_lookmodel_create(c.get(), &bad, &lm), COV_EINVAL);
    EXPECT_EQ(cov_lookmodel_create(nullptr, &lv, &lm), COV_EINVAL);
    EXPECT_EQ(cov_lookmodel_create(c.get(), nullptr, &lm), COV_EINVAL);
    EXPECT_EQ(lm, reinterpret_cast<cov_lookmodel_t *>(0x1));
    // a curve so ragged that a level has more than the model's interval
    // capacity is refused rather than silently truncated
    std::vector<double> r, p;
    for (int i = 0; i < 400; i++) {
        r.push_back(i * 0.5);
        p.push_back(i % 2 ? 0.95 : 0.6);
    }
    Curve rag = make_curve(r, p);
    EXPECT_EQ(cov_lookmodel_create(rag.get(), &lv, &lm), COV_EINVAL);
    cov_lookmodel_destroy(nullptr);
}

// GIVEN a look model WHEN the curve it was built from is destroyed THEN it
// keeps working (the model owns a copy).
TEST(LookModel, OwnsItsCurveCopy) {
    Curve c = preset("sand-10m");
    const cov_levels_t lv = default_levels();
    LookModel lm = make_lookmodel(c.get(), lv);
    double before[COV_K_MAX], after[COV_K_MAX];
    ASSERT_EQ(cov_look_miss_exact(lm.get(), 12.0, 2.0, before), COV_OK);
    c.reset();
    ASSERT_EQ(cov_look_miss_exact(lm.get(), 12.0, 2.0, after), COV_OK);
    for (int k = 0; k < lv.k; k++)
        EXPECT_EQ(before[k], after[k]);
}

// ---- fast normal CDF of the fixed-point path (look.h: COV_LOOK_FASTCDF_EPS) ----------

// GIVEN a look model's tabulated normal CDF
// WHEN it is evaluated on a dense grid over [-9.5, 9.5] (step 2^-12, so every
//      table piece is sampled at 32 points, offset off the nodes), at 2e5
//      random points, and at the clamped ends (+-8.5, +-20, +-inf)
// THEN |Phi~(z) - Phi(z)| <= COV_LOOK_FASTCDF_EPS (the proven bound, look.h)
//      everywhere, and NaN / NULL give NaN.
TEST(FastCdf, TableWithinProvenBound) {
    Curve c = preset("cobble-10m");
    LookModel lm = make_lookmodel(c.get(), default_levels());
    ASSERT_TRUE(lm);
    double worst = 0.0, worst_z = 0.0;
    auto check = [&](double z) {
        const double e = std::fabs(cov_lookmodel_phi_fast(lm.get(), z) - cov_normal_cdf(z));
        if (e > worst) {
            worst = e;
            worst_z = z;
        }
        return e <= COV_LOOK_FASTCDF_EPS;
    };
    for (double z = -9.5 + 1.0 / 8192.0; z <= 9.5; z += 1.0 / 4096.0)
        ASSERT_TRUE(check(z)) << "z=" << z;
    std::mt19937_64 rng(0xFA57CDFu);
    std::uniform_real_distribution<double> u(-10.0, 10.0);
    for (int i = 0; i < 200000; i++) {
        const double z = u(rng);
        ASSERT_TRUE(check(z)) << "z=" << z;
    }
    for (double z : {-(double)INFINITY, -20.0, -8.5, -8.5 + 1e-12, 0.0, 8.5 - 1e-12, 8.5, 20.0,
                     (double)INFINITY})
        EXPECT_TRUE(check(z)) << "z=" << z;
    EXPECT_TRUE(std::isnan(cov_lookmodel_phi_fast(lm.get(), NAN)));
    EXPECT_TRUE(std::isnan(cov_lookmodel_phi_fast(nullptr, 0.0)));
    std::printf(
        "[ MEASURE  ] fast Phi: max |Phi~ - Phi| = %.3g at z = %.4f (bound %.3g, %.0f%% of it)\n",
        worst, worst_z, COV_LOOK_FASTCDF_EPS, 100.0 * worst / COV_LOOK_FASTCDF_EPS);
}

// GIVEN 1e5 random looks (never scaled down): 250 look models (the presets,
//      the two CSVs and random tables, symmetric and signed, with random level
//      sets) x 400 looks each, sigma log-uniform over three bands (tiny 1e-10
//      .. 1e-3 m, including certain poses below COV_SIGMA_CERTAIN_M; moderate
//      1e-3 .. 30 m; huge 30 .. 1e5 m), mu uniform past the reach or placed
//      within a few sigma of a superlevel endpoint (where Phi is mid-range)
// WHEN the fast q16 look (cov_look_miss_q16) is compared with the erfc-exact
//      reference (cov_look_miss_exact)
// THEN at every level q16 miss >= exact miss (never more coverage), q16 is
//      non-decreasing in k, and the loss q16 miss - exact miss is at most
//      2^-16 + 4 n eps + 1e-13 (n the largest interval count of the levels
//      up to k; look.h) -- for n <= 2 that is < 1.53e-5 + 5e-11.
TEST(FastCdf, Q16NeverBelowExactAndLossBounded) {
    std::mt19937_64 rng(0xC0FFEE5EEDull);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::normal_distribution<double> gauss(0.0, 1.0);
    const char *const *names = cov_curve_preset_names();
    const double eps = COV_LOOK_FASTCDF_EPS;
    long looks = 0, levels_checked = 0, same_as_exact_q16 = 0;
    double worst_loss = 0.0, worst_excess = -1.0; // excess = loss - the bound (must stay < 0)
    for (int model = 0; model < 250; model++) {
        Curve c;
        const int pick = model % 5;
        if (pick < 2)
            c = random_curve(rng);
        else if (pick == 2)
            c = preset(names[rng() % 3]);
        else
            c = load_csv(pick == 3 ? "symmetric_rock.csv" : "signed_pdetect.csv");
        ASSERT_TRUE(c);
        const int k = COV_K_MIN + (int)(rng() % (COV_K_MAX - COV_K_MIN + 1));
        std::vector<double> must;
        for (int j = (int)(rng() % 4); j > 0; j--)
            must.push_back(0.5 + 0.5 * u(rng));
        if (u(rng) < 0.5)
            must.push_back(cov_curve_peak(c.get()));
        cov_levels_t lv{};
        ASSERT_EQ(cov_levels_default(k, must.data(), must.size(), &lv), COV_OK);
        LookModel lm = make_lookmodel(c.get(), lv);
        if (!lm)
            continue; // a random table too ragged for the model (refused, tested elsewhere)
        // endpoints and the running maximum interval count per level
        std::vector<double> ends;
        std::vector<int> nmax((size_t)k, 0);
        for (int i = 0, run = 0; i < k; i++) {
            double lo[COV_CURVE_MAX_POINTS], hi[COV_CURVE_MAX_POINTS];
            const size_t n = cov_curve_superlevel(c.get(), lv.w[i], lo, hi, COV_CURVE_MAX_POINTS);
            for (size_t j = 0; j < n && j < COV_CURVE_MAX_POINTS; j++) {
                ends.push_back(lo[j]);
                ends.push_back(hi[j]);
            }
            run = std::max(run, (int)n);
            nmax[(size_t)i] = run;
        }
        const double R = std::max(cov_curve_reach_m(c.get()), 1.0);
        for (int it = 0; it < 400; it++) {
            const double band = u(rng);
            double sigma;
            if (band < 1.0 / 3.0)
                sigma = std::exp(std::log(1e-10) + u(rng) * std::log(1e7));
            else if (band < 2.0 / 3.0)
                sigma = std::exp(std::log(1e-3) + u(rng) * std::log(3e4));
            else
                sigma = std::exp(std::log(30.0) + u(rng) * std::log(1e5 / 30.0));
            double mu;
            if (!ends.empty() && u(rng) < 0.4)
                mu = ends[rng() % ends.size()] + gauss(rng) * 3.0 * sigma;
            else
                mu = (u(rng) < 0.8 ? -1.5 + 3.0 * u(rng) : -50.0 + 100.0 * u(rng)) * R;
            double m[COV_K_MAX];
            cov_q16_t q[COV_K_MAX];
            ASSERT_EQ(cov_look_miss_exact(lm.get(), mu, sigma, m), COV_OK);
            ASSERT_EQ(cov_look_miss_q16(lm.get(), mu, sigma, q), COV_OK);
            std::ostringstream where;
            where << "model " << model << " k=" << k << " mu=" << mu << " sigma=" << sigma;
            ASSERT_TRUE(Q16NotAboveExact(q, m, k, where.str()));
            for (int i = 0; i < k; i++) {
                if (i > 0) {
                    ASSERT_LE(q[i - 1], q[i]) << where.str() << " level " << i << ": not monotone";
                }
                const double loss = cov_q16_to_miss(q[i]) - m[i];
                const double bound = 1.0 / COV_Q16_SCALE + 4.0 * nmax[(size_t)i] * eps + 1e-13;
                ASSERT_LE(loss, bound) << where.str() << " level " << i;
                worst_loss = std::max(worst_loss, loss);
                worst_excess = std::max(worst_excess, loss - bound);
                same_as_exact_q16 += q[i] == cov_q16_from_miss(m[i]);
                levels_checked++;
            }
            looks++;
        }
    }
    EXPECT_GE(looks, 100000L);
    std::printf("[ MEASURE  ] fast q16 vs exact: %ld looks, %ld levels; max loss %.4g (bound 2^-16 "
                "+ 4 n eps + 1e-13, "
                "closest approach %.3g below it); %.5f%% of levels identical to q16(exact)\n",
                looks, levels_checked, worst_loss, -worst_excess,
                100.0 * (double)same_as_exact_q16 / (double)std::max(levels_checked, 1L));
}

} // namespace
